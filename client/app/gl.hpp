// The thin GL layer: shader programs, vertex/index buffers with their VAO, and the few pieces of
// pipeline state the renderer switches. The only code besides the ImGui OpenGL3 backend that
// calls OpenGL. GL 3.3 core through libepoxy.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace howl::gl {

// Reports the context's version and renderer strings ("4.5 (Core Profile) Mesa 22.3.6",
// "llvmpipe ..."); false with *error when the context is older than 3.3.
bool CheckContext(std::string* version, std::string* renderer, std::string* error);

class Shader {
 public:
  Shader() = default;
  Shader(const Shader&) = delete;
  Shader& operator=(const Shader&) = delete;
  ~Shader();

  // Compiles and links `vertex_path` + `fragment_path`. *error names the file that is missing or
  // failed to compile, with the driver's log.
  bool Load(const std::string& vertex_path, const std::string& fragment_path, std::string* error);
  void Use() const;

  void Set(const char* name, int value);
  void Set(const char* name, float value);
  void Set(const char* name, const glm::vec2& value);
  void Set(const char* name, const glm::vec3& value);
  void Set(const char* name, const glm::vec4& value);
  void Set(const char* name, const glm::mat4& value);
  void SetArray(const char* name, const glm::mat4* values, int count);

 private:
  int Location(const char* name);
  uint32_t program_ = 0;
  std::unordered_map<std::string, int> locations_;
};

enum class AttribType { kFloat, kUInt8, kUInt16 };

// One vertex attribute inside an interleaved vertex. Integer attributes (joint indices) reach the
// shader as ivec/uvec; the others as float vectors (normalised when `normalized`).
struct VertexAttrib {
  uint32_t location = 0;
  int components = 3;
  AttribType type = AttribType::kFloat;
  size_t offset = 0;  // bytes from the start of a vertex
  bool integer = false;
  bool normalized = false;
};

enum class Primitive { kTriangles, kLines };

// A VAO with one interleaved vertex buffer and an optional 32-bit index buffer.
class Mesh {
 public:
  Mesh() = default;
  Mesh(const Mesh&) = delete;
  Mesh& operator=(const Mesh&) = delete;
  ~Mesh();

  // `dynamic` buffers are refilled every frame with Update().
  void Create(size_t stride, const std::vector<VertexAttrib>& attribs, bool dynamic);
  void Update(const void* vertices, size_t vertex_count, const uint32_t* indices,
              size_t index_count);
  // Draws `count` indices from `first` (or vertices when there is no index buffer); count 0
  // draws everything.
  void Draw(Primitive primitive, uint32_t first = 0, uint32_t count = 0) const;
  size_t vertex_count() const { return vertex_count_; }
  size_t index_count() const { return index_count_; }

 private:
  uint32_t vao_ = 0, vbo_ = 0, ibo_ = 0;
  size_t stride_ = 0;
  size_t vertex_count_ = 0, index_count_ = 0;
  bool dynamic_ = false;
};

// A square depth texture rendered from the sun and sampled with hardware depth comparison
// (sampler2DShadow) for shadows.
class DepthTarget {
 public:
  DepthTarget() = default;
  DepthTarget(const DepthTarget&) = delete;
  DepthTarget& operator=(const DepthTarget&) = delete;
  ~DepthTarget();

  bool Create(int size, std::string* error);
  // Redirects drawing into the depth texture (cleared to far) until EndWrite.
  void BeginWrite();
  void EndWrite();
  void BindTexture(int unit) const;
  int size() const { return size_; }

 private:
  uint32_t fbo_ = 0, texture_ = 0;
  int size_ = 0;
};

// GL texture wrap modes (the same values as glTF samplers use).
inline constexpr int kWrapRepeat = 10497;          // GL_REPEAT
inline constexpr int kWrapClampToEdge = 33071;     // GL_CLAMP_TO_EDGE
inline constexpr int kWrapMirroredRepeat = 33648;  // GL_MIRRORED_REPEAT

// An 8-bit RGBA colour texture holding sRGB-encoded texels (sampled as linear RGB), with mipmaps.
class Texture {
 public:
  Texture() = default;
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;
  ~Texture();

  // `rgba` holds width * height * 4 bytes, its first row at texture coordinate t = 0. `wrap_s`
  // and `wrap_t` are kWrap* modes; any other value repeats.
  void Create(int width, int height, const uint8_t* rgba, int wrap_s, int wrap_t);
  void Bind(int unit) const;

 private:
  uint32_t texture_ = 0;
};

// Draws one triangle covering the screen; the vertex shader derives it from gl_VertexID.
void DrawFullscreenTriangle();

enum class Blend { kNone, kAlpha, kAdditive };

void Viewport(int width, int height);
void Clear(const glm::vec4& color);
void ClearDepth();
void SetDepthTest(bool on);
void SetDepthWrite(bool on);
void SetCullBackFaces(bool on);
void SetBlend(Blend blend);
// Reads the back buffer as RGBA8, rows top to bottom (as image files store them).
void ReadPixels(int width, int height, std::vector<uint8_t>* rgba);

}  // namespace howl::gl
