#include "common/world/image_decode.hpp"

#include <climits>

// PNG and JPEG are the image formats of core glTF 2.0; the other decoders stay out. Static
// linkage keeps these symbols apart from libstb's, which tinygltf's shared library links.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#define STBI_NO_LINEAR
#define STBI_NO_HDR
// stb_image refuses larger images before it allocates for them.
#define STBI_MAX_DIMENSIONS 16384
#include <stb_image.h>

namespace howl {

bool PeekImageSize(const uint8_t* bytes, size_t size, int* width, int* height, std::string* why) {
  if (bytes == nullptr || size == 0 || size > INT_MAX) {
    *why = "no image bytes or more than 2 GiB of them";
    return false;
  }
  int channels = 0;
  if (!stbi_info_from_memory(bytes, static_cast<int>(size), width, height, &channels)) {
    *why = std::string("not a PNG or JPEG image (") + stbi_failure_reason() + ")";
    return false;
  }
  return true;
}

bool DecodeImageRgba8(const uint8_t* bytes, size_t size, int max_side, Rgba8Image* out,
                      std::string* why) {
  int width = 0, height = 0;
  if (!PeekImageSize(bytes, size, &width, &height, why)) return false;
  if (width <= 0 || height <= 0 || width > max_side || height > max_side) {
    *why = std::to_string(width) + "x" + std::to_string(height) + " pixels, at most " +
           std::to_string(max_side) + " on a side are read";
    return false;
  }
  int channels = 0;
  stbi_uc* pixels =
      stbi_load_from_memory(bytes, static_cast<int>(size), &width, &height, &channels, 4);
  if (pixels == nullptr) {
    *why = std::string("image does not decode (") + stbi_failure_reason() + ")";
    return false;
  }
  out->width = width;
  out->height = height;
  out->rgba.assign(pixels, pixels + static_cast<size_t>(width) * static_cast<size_t>(height) * 4);
  stbi_image_free(pixels);
  return true;
}

}  // namespace howl
