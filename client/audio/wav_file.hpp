// Reading WAV files: RIFF WAVE with 16-bit PCM, one channel (what howl-gen-sounds writes and
// what OpenAL positions in 3D). Every read is bounded by the bytes at hand; anything else is
// refused with a message naming the file and the problem.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace howl {

struct WavSound {
  int sample_rate = 0;           // samples per second
  std::vector<int16_t> samples;  // mono, signed 16-bit
  float DurationS() const {      // seconds
    return sample_rate > 0 ? static_cast<float>(samples.size()) / sample_rate : 0.0f;
  }
};

// Sounds are short effects: a larger file is refused rather than read.
inline constexpr size_t kMaxWavBytes = 8u << 20;
inline constexpr int kMinWavRate = 8000, kMaxWavRate = 192000;  // samples per second

// Parses the bytes of a WAV file; `name` (the file) prefixes *error. False, *out unchanged, when:
// no RIFF/WAVE header; a chunk runs past the end; no fmt chunk before the data chunk; the
// format is not PCM (plain or extensible), not one channel, not 16 bits, or a rate outside
// kMinWavRate..kMaxWavRate; the data chunk is missing, empty or an odd number of bytes.
bool ParseWav(std::span<const uint8_t> bytes, const std::string& name, WavSound* out,
              std::string* error);

// Reads and parses `path`; false with *error when it cannot be read, is larger than
// kMaxWavBytes, or ParseWav refuses it.
bool LoadWav(const std::string& path, WavSound* out, std::string* error);

}  // namespace howl
