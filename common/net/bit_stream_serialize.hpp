// One serialize function per bit-packed message (the input packet, the snapshot frame) serves
// writing, reading and measuring, as in yojimbo: the function is a template on the stream, the
// field order and widths are written once, and every range is checked where the field is
// declared. A read past the end or out of range makes the function return false.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "common/net/bitstream.hpp"

namespace howl {

class WriteBitStream {
 public:
  static constexpr bool kReading = false;
  explicit WriteBitStream(std::vector<uint8_t>* out) : w_(out) {}
  bool Bits(uint32_t& value, int bits) {
    w_.Write(value, bits);
    return true;
  }
  bool Bool(bool& b) {
    w_.WriteBool(b);
    return true;
  }
  bool Delta(int32_t& d) {
    w_.WriteDelta(d);
    return true;
  }
  BitWriter& Writer() { return w_; }

 private:
  BitWriter w_;
};

class ReadBitStream {
 public:
  static constexpr bool kReading = true;
  explicit ReadBitStream(std::span<const uint8_t> in) : r_(in) {}
  bool Bits(uint32_t& value, int bits) { return r_.Read(bits, &value); }
  bool Bool(bool& b) { return r_.ReadBool(&b); }
  bool Delta(int32_t& d) { return r_.ReadDelta(&d); }
  bool AtEnd() const { return r_.AtEnd(); }

 private:
  BitReader r_;
};

// Counts the bits a write would produce, without writing.
class MeasureBitStream {
 public:
  static constexpr bool kReading = false;
  bool Bits(uint32_t&, int bits) {
    bits_ += static_cast<size_t>(bits);
    return true;
  }
  bool Bool(bool&) {
    ++bits_;
    return true;
  }
  bool Delta(int32_t& d) {
    bits_ += static_cast<size_t>(DeltaCodeBits(d));
    return true;
  }
  size_t BitCount() const { return bits_; }

 private:
  size_t bits_ = 0;
};

// Field helpers: each writes `value` or reads it back, with its range.

// An unsigned field of `bits` bits; T may be any integer type that fits them (signed values
// travel as their two's-complement bit pattern).
template <class S, class T>
bool SerializeBits(S& s, T& value, int bits) {
  using U = std::make_unsigned_t<T>;
  uint32_t v = S::kReading ? 0u : static_cast<uint32_t>(static_cast<U>(value));
  if (!s.Bits(v, bits)) return false;
  if constexpr (S::kReading) value = static_cast<T>(static_cast<U>(v));
  return true;
}

// `value` travels as its difference from `base`; a value read outside [lo, hi] fails.
template <class S, class T>
bool SerializeDelta(S& s, T& value, int64_t base, int64_t lo, int64_t hi) {
  int32_t d = S::kReading ? 0 : static_cast<int32_t>(static_cast<int64_t>(value) - base);
  if (!s.Delta(d)) return false;
  if constexpr (S::kReading) {
    const int64_t v = base + d;
    if (v < lo || v > hi) return false;
    value = static_cast<T>(v);
  }
  return true;
}

// An int16 field against `base`, the full int16 range.
template <class S>
bool SerializeDelta16(S& s, int16_t& value, int64_t base) {
  return SerializeDelta(s, value, base, std::numeric_limits<int16_t>::min(),
                        std::numeric_limits<int16_t>::max());
}

template <class S, class B>
bool SerializeDeltaVec(S& s, int16_t value[3], const B base[3]) {
  for (int i = 0; i < 3; ++i) {
    if (!SerializeDelta16(s, value[i], base[i])) return false;
  }
  return true;
}

// An unsigned counter that wraps (a yaw in 1/65536 turns, a sequence number): the difference
// from `base` modulo 2^bits, sent as the shortest signed step. Reads of any step are valid.
template <class S, class T>
bool SerializeWrappingDelta(S& s, T& value, T base) {
  using Signed = std::make_signed_t<T>;
  int32_t d = S::kReading ? 0 : static_cast<int32_t>(static_cast<Signed>(value - base));
  if (!s.Delta(d)) return false;
  if constexpr (S::kReading) {
    if (d < std::numeric_limits<Signed>::min() || d > std::numeric_limits<Signed>::max()) {
      return false;
    }
    value = static_cast<T>(base + static_cast<T>(static_cast<Signed>(d)));
  }
  return true;
}

}  // namespace howl
