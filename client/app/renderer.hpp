// Draws one frame from a RenderFrame: sky, the lit arena with sun shadows, skinned characters,
// targets, glowing lasers and sparks, and the IK debug overlay. Owns every GL resource it uses;
// knows nothing about the network or the game rules.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/type_precision.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "client/app/gl.hpp"

namespace howl {

struct Level;

inline constexpr int kMaxJoints = 96;  // keep equal to kMaxJoints in the skinned shaders

// A base colour texture of a skinned model.
struct TextureData {
  int width = 0, height = 0;  // pixels
  std::vector<uint8_t> rgba;  // width * height * 4 bytes, sRGB-encoded, rows top to bottom
  int wrap_s = gl::kWrapRepeat, wrap_t = gl::kWrapRepeat;  // glTF sampler wrap modes
};

// One material's range of a skinned model's indices, drawn with its base colour.
struct SkinnedPartData {
  uint32_t first_index = 0, index_count = 0;  // into SkinnedMeshData::indices
  glm::vec4 base_color{1.0f};                 // linear RGBA factor
  int texture = -1;  // into SkinnedMeshData::textures; -1 draws with a white texel
};

// A skinned model in its bind pose, model space, metres. A surface point's albedo is
// texture(uv) * part base_color * vertex color.
struct SkinnedMeshData {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;        // texture coordinates, (0, 0) the image's top-left corner
  std::vector<glm::vec3> colors;     // linear RGB vertex colours
  std::vector<glm::u16vec4> joints;  // skin joint indices
  std::vector<glm::vec4> weights;
  std::vector<uint32_t> indices;  // triangle list
  std::vector<SkinnedPartData> parts;
  std::vector<TextureData> textures;
};

struct CharacterDraw {
  glm::mat4 model{1.0f};          // model -> world
  std::vector<glm::mat4> joints;  // skinning matrices (model space posed * inverse bind)
  // The player's coat, linear RGB: multiplies the model's own albedo (texture, base colour and
  // vertex colours), so its pattern still shows through.
  glm::vec3 tint{1.0f};
  // 1 solid; less drops that share of its pixels (the local player when the camera is pressed
  // close to it), so what it would hide shows through. Its shadow stays whole.
  float opacity = 1.0f;
};

// A lit box: the unit cube (-0.5..0.5 on each axis) placed by `model` (scale, rotation and
// position to world metres).
struct BoxDraw {
  glm::mat4 model{1.0f};
  glm::vec4 color{1.0f};  // linear RGBA
};

struct SphereDraw {
  glm::vec3 center{0.0f};  // world metres
  float radius = 0.1f;     // metres
  glm::vec4 color{1.0f};   // linear RGBA
  float emissive = 0.0f;   // 0 lit, 1 self-lit
};

// A camera-facing glowing ribbon (additive).
struct BeamDraw {
  glm::vec3 from{0.0f}, to{0.0f};  // world metres
  glm::vec4 color{1.0f};           // linear RGB; alpha scales the glow
  float width = 0.1f;              // metres
};

// A round additive glow facing the camera.
struct GlowDraw {
  glm::vec3 center{0.0f};
  float radius = 0.5f;
  glm::vec4 color{1.0f};
};

struct LineDraw {
  glm::vec3 a{0.0f}, b{0.0f};  // world metres
  glm::vec4 color{1.0f};
};

struct RenderFrame {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
  glm::vec3 eye{0.0f};  // camera position, world metres
  std::vector<CharacterDraw> characters;
  std::vector<SphereDraw> spheres;  // lit, depth-tested (targets)
  std::vector<BoxDraw> boxes;       // lit, depth-tested, casting shadows (guns on armless rigs)
  std::vector<GlowDraw> glows;
  std::vector<BeamDraw> beams;
  // Debug overlay, drawn over everything so it shows through bodies.
  bool debug = false;
  std::vector<SphereDraw> debug_spheres;
  std::vector<LineDraw> debug_lines;
};

struct RenderStats {
  int draw_calls = 0;
  int triangles = 0;
};

class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Loads the shaders from `shader_dir`; *error names a missing or broken file.
  bool Init(const std::string& shader_dir, std::string* error);
  void SetLevel(const Level& level);
  void SetCharacterModel(const SkinnedMeshData& model);
  // Renders into the window's back buffer of `width` x `height` pixels.
  void Draw(const RenderFrame& frame, int width, int height);
  const RenderStats& stats() const { return stats_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RenderStats stats_;
};

}  // namespace howl
