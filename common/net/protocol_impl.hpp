// Template definitions for protocol.hpp.
#pragma once

#include <cstring>
#include <istream>
#include <ostream>
#include <streambuf>

#include <cereal/archives/binary.hpp>
#include <cereal/types/common.hpp>

namespace howl {

template <class Archive>
void BoundedString(Archive& ar, std::string& s, size_t max_bytes) {
  if constexpr (Archive::is_loading::value) {
    uint8_t size = 0;
    ar(size);
    if (size > max_bytes) throw DecodeError{"string too long"};
    s.resize(size);
    if (size > 0) ar(cereal::binary_data(s.data(), size));
  } else {
    const size_t size = s.size() < max_bytes ? s.size() : max_bytes;
    const uint8_t size8 = static_cast<uint8_t>(size);
    ar(size8);
    if (size > 0) ar(cereal::binary_data(s.data(), size));
  }
}

template <class Archive, class E>
void BoundedEnum(Archive& ar, E& value, E last) {
  using U = std::underlying_type_t<E>;
  U raw = static_cast<U>(value);
  ar(raw);
  if constexpr (Archive::is_loading::value) {
    if (raw > static_cast<U>(last)) throw DecodeError{"invalid enum value"};
    value = static_cast<E>(raw);
  }
}

// The count is one byte when max_count < 256, two bytes otherwise. Byte vectors are copied as
// one block.
template <class Archive, class T>
void BoundedVector(Archive& ar, std::vector<T>& v, size_t max_count) {
  const bool wide = max_count > 255;
  if constexpr (Archive::is_loading::value) {
    size_t count = 0;
    if (wide) {
      uint16_t c = 0;
      ar(c);
      count = c;
    } else {
      uint8_t c = 0;
      ar(c);
      count = c;
    }
    if (count > max_count) throw DecodeError{"array too long"};
    v.resize(count);
    if constexpr (std::is_same_v<T, uint8_t>) {
      if (count > 0) ar(cereal::binary_data(v.data(), count));
    } else {
      for (T& item : v)
        ar(item);
    }
  } else {
    const size_t count = v.size() < max_count ? v.size() : max_count;
    if (wide) {
      ar(static_cast<uint16_t>(count));
    } else {
      ar(static_cast<uint8_t>(count));
    }
    if constexpr (std::is_same_v<T, uint8_t>) {
      if (count > 0) ar(cereal::binary_data(v.data(), count));
    } else {
      for (size_t i = 0; i < count; ++i)
        ar(v[i]);
    }
  }
}

namespace detail {
// Appends to a byte vector without an intermediate std::string.
class VectorWriteBuf : public std::streambuf {
 public:
  explicit VectorWriteBuf(std::vector<uint8_t>* out) : out_(out) {}
  void Target(std::vector<uint8_t>* out) { out_ = out; }

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    out_->insert(out_->end(), reinterpret_cast<const uint8_t*>(s),
                 reinterpret_cast<const uint8_t*>(s) + n);
    return n;
  }
  int_type overflow(int_type c) override {
    if (c != traits_type::eof()) out_->push_back(static_cast<uint8_t>(c));
    return c;
  }

 private:
  std::vector<uint8_t>* out_;
};

// One output stream per thread, pointed at each message's bytes in turn: constructing a
// std::ostream (and its locale) for every message costs more than encoding a snapshot's header.
struct EncodeStream {
  VectorWriteBuf buf{nullptr};
  std::ostream stream{&buf};
};
inline EncodeStream& ThreadEncodeStream() {
  thread_local EncodeStream s;
  return s;
}
}  // namespace detail

template <class M>
void EncodeInto(const M& message, std::vector<uint8_t>* bytes) {
  bytes->clear();
  bytes->push_back(static_cast<uint8_t>(M::kType));
  detail::EncodeStream& s = detail::ThreadEncodeStream();
  s.buf.Target(bytes);
  s.stream.clear();
  {
    cereal::BinaryOutputArchive ar(s.stream);
    ar(const_cast<M&>(message));
  }
  s.buf.Target(nullptr);
}

template <class M>
std::vector<uint8_t> Encode(const M& message) {
  std::vector<uint8_t> bytes;
  bytes.reserve(64);
  EncodeInto(message, &bytes);
  return bytes;
}

}  // namespace howl
