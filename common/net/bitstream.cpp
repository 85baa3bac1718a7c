#include "common/net/bitstream.hpp"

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
  for (int i = 0; i < bits; ++i) {
    if ((bit_count_ & 7u) == 0) out_->push_back(0);
    if ((value >> i) & 1u) out_->back() |= static_cast<uint8_t>(1u << (bit_count_ & 7u));
    ++bit_count_;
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
  uint32_t v = 0;
  for (int i = 0; i < bits; ++i) {
    const uint32_t bit = (in_[bit_pos_ >> 3] >> (bit_pos_ & 7u)) & 1u;
    v |= bit << i;
    ++bit_pos_;
  }
  *value = v;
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
