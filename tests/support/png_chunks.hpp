// PNG chunk surgery for tests and fuzz seeds: files that are valid PNG yet unusual in ways an
// encoder rarely writes (an empty IDAT chunk, say), built from an ordinary encoder's output.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace howl::test {

// CRC-32 as PNG chunks carry it (ISO 3309, over the chunk type and data).
inline uint32_t PngCrc(const std::string& bytes) {
  uint32_t crc = 0xffffffffu;
  for (unsigned char c : bytes) {
    crc ^= c;
    for (int k = 0; k < 8; ++k)
      crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xffffffffu;
}

// One chunk: big-endian length, type, data, CRC.
inline std::string PngChunk(const std::string& type, const std::string& data) {
  std::string chunk;
  const auto put32 = [&chunk](uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8)
      chunk.push_back(static_cast<char>((v >> shift) & 0xff));
  };
  put32(static_cast<uint32_t>(data.size()));
  chunk += type + data;
  put32(PngCrc(type + data));
  return chunk;
}

// `png` with a zero-length IDAT chunk inserted before its first IDAT: still a valid PNG of the
// same pixels (the image data is the concatenation of every IDAT's data). Returns "" when `png`
// has no IDAT.
inline std::string WithEmptyFirstIdat(const std::string& png) {
  const size_t idat = png.find("IDAT");
  if (idat == std::string::npos || idat < 4) return "";
  const size_t chunk_start = idat - 4;  // the chunk's length field
  return png.substr(0, chunk_start) + PngChunk("IDAT", "") + png.substr(chunk_start);
}

}  // namespace howl::test
