#include "common/world/gltf_file.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <tiny_gltf.h>

#include "common/world/image_decode.hpp"

namespace howl {
namespace {

bool SkipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
               const unsigned char*, int, void*) {
  return true;
}

struct DecodeContext {
  // The model tinygltf is filling: its buffers and buffer views are parsed before its images.
  const tinygltf::Model* model = nullptr;
  long long pixels = 0;  // decoded so far, all images of the file
};

bool DecodeImage(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
                 const unsigned char* bytes, int size, void* user) {
  DecodeContext& ctx = *static_cast<DecodeContext*>(user);
  const auto fail = [&](const std::string& why) {
    if (err) *err += "image " + std::to_string(index) + ": " + why + "\n";
    return false;
  };
  size_t length = size > 0 ? static_cast<size_t>(size) : 0;
  if (image->bufferView >= 0) {
    // tinygltf passes &buffer.data[byteOffset] and byteLength without checking either against
    // the buffer, so the range is taken from the model once it is known to lie inside.
    const tinygltf::Model& m = *ctx.model;
    if (static_cast<size_t>(image->bufferView) >= m.bufferViews.size()) {
      return fail("buffer view " + std::to_string(image->bufferView) + " does not exist");
    }
    const tinygltf::BufferView& view = m.bufferViews[static_cast<size_t>(image->bufferView)];
    if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= m.buffers.size()) {
      return fail("buffer view " + std::to_string(image->bufferView) + " has no buffer");
    }
    const std::vector<unsigned char>& data = m.buffers[static_cast<size_t>(view.buffer)].data;
    if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset) {
      return fail("buffer view " + std::to_string(image->bufferView) + " lies outside its buffer");
    }
    bytes = data.data() + view.byteOffset;
    length = view.byteLength;
  }
  std::string why;
  int width = 0, height = 0;
  if (!PeekImageSize(bytes, length, &width, &height, &why)) return fail(why);
  const long long pixels = static_cast<long long>(width) * height;
  if (pixels > kMaxGltfImagePixels - ctx.pixels) {
    return fail("the file's images hold more than " + std::to_string(kMaxGltfImagePixels) +
                " pixels");
  }
  Rgba8Image decoded;
  if (!DecodeImageRgba8(bytes, length, kMaxGltfImageSide, &decoded, &why)) return fail(why);
  ctx.pixels += pixels;
  image->width = decoded.width;
  image->height = decoded.height;
  image->component = 4;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image = std::move(decoded.rgba);
  return true;
}

// tinygltf's messages are newline-separated lines; one line each, joined with "; ".
std::string JoinLines(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' '))
      line.pop_back();
    if (line.empty()) continue;
    if (!out.empty()) out += "; ";
    out += line;
  }
  return out;
}

bool Fail(const std::string& path, const std::string& problem, std::string* error) {
  if (error) *error = path + ": " + problem;
  return false;
}

}  // namespace

bool ReadGltfFile(const std::string& path, tinygltf::Model* out, std::string* error,
                  GltfImages images) {
  if (out == nullptr) return Fail(path, "no output model given", error);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return Fail(path, "is a folder, not a glTF file", error);
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) return Fail(path, "cannot open file (missing or unreadable)", error);
  char magic[4] = {};
  file.read(magic, 4);
  const bool binary = file.gcount() == 4 && std::memcmp(magic, "glTF", 4) == 0;
  file.close();

  tinygltf::TinyGLTF gltf;
  tinygltf::Model model;
  DecodeContext decode;
  decode.model = &model;
  if (images == GltfImages::kDecodeRgba8) {
    gltf.SetImageLoader(DecodeImage, &decode);
  } else {
    gltf.SetImageLoader(SkipImage, nullptr);
  }
  std::string err, warn;
  bool ok = false;
  try {
    ok = binary ? gltf.LoadBinaryFromFile(&model, &err, &warn, path)
                : gltf.LoadASCIIFromFile(&model, &err, &warn, path);
  } catch (const std::exception& e) {
    // nlohmann::json throws on some malformed inputs that tinygltf does not catch.
    err += std::string("\n") + e.what();
    ok = false;
  } catch (...) {
    err += "\nunknown exception while parsing";
    ok = false;
  }
  if (!ok) {
    std::string problem = JoinLines(err);
    if (problem.empty()) problem = "unknown error";
    const std::string warnings = JoinLines(warn);
    if (!warnings.empty()) problem += " (warnings: " + warnings + ")";
    return Fail(path, "glTF parse error: " + problem, error);
  }
  *out = std::move(model);
  return true;
}

}  // namespace howl
