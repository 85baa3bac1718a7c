// The one place glTF 2.0 files are read (levels and characters): tinygltf behind a function that
// never throws and whose failures name the file and the problem.
#pragma once

#include <string>

namespace tinygltf {
class Model;
}

namespace howl {

// What ReadGltfFile does with the file's images.
enum class GltfImages {
  // Not decoded; every tinygltf::Image keeps an empty `image` (levels draw no textures, and it
  // keeps their files away from the image decoder).
  kSkip,
  // Each image (a buffer view, a data URI or an external file beside the glTF file) decoded
  // from PNG or JPEG to 8-bit RGBA, rows top to bottom: `image` holds width * height * 4 bytes,
  // `component` 4, `bits` 8. An image whose bytes do not decode, whose buffer view lies outside
  // its buffer, or that is larger than kMaxGltfImageSide on a side or than kMaxGltfImagePixels
  // with the file's other images, fails the read. An external file that cannot be read is left
  // empty with its `uri` set (tinygltf's warning), for the caller to refuse if it uses it.
  kDecodeRgba8,
};
inline constexpr int kMaxGltfImageSide = 8192;                // pixels
inline constexpr long long kMaxGltfImagePixels = 64ll << 20;  // all images of one file

// Reads the glTF file at `path` into *out. The binary (GLB) parser reads a file that starts with
// the GLB magic "glTF", the JSON parser any other, whatever the extension. Buffers are loaded,
// external ones relative to the file's folder; images as `images` says.
// On failure returns false and sets *error to "<path>: <problem>" with tinygltf's errors and
// warnings joined: the path is missing or unreadable, is a folder, or does not parse (including
// any exception tinygltf or nlohmann::json throws on malformed input), or an image does not
// decode (kDecodeRgba8).
bool ReadGltfFile(const std::string& path, tinygltf::Model* out, std::string* error,
                  GltfImages images = GltfImages::kSkip);

}  // namespace howl
