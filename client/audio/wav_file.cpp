#include "client/audio/wav_file.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>

namespace howl {

namespace {

constexpr uint16_t kFormatPcm = 1;
constexpr uint16_t kFormatExtensible = 0xfffe;

uint16_t Get16(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (p[1] << 8));
}
uint32_t Get32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}

bool Fail(const std::string& name, const std::string& problem, std::string* error) {
  *error = name + ": " + problem;
  return false;
}

}  // namespace

bool ParseWav(std::span<const uint8_t> bytes, const std::string& name, WavSound* out,
              std::string* error) {
  if (bytes.size() < 12 || std::memcmp(bytes.data(), "RIFF", 4) != 0 ||
      std::memcmp(bytes.data() + 8, "WAVE", 4) != 0) {
    return Fail(name, "not a WAV file (no RIFF/WAVE header)", error);
  }
  bool have_format = false;
  int rate = 0;
  size_t pos = 12;
  while (pos < bytes.size()) {
    if (bytes.size() - pos < 8) return Fail(name, "truncated chunk header", error);
    const uint8_t* header = bytes.data() + pos;
    const std::string id(reinterpret_cast<const char*>(header), 4);
    const size_t size = Get32(header + 4);
    const size_t body = pos + 8;
    if (size > bytes.size() - body) {
      return Fail(name,
                  "chunk '" + id + "' says " + std::to_string(size) + " bytes, the file has " +
                      std::to_string(bytes.size() - body) + " after its header",
                  error);
    }
    const uint8_t* p = bytes.data() + body;
    if (id == "fmt ") {
      if (size < 16) return Fail(name, "fmt chunk too short", error);
      uint16_t format = Get16(p);
      const uint16_t channels = Get16(p + 2);
      const uint32_t sample_rate = Get32(p + 4);
      const uint16_t block_align = Get16(p + 12);
      const uint16_t bits = Get16(p + 14);
      if (format == kFormatExtensible) {
        // The sub-format GUID's first two bytes carry the format tag.
        if (size < 40) return Fail(name, "extensible fmt chunk too short", error);
        format = Get16(p + 24);
      }
      if (format != kFormatPcm) {
        return Fail(name, "format " + std::to_string(format) + " is not PCM", error);
      }
      if (channels != 1) {
        return Fail(name, std::to_string(channels) + " channels; sounds must be mono", error);
      }
      if (bits != 16 || block_align != 2) {
        return Fail(name, std::to_string(bits) + "-bit samples; sounds must be 16-bit", error);
      }
      if (sample_rate < kMinWavRate || sample_rate > kMaxWavRate) {
        return Fail(name,
                    "sample rate " + std::to_string(sample_rate) + " Hz is outside " +
                        std::to_string(kMinWavRate) + ".." + std::to_string(kMaxWavRate),
                    error);
      }
      rate = static_cast<int>(sample_rate);
      have_format = true;
    } else if (id == "data") {
      if (!have_format) return Fail(name, "data chunk before the fmt chunk", error);
      if (size == 0) return Fail(name, "no samples", error);
      if (size % 2 != 0) return Fail(name, "data chunk has an odd number of bytes", error);
      WavSound sound;
      sound.sample_rate = rate;
      sound.samples.resize(size / 2);
      for (size_t i = 0; i < sound.samples.size(); ++i)
        sound.samples[i] = static_cast<int16_t>(Get16(p + 2 * i));
      *out = std::move(sound);
      return true;
    }
    // Chunks are padded to an even size.
    pos = body + size + (size & 1);
  }
  return Fail(name, have_format ? "no data chunk" : "no fmt chunk", error);
}

bool LoadWav(const std::string& path, WavSound* out, std::string* error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Fail(path, "no such file", error);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return Fail(path, "cannot open", error);
  const std::streamoff size = in.tellg();
  if (size < 0) return Fail(path, "cannot read", error);
  if (static_cast<size_t>(size) > kMaxWavBytes) {
    return Fail(path,
                std::to_string(size) + " bytes, more than the " + std::to_string(kMaxWavBytes) +
                    " a sound may have",
                error);
  }
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), size))
    return Fail(path, "cannot read", error);
  return ParseWav(bytes, path, out, error);
}

}  // namespace howl
