#include "client/core/favourites.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace howl {
namespace {

std::string Trim(const std::string& s) {
  const size_t first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const size_t last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

}  // namespace

std::string FavouritesPath() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  if (xdg && *xdg) return std::string(xdg) + "/howl/favourites.txt";
  const char* home = std::getenv("HOME");
  if (home && *home) return std::string(home) + "/.config/howl/favourites.txt";
  return {};
}

bool PlausibleAddress(const std::string& text) {
  if (text.empty() || text.size() > kMaxAddressBytes || text.front() == ':') return false;
  return std::none_of(text.begin(), text.end(),
                      [](char c) { return static_cast<unsigned char>(c) <= ' ' || c == 0x7F; });
}

bool AddFavourite(std::vector<std::string>* addresses, const std::string& address) {
  const std::string a = Trim(address);
  if (!PlausibleAddress(a) || addresses->size() >= kMaxFavourites) return false;
  if (std::find(addresses->begin(), addresses->end(), a) != addresses->end()) return false;
  addresses->push_back(a);
  return true;
}

bool RemoveFavourite(std::vector<std::string>* addresses, const std::string& address) {
  const auto it = std::find(addresses->begin(), addresses->end(), Trim(address));
  if (it == addresses->end()) return false;
  addresses->erase(it);
  return true;
}

bool LoadFavourites(const std::string& path, std::vector<std::string>* addresses,
                    std::string* error) {
  addresses->clear();
  if (path.empty()) return true;
  std::ifstream in(path, std::ios::binary);
  if (!in) return true;
  bool ok = true;
  int number = 0;
  std::string line;
  bool too_long = false;
  auto finish_line = [&] {
    ++number;
    const std::string a = Trim(line);
    if (!a.empty() && a.front() != '#') {
      if (too_long || !PlausibleAddress(a)) {
        if (ok) *error = path + ":" + std::to_string(number) + ": not a HOST:PORT address";
        ok = false;
      } else {
        AddFavourite(addresses, a);
      }
    }
    line.clear();
    too_long = false;
  };
  // Lines are kept to a bounded length, so a file without newlines cannot fill memory.
  char c = 0;
  while (addresses->size() < kMaxFavourites && in.get(c)) {
    if (c == '\n') {
      finish_line();
    } else if (line.size() <= kMaxAddressBytes + 64) {
      line.push_back(c);
    } else {
      too_long = true;
    }
  }
  if (!line.empty() && addresses->size() < kMaxFavourites) finish_line();
  return ok;
}

bool SaveFavourites(const std::string& path, const std::vector<std::string>& addresses,
                    std::string* error) {
  if (path.empty()) {
    *error = "no config directory (neither XDG_CONFIG_HOME nor HOME is set)";
    return false;
  }
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  std::ofstream out(path, std::ios::trunc);
  for (const std::string& a : addresses)
    out << a << '\n';
  out.flush();
  if (!out) {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

}  // namespace howl
