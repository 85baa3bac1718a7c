#include "common/world/image_decode.hpp"

#include <png.h>
#include <turbojpeg.h>

#include <cstring>
#include <memory>

namespace howl {
namespace {

enum class Format { kNone, kPng, kJpeg };

Format Sniff(const uint8_t* bytes, size_t size) {
  static const uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size >= 8 && std::memcmp(bytes, kPngSignature, 8) == 0) return Format::kPng;
  // SOI followed by the first marker's prefix.
  if (size >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff) return Format::kJpeg;
  return Format::kNone;
}

struct TjHandleDeleter {
  void operator()(void* handle) const { tjDestroy(handle); }
};
using TjHandle = std::unique_ptr<void, TjHandleDeleter>;

// png_image_begin_read_from_memory has parsed the header once it returns true; the caller owns
// `image` from then on and must finish or free it.
bool BeginPng(const uint8_t* bytes, size_t size, png_image* image, std::string* why) {
  std::memset(image, 0, sizeof(*image));
  image->version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(image, bytes, size)) {
    *why = std::string("not a PNG or JPEG image (libpng: ") + image->message + ")";
    png_image_free(image);
    return false;
  }
  return true;
}

bool PeekJpeg(tjhandle handle, const uint8_t* bytes, size_t size, int* width, int* height,
              std::string* why) {
  int subsampling = 0, colorspace = 0;
  if (tjDecompressHeader3(handle, bytes, static_cast<unsigned long>(size), width, height,
                          &subsampling, &colorspace) != 0) {
    *why = std::string("not a PNG or JPEG image (libjpeg-turbo: ") + tjGetErrorStr2(handle) + ")";
    return false;
  }
  // A stream that ends before its frame header is no error to TurboJPEG: it reports no size.
  if (*width <= 0 || *height <= 0) {
    *why = "not a PNG or JPEG image (libjpeg-turbo: no frame header)";
    return false;
  }
  return true;
}

bool CheckSide(int width, int height, int max_side, std::string* why) {
  if (width <= 0 || height <= 0 || width > max_side || height > max_side) {
    *why = std::to_string(width) + "x" + std::to_string(height) + " pixels, at most " +
           std::to_string(max_side) + " on a side are read";
    return false;
  }
  return true;
}

bool DecodePng(const uint8_t* bytes, size_t size, int max_side, Rgba8Image* out, std::string* why) {
  png_image image;
  if (!BeginPng(bytes, size, &image, why)) return false;
  // Compared as libpng's unsigned sides, so no side over INT_MAX wraps before the check.
  const png_uint_32 limit = static_cast<png_uint_32>(max_side > 0 ? max_side : 0);
  if (image.width > limit || image.height > limit) {
    *why = std::to_string(image.width) + "x" + std::to_string(image.height) + " pixels, at most " +
           std::to_string(max_side) + " on a side are read";
    png_image_free(&image);
    return false;
  }
  const int width = static_cast<int>(image.width), height = static_cast<int>(image.height);
  image.format = PNG_FORMAT_RGBA;
  std::vector<uint8_t> rgba(PNG_IMAGE_SIZE(image));
  // Row stride 0: packed rows, top to bottom. No background: RGBA keeps the alpha channel.
  if (!png_image_finish_read(&image, nullptr, rgba.data(), 0, nullptr)) {
    *why = std::string("image does not decode (libpng: ") + image.message + ")";
    png_image_free(&image);
    return false;
  }
  out->width = width;
  out->height = height;
  out->rgba = std::move(rgba);
  return true;
}

bool DecodeJpeg(const uint8_t* bytes, size_t size, int max_side, Rgba8Image* out,
                std::string* why) {
  TjHandle handle(tjInitDecompress());
  if (handle == nullptr) {
    *why = "libjpeg-turbo cannot start a decompressor";
    return false;
  }
  int width = 0, height = 0;
  if (!PeekJpeg(handle.get(), bytes, size, &width, &height, why)) return false;
  if (!CheckSide(width, height, max_side, why)) return false;
  std::vector<uint8_t> rgba(static_cast<size_t>(width) * static_cast<size_t>(height) * 4);
  // LIMITSCANS refuses progressive files with more than 500 scans, which otherwise take
  // unbounded time on a few hundred bytes; STOPONWARNING refuses a corrupt file instead of
  // drawing a half-grey texture.
  const int flags = TJFLAG_ACCURATEDCT | TJFLAG_LIMITSCANS | TJFLAG_STOPONWARNING;
  if (tjDecompress2(handle.get(), bytes, static_cast<unsigned long>(size), rgba.data(), width, 0,
                    height, TJPF_RGBA, flags) != 0) {
    *why =
        std::string("image does not decode (libjpeg-turbo: ") + tjGetErrorStr2(handle.get()) + ")";
    return false;
  }
  out->width = width;
  out->height = height;
  out->rgba = std::move(rgba);
  return true;
}

}  // namespace

bool PeekImageSize(const uint8_t* bytes, size_t size, int* width, int* height, std::string* why) {
  if (bytes == nullptr || size == 0) {
    *why = "no image bytes";
    return false;
  }
  switch (Sniff(bytes, size)) {
    case Format::kPng: {
      png_image image;
      if (!BeginPng(bytes, size, &image, why)) return false;
      *width = image.width > 0x7fffffffu ? -1 : static_cast<int>(image.width);
      *height = image.height > 0x7fffffffu ? -1 : static_cast<int>(image.height);
      png_image_free(&image);
      return true;
    }
    case Format::kJpeg: {
      TjHandle handle(tjInitDecompress());
      if (handle == nullptr) {
        *why = "libjpeg-turbo cannot start a decompressor";
        return false;
      }
      return PeekJpeg(handle.get(), bytes, size, width, height, why);
    }
    case Format::kNone:
      break;
  }
  *why = "not a PNG or JPEG image (no PNG signature or JPEG start-of-image marker)";
  return false;
}

bool DecodeImageRgba8(const uint8_t* bytes, size_t size, int max_side, Rgba8Image* out,
                      std::string* why) {
  if (bytes == nullptr || size == 0) {
    *why = "no image bytes";
    return false;
  }
  switch (Sniff(bytes, size)) {
    case Format::kPng:
      return DecodePng(bytes, size, max_side, out, why);
    case Format::kJpeg:
      return DecodeJpeg(bytes, size, max_side, out, why);
    case Format::kNone:
      break;
  }
  *why = "not a PNG or JPEG image (no PNG signature or JPEG start-of-image marker)";
  return false;
}

}  // namespace howl
