// The one place glTF 2.0 files are read (levels and characters): tinygltf behind a function that
// never throws and whose failures name the file and the problem.
#pragma once

#include <string>

namespace tinygltf {
class Model;
}

namespace howl {

// Reads the glTF file at `path` into *out. The binary (GLB) parser reads a file that starts with
// the GLB magic "glTF", the JSON parser any other, whatever the extension. Images are not
// decoded (nothing here draws textures, and it keeps hostile files away from the image
// decoders); buffers are loaded, external ones relative to the file's folder.
// On failure returns false and sets *error to "<path>: <problem>" with tinygltf's errors and
// warnings joined: the path is missing or unreadable, is a folder, or does not parse (including
// any exception tinygltf or nlohmann::json throws on malformed input).
bool ReadGltfFile(const std::string& path, tinygltf::Model* out, std::string* error);

}  // namespace howl
