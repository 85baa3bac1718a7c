// PNG and JPEG decoding to 8-bit RGBA for glTF images. PNG goes through libpng's simplified API and
// JPEG through libjpeg-turbo's TurboJPEG API (Debian's libpng16 and libturbojpeg): both are fuzzed
// continuously upstream, and both check every length they read, so no file reaches undefined
// behaviour in them.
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

// Reads the size of the PNG or JPEG in `bytes` from its header, without decoding it. Returns false
// with *why (naming the format and the decoder's reason) when the bytes are not one.
bool PeekImageSize(const uint8_t* bytes, size_t size, int* width, int* height, std::string* why);

// Decodes the PNG or JPEG in `bytes` (any channel count or bit depth) to 8-bit RGBA. Returns false
// with *why when the bytes do not decode or a side is over `max_side` pixels; the size is checked
// before the pixels are allocated.
bool DecodeImageRgba8(const uint8_t* bytes, size_t size, int max_side, Rgba8Image* out,
                      std::string* why);

}  // namespace howl
