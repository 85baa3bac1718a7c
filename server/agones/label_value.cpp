#include "server/agones/label_value.hpp"

namespace howl {
namespace {

bool Alnum(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}

bool Allowed(char c) {
  return Alnum(c) || c == '-' || c == '_' || c == '.';
}

std::string TrimToAlnum(const std::string& s) {
  size_t begin = 0;
  size_t end = s.size();
  while (begin < end && !Alnum(s[begin]))
    ++begin;
  while (end > begin && !Alnum(s[end - 1]))
    --end;
  return s.substr(begin, end - begin);
}

}  // namespace

bool ValidLabelValue(const std::string& value) {
  if (value.empty()) return true;
  if (value.size() > kMaxLabelValueLength || !Alnum(value.front()) || !Alnum(value.back())) {
    return false;
  }
  for (char c : value) {
    if (!Allowed(c)) return false;
  }
  return true;
}

std::string SanitizeLabelValue(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (Allowed(c)) {
      out.push_back(c);
    } else if (out.empty() || out.back() != '-') {
      out.push_back('-');
    }
  }
  out = TrimToAlnum(out);
  // Cutting may leave a separator at the new end.
  if (out.size() > kMaxLabelValueLength) out = TrimToAlnum(out.substr(0, kMaxLabelValueLength));
  return out;
}

}  // namespace howl
