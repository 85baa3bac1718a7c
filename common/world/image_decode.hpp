// PNG and JPEG decoding to 8-bit RGBA for glTF images, with stb_image (Debian's libstb-dev
// header) compiled into this library alone, so a sanitized or fuzzing build instruments it too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace howl {

struct Rgba8Image {
  int width = 0;              // pixels
  int height = 0;             // pixels
  std::vector<uint8_t> rgba;  // width * height * 4 bytes, rows top to bottom
};

// Reads the size of the PNG or JPEG in `bytes` without decoding it. Returns false with *why
// (stb_image's reason) when the bytes are not one.
bool PeekImageSize(const uint8_t* bytes, size_t size, int* width, int* height, std::string* why);

// Decodes the PNG or JPEG in `bytes` (any channel count or bit depth) to 8-bit RGBA. Returns false
// with *why when the bytes do not decode or a side is over `max_side` pixels.
bool DecodeImageRgba8(const uint8_t* bytes, size_t size, int max_side, Rgba8Image* out,
                      std::string* why);

}  // namespace howl
