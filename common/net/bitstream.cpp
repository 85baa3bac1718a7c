#include "common/net/bitstream.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

namespace howl {
namespace {
uint32_t ZigZag(int32_t v) {
  return (static_cast<uint32_t>(v) << 1) ^ static_cast<uint32_t>(v >> 31);
}
int32_t UnZigZag(uint32_t v) {
  return static_cast<int32_t>((v >> 1) ^ (~(v & 1u) + 1u));
}
}  // namespace

int DeltaCodeBits(int32_t delta) {
  if (delta == 0) return 1;
  const uint32_t z = ZigZag(delta);
  return z < (1u << 6) ? 8 : (z < (1u << 11) ? 14 : 35);
}

void BitWriter::Write(uint32_t value, int bits) {
  if (bits <= 0) return;
  // Up to 32 bits at any bit offset span at most five bytes; the buffer always holds every
  // started byte, so the payload is complete after any call. The started last byte takes the
  // low bits; whole new bytes are appended (no zero fill, no resize).
  uint64_t shifted = static_cast<uint64_t>(bits >= 32 ? value : value & ((1u << bits) - 1u))
                     << (bit_count_ & 7u);
  std::vector<uint8_t>& out = *out_;
  if ((bit_count_ & 7u) != 0) {
    out.back() |= static_cast<uint8_t>(shifted);
    shifted >>= 8;
  }
  bit_count_ += static_cast<size_t>(bits);
  const size_t end = (bit_count_ + 7) >> 3;
  while (out.size() < end) {
    out.push_back(static_cast<uint8_t>(shifted));
    shifted >>= 8;
  }
}

void BitWriter::AppendBits(std::span<const uint8_t> bits, size_t begin_bit, size_t end_bit) {
  if (end_bit <= begin_bit) return;
  // Sized once; then 56 bits at a time are read from any source offset and OR-ed in at the
  // destination's offset, which together span at most eight bytes on each side.
  std::vector<uint8_t>& out = *out_;
  size_t dst = bit_count_;
  bit_count_ += end_bit - begin_bit;
  out.resize((bit_count_ + 7) >> 3);
  uint8_t* const dst_bytes = out.data();
  const size_t dst_size = out.size();
  for (size_t pos = begin_bit; pos < end_bit;) {
    const size_t n = std::min<size_t>(56, end_bit - pos);
    const size_t first = pos >> 3;
    const size_t last = std::min(bits.size(), (pos + n + 7) >> 3);
    uint64_t window = 0;
    if (std::endian::native == std::endian::little && first + 8 <= bits.size()) {
      std::memcpy(&window, bits.data() + first, 8);
    } else {
      for (size_t i = 0; first + i < last; ++i)
        window |= static_cast<uint64_t>(bits[first + i]) << (8 * i);
    }
    window >>= pos & 7u;
    window &= (uint64_t{1} << n) - 1u;
    const size_t at = dst >> 3;
    const uint64_t placed = window << (dst & 7u);  // at most 7 + 56 bits
    if constexpr (std::endian::native == std::endian::little) {
      if (at + 8 <= dst_size) {
        // One unaligned word read, OR and write; the bytes past the chunk are still zero.
        uint64_t word = 0;
        std::memcpy(&word, dst_bytes + at, 8);
        word |= placed;
        std::memcpy(dst_bytes + at, &word, 8);
        pos += n;
        dst += n;
        continue;
      }
    }
    const size_t span = ((dst & 7u) + n + 7) >> 3;
    for (size_t i = 0; i < span && at + i < dst_size; ++i)
      dst_bytes[at + i] |= static_cast<uint8_t>(placed >> (8 * i));
    pos += n;
    dst += n;
  }
}

void BitWriter::WriteDelta(int32_t delta) {
  if (delta == 0) {
    Write(0, 1);
    return;
  }
  const uint32_t z = ZigZag(delta);
  if (z < (1u << 6)) {
    Write(0b01, 2);  // read back as bits 1, 0
    Write(z, 6);
  } else if (z < (1u << 11)) {
    Write(0b011, 3);
    Write(z, 11);
  } else {
    Write(0b111, 3);
    Write(z, 32);
  }
}

bool BitReader::Read(int bits, uint32_t* value) {
  if (failed_ || bits < 0 || bits > 32 || bit_pos_ + static_cast<size_t>(bits) > in_.size() * 8) {
    failed_ = true;
    return false;
  }
  if (bits == 0) {
    *value = 0;
    return true;
  }
  const size_t first = bit_pos_ >> 3;
  const size_t end = (bit_pos_ + static_cast<size_t>(bits) + 7) >> 3;
  uint64_t window = 0;
  if (std::endian::native == std::endian::little && first + 8 <= in_.size()) {
    // At most 7 + 32 bits: one unaligned word read holds them.
    std::memcpy(&window, in_.data() + first, 8);
  } else {
    for (size_t i = 0; first + i < end; ++i)
      window |= static_cast<uint64_t>(in_[first + i]) << (8 * i);
  }
  window >>= bit_pos_ & 7u;
  *value = static_cast<uint32_t>(bits >= 32 ? window : window & ((1u << bits) - 1u));
  bit_pos_ += static_cast<size_t>(bits);
  return true;
}

bool BitReader::ReadBool(bool* b) {
  uint32_t v = 0;
  if (!Read(1, &v)) return false;
  *b = v != 0;
  return true;
}

bool BitReader::ReadDelta(int32_t* delta) {
  uint32_t bit = 0;
  if (!Read(1, &bit)) return false;
  if (bit == 0) {
    *delta = 0;
    return true;
  }
  if (!Read(1, &bit)) return false;
  uint32_t z = 0;
  if (bit == 0) {
    if (!Read(6, &z)) return false;
  } else {
    if (!Read(1, &bit)) return false;
    if (!Read(bit == 0 ? 11 : 32, &z)) return false;
  }
  *delta = UnZigZag(z);
  return true;
}

bool BitReader::AtEnd() const {
  if (failed_) return false;
  const size_t total = in_.size() * 8;
  if (total - bit_pos_ >= 8) return false;
  for (size_t p = bit_pos_; p < total; ++p) {
    if ((in_[p >> 3] >> (p & 7u)) & 1u) return false;
  }
  return true;
}

}  // namespace howl
