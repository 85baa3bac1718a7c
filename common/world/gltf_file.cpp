#include "common/world/gltf_file.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <tiny_gltf.h>

namespace howl {
namespace {

bool SkipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
               const unsigned char*, int, void*) {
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

bool ReadGltfFile(const std::string& path, tinygltf::Model* out, std::string* error) {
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
  gltf.SetImageLoader(SkipImage, nullptr);
  tinygltf::Model model;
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
