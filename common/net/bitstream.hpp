// Bit-level writer and bounded reader for the compressed parts of snapshots and inputs.
// Values are written least significant bit first.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace howl {

// Bits WriteDelta spends on `delta`.
int DeltaCodeBits(int32_t delta);

class BitWriter {
 public:
  explicit BitWriter(std::vector<uint8_t>* out) : out_(out) { out_->clear(); }
  // Writes the low `bits` bits of `value` (bits in [0, 32]).
  void Write(uint32_t value, int bits);
  void WriteBool(bool b) { Write(b ? 1u : 0u, 1); }
  // Signed delta in a variable-length code: 1 bit for 0, 8 bits for |d| < 32, 14 bits for
  // |d| < 1024, 35 bits otherwise. Most deltas between snapshots are in the short classes.
  void WriteDelta(int32_t delta);
  // Appends bits [begin_bit, end_bit) of `bits`, a buffer another BitWriter wrote.
  void AppendBits(std::span<const uint8_t> bits, size_t begin_bit, size_t end_bit);
  size_t BitCount() const { return bit_count_; }

 private:
  std::vector<uint8_t>* out_;
  size_t bit_count_ = 0;
};

class BitReader {
 public:
  explicit BitReader(std::span<const uint8_t> in) : in_(in) {}
  // Every read returns false past the end; after one failure all further reads fail.
  bool Read(int bits, uint32_t* value);
  bool ReadBool(bool* b);
  bool ReadDelta(int32_t* delta);
  // True when only zero padding bits (fewer than 8) remain.
  bool AtEnd() const;

 private:
  std::span<const uint8_t> in_;
  size_t bit_pos_ = 0;
  bool failed_ = false;
};

}  // namespace howl
