#include "client/app/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <glm/gtc/matrix_transform.hpp>

#include "common/world/level.hpp"

namespace howl {

namespace {

// Lighting of the arena: a low warm sun and a cool sky, in linear RGB.
const glm::vec3 kSunDir = glm::normalize(glm::vec3(0.45f, 0.8f, 0.35f));
const glm::vec3 kSunColor(1.05f, 0.95f, 0.82f);
const glm::vec3 kSkyAmbient(0.30f, 0.36f, 0.46f);
const glm::vec3 kGroundAmbient(0.16f, 0.14f, 0.12f);
const glm::vec3 kZenith(0.16f, 0.32f, 0.62f);
const glm::vec3 kHorizon(0.62f, 0.70f, 0.80f);
constexpr float kFogDensity = 0.006f;  // per metre
constexpr int kShadowMapSize = 2048;   // texels

struct LitVertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec3 color;
};

struct SkinnedVertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec3 color;
  glm::u16vec4 joints;
  glm::vec4 weights;
  glm::vec2 uv;
};

// Texture units: the shadow map, then the base colour texture.
constexpr int kShadowUnit = 0;
constexpr int kBaseColorUnit = 1;

struct BeamVertex {
  glm::vec3 position;
  glm::vec4 color;
  float across;
};

std::vector<gl::VertexAttrib> LitLayout() {
  return {{0, 3, gl::AttribType::kFloat, offsetof(LitVertex, position)},
          {1, 3, gl::AttribType::kFloat, offsetof(LitVertex, normal)},
          {2, 3, gl::AttribType::kFloat, offsetof(LitVertex, color)}};
}

void MakeSphere(int rings, int segments, std::vector<LitVertex>* vertices,
                std::vector<uint32_t>* indices) {
  for (int r = 0; r <= rings; ++r) {
    const float phi = static_cast<float>(M_PI) * static_cast<float>(r) / static_cast<float>(rings);
    for (int s = 0; s <= segments; ++s) {
      const float theta =
          2.0f * static_cast<float>(M_PI) * static_cast<float>(s) / static_cast<float>(segments);
      const glm::vec3 n(std::sin(phi) * std::cos(theta), std::cos(phi),
                        std::sin(phi) * std::sin(theta));
      vertices->push_back({n, n, glm::vec3(1.0f)});
    }
  }
  const uint32_t row = static_cast<uint32_t>(segments) + 1;
  for (uint32_t r = 0; r < static_cast<uint32_t>(rings); ++r) {
    for (uint32_t s = 0; s < static_cast<uint32_t>(segments); ++s) {
      const uint32_t a = r * row + s, b = a + row;
      indices->insert(indices->end(), {a, a + 1, b, a + 1, b + 1, b});
    }
  }
}

// The unit cube centred on the origin, each face with its own normal.
void MakeBox(std::vector<LitVertex>* vertices, std::vector<uint32_t>* indices) {
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      glm::vec3 n(0.0f);
      n[axis] = sign;
      glm::vec3 u(0.0f), v(0.0f);
      u[(axis + 1) % 3] = 1.0f;
      v[(axis + 2) % 3] = 1.0f;
      if (sign < 0.0f) std::swap(u, v);  // counter-clockwise seen from outside
      const uint32_t first = static_cast<uint32_t>(vertices->size());
      for (const glm::vec2 c :
           {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
        vertices->push_back({(n + u * c.x + v * c.y) * 0.5f, n, glm::vec3(1.0f)});
      }
      indices->insert(indices->end(), {first, first + 1, first + 2, first, first + 2, first + 3});
    }
  }
}

}  // namespace

struct Renderer::Impl {
  gl::Shader lit, skinned, shadow, skinned_shadow, beam, sky;
  gl::Mesh level_mesh, sphere_mesh, box_mesh, character_mesh, beam_mesh;
  gl::DepthTarget shadow_map;
  gl::Texture white;  // 1x1, for whatever has no base colour texture
  std::vector<std::unique_ptr<gl::Texture>> character_textures;
  std::vector<SkinnedPartData> character_parts;
  std::vector<LevelMesh> level_parts;
  glm::mat4 light_view_proj{1.0f};
  std::vector<BeamVertex> beam_vertices;  // rebuilt every frame
  bool has_level = false, has_character = false;

  void SetCommonLit(gl::Shader& s, const RenderFrame& f) {
    s.Use();
    s.Set("u_view_proj", f.projection * f.view);
    s.Set("u_light_view_proj", light_view_proj);
    s.Set("u_sun_dir", kSunDir);
    s.Set("u_sun_color", kSunColor);
    s.Set("u_sky_color", kSkyAmbient);
    s.Set("u_ground_color", kGroundAmbient);
    s.Set("u_camera_pos", f.eye);
    s.Set("u_fog_color", kHorizon);
    s.Set("u_fog_density", kFogDensity);
    s.Set("u_shadow_map", kShadowUnit);
    s.Set("u_base_color_texture", kBaseColorUnit);
    s.Set("u_tint", glm::vec3(1.0f));
    s.Set("u_shadow_texel", 1.0f / static_cast<float>(kShadowMapSize));
    s.Set("u_emissive", 0.0f);
    s.Set("u_opacity", 1.0f);
    s.Set("u_grid", 0.0f);
    s.Set("u_use_vertex_color", 0);
  }

  // Appends a camera-facing quad from a to b, `width` metres wide.
  void AddRibbon(const glm::vec3& a, const glm::vec3& b, const glm::vec4& ca, const glm::vec4& cb,
                 float width, const glm::vec3& eye) {
    const glm::vec3 along = b - a;
    glm::vec3 side = glm::cross(along, eye - (a + b) * 0.5f);
    const float len = glm::length(side);
    if (len < 1e-6f) return;
    side *= 0.5f * width / len;
    const BeamVertex v0{a - side, ca, -1.0f}, v1{a + side, ca, 1.0f};
    const BeamVertex v2{b - side, cb, -1.0f}, v3{b + side, cb, 1.0f};
    beam_vertices.insert(beam_vertices.end(), {v0, v1, v3, v0, v3, v2});
  }

  // Appends a disc facing the camera: opaque centre colour fading to nothing at the rim.
  void AddGlow(const GlowDraw& g, const RenderFrame& f) {
    const glm::vec3 to_eye = glm::normalize(f.eye - g.center);
    glm::vec3 u = glm::cross(to_eye, glm::vec3(0.0f, 1.0f, 0.0f));
    if (glm::length(u) < 1e-4f) u = glm::vec3(1.0f, 0.0f, 0.0f);
    u = glm::normalize(u);
    const glm::vec3 v = glm::cross(u, to_eye);
    constexpr int kSegments = 20;
    const glm::vec4 rim(g.color.x, g.color.y, g.color.z, 0.0f);
    for (int i = 0; i < kSegments; ++i) {
      const float a0 = 2.0f * static_cast<float>(M_PI) * static_cast<float>(i) / kSegments;
      const float a1 = 2.0f * static_cast<float>(M_PI) * static_cast<float>(i + 1) / kSegments;
      const glm::vec3 p0 = g.center + g.radius * (std::cos(a0) * u + std::sin(a0) * v);
      const glm::vec3 p1 = g.center + g.radius * (std::cos(a1) * u + std::sin(a1) * v);
      beam_vertices.insert(beam_vertices.end(),
                           {BeamVertex{g.center, g.color, 0.0f}, BeamVertex{p0, rim, 0.0f},
                            BeamVertex{p1, rim, 0.0f}});
    }
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;

bool Renderer::Init(const std::string& dir, std::string* error) {
  Impl& r = *impl_;
  if (!r.lit.Load(dir + "/lit.vert", dir + "/lit.frag", error) ||
      !r.skinned.Load(dir + "/skinned.vert", dir + "/lit.frag", error) ||
      !r.shadow.Load(dir + "/shadow.vert", dir + "/shadow.frag", error) ||
      !r.skinned_shadow.Load(dir + "/skinned_shadow.vert", dir + "/shadow.frag", error) ||
      !r.beam.Load(dir + "/beam.vert", dir + "/beam.frag", error) ||
      !r.sky.Load(dir + "/sky.vert", dir + "/sky.frag", error)) {
    return false;
  }
  if (!r.shadow_map.Create(kShadowMapSize, error)) return false;
  const uint8_t white[4] = {255, 255, 255, 255};
  r.white.Create(1, 1, white, gl::kWrapRepeat, gl::kWrapRepeat);
  r.level_mesh.Create(sizeof(LitVertex), LitLayout(), false);
  r.sphere_mesh.Create(sizeof(LitVertex), LitLayout(), false);
  std::vector<LitVertex> sv;
  std::vector<uint32_t> si;
  MakeSphere(12, 20, &sv, &si);
  r.sphere_mesh.Update(sv.data(), sv.size(), si.data(), si.size());
  r.box_mesh.Create(sizeof(LitVertex), LitLayout(), false);
  sv.clear();
  si.clear();
  MakeBox(&sv, &si);
  r.box_mesh.Update(sv.data(), sv.size(), si.data(), si.size());
  r.character_mesh.Create(sizeof(SkinnedVertex),
                          {{0, 3, gl::AttribType::kFloat, offsetof(SkinnedVertex, position)},
                           {1, 3, gl::AttribType::kFloat, offsetof(SkinnedVertex, normal)},
                           {2, 3, gl::AttribType::kFloat, offsetof(SkinnedVertex, color)},
                           {3, 4, gl::AttribType::kUInt16, offsetof(SkinnedVertex, joints), true},
                           {4, 4, gl::AttribType::kFloat, offsetof(SkinnedVertex, weights)},
                           {5, 2, gl::AttribType::kFloat, offsetof(SkinnedVertex, uv)}},
                          false);
  r.beam_mesh.Create(sizeof(BeamVertex),
                     {{0, 3, gl::AttribType::kFloat, offsetof(BeamVertex, position)},
                      {1, 4, gl::AttribType::kFloat, offsetof(BeamVertex, color)},
                      {2, 1, gl::AttribType::kFloat, offsetof(BeamVertex, across)}},
                     true);
  return true;
}

void Renderer::SetLevel(const Level& level) {
  Impl& r = *impl_;
  std::vector<LitVertex> vertices(level.positions.size());
  for (size_t i = 0; i < vertices.size(); ++i) {
    const glm::vec3 n = i < level.normals.size() ? level.normals[i] : glm::vec3(0, 1, 0);
    vertices[i] = {level.positions[i], n, glm::vec3(1.0f)};
  }
  r.level_mesh.Update(vertices.data(), vertices.size(), level.indices.data(), level.indices.size());
  r.level_parts = level.meshes;
  if (r.level_parts.empty()) {
    r.level_parts.push_back(
        {"level", glm::vec4(0.7f), 0, static_cast<uint32_t>(level.indices.size())});
  }
  // An orthographic sun frustum that encloses the whole arena.
  const glm::vec3 center = (level.bounds_min + level.bounds_max) * 0.5f;
  const float radius = std::max(glm::length(level.bounds_max - level.bounds_min) * 0.5f, 1.0f);
  const glm::mat4 view =
      glm::lookAt(center + kSunDir * radius * 2.0f, center,
                  std::abs(kSunDir.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0));
  const glm::mat4 proj = glm::ortho(-radius, radius, -radius, radius, radius * 0.5f, radius * 3.5f);
  r.light_view_proj = proj * view;
  r.has_level = true;
}

void Renderer::SetCharacterModel(const SkinnedMeshData& m) {
  Impl& r = *impl_;
  std::vector<SkinnedVertex> vertices(m.positions.size());
  for (size_t i = 0; i < vertices.size(); ++i) {
    SkinnedVertex& v = vertices[i];
    v.position = m.positions[i];
    v.normal = i < m.normals.size() ? m.normals[i] : glm::vec3(0, 1, 0);
    v.color = i < m.colors.size() ? m.colors[i] : glm::vec3(1.0f);
    v.uv = i < m.uvs.size() ? m.uvs[i] : glm::vec2(0.0f);
    v.joints = i < m.joints.size() ? m.joints[i] : glm::u16vec4(0);
    v.weights = i < m.weights.size() ? m.weights[i] : glm::vec4(1, 0, 0, 0);
    // Indices beyond the uniform array would read garbage; pin them to the root joint.
    for (int k = 0; k < 4; ++k) {
      if (v.joints[k] >= kMaxJoints) {
        v.joints[k] = 0;
        v.weights[k] = 0.0f;
      }
    }
  }
  r.character_mesh.Update(vertices.data(), vertices.size(), m.indices.data(), m.indices.size());
  r.character_textures.clear();
  for (const TextureData& t : m.textures) {
    auto texture = std::make_unique<gl::Texture>();
    if (t.width > 0 && t.height > 0 &&
        t.rgba.size() == static_cast<size_t>(t.width) * static_cast<size_t>(t.height) * 4) {
      texture->Create(t.width, t.height, t.rgba.data(), t.wrap_s, t.wrap_t);
    } else {
      const uint8_t white[4] = {255, 255, 255, 255};
      texture->Create(1, 1, white, gl::kWrapRepeat, gl::kWrapRepeat);
    }
    r.character_textures.push_back(std::move(texture));
  }
  // Parts outside the index buffer are dropped; a model without parts is one white part.
  r.character_parts.clear();
  const size_t index_count = m.indices.size();
  for (SkinnedPartData part : m.parts) {
    if (part.first_index > index_count || part.index_count > index_count - part.first_index ||
        part.index_count == 0) {
      continue;
    }
    if (part.texture >= static_cast<int>(r.character_textures.size())) part.texture = -1;
    r.character_parts.push_back(part);
  }
  if (m.parts.empty() && index_count > 0) {
    r.character_parts.push_back({0, static_cast<uint32_t>(index_count), glm::vec4(1.0f), -1});
  }
  r.has_character = !r.character_parts.empty();
}

void Renderer::Draw(const RenderFrame& f, int width, int height) {
  Impl& r = *impl_;
  stats_ = {};
  const auto count = [&](size_t indices) {
    ++stats_.draw_calls;
    stats_.triangles += static_cast<int>(indices / 3);
  };
  const auto joint_count = [](const CharacterDraw& c) {
    return std::min(static_cast<int>(c.joints.size()), kMaxJoints);
  };

  // Shadow pass: level and characters as seen from the sun.
  gl::SetBlend(gl::Blend::kNone);
  gl::SetDepthTest(true);
  gl::SetDepthWrite(true);
  gl::SetCullBackFaces(false);
  r.shadow_map.BeginWrite();
  if (r.has_level) {
    r.shadow.Use();
    r.shadow.Set("u_model", glm::mat4(1.0f));
    r.shadow.Set("u_light_view_proj", r.light_view_proj);
    r.level_mesh.Draw(gl::Primitive::kTriangles);
    count(r.level_mesh.index_count());
    for (const SphereDraw& s : f.spheres) {
      r.shadow.Set("u_model",
                   glm::scale(glm::translate(glm::mat4(1.0f), s.center), glm::vec3(s.radius)));
      r.sphere_mesh.Draw(gl::Primitive::kTriangles);
      count(r.sphere_mesh.index_count());
    }
    for (const BoxDraw& b : f.boxes) {
      r.shadow.Set("u_model", b.model);
      r.box_mesh.Draw(gl::Primitive::kTriangles);
      count(r.box_mesh.index_count());
    }
  }
  if (r.has_character) {
    r.skinned_shadow.Use();
    r.skinned_shadow.Set("u_light_view_proj", r.light_view_proj);
    for (const CharacterDraw& c : f.characters) {
      r.skinned_shadow.Set("u_model", c.model);
      r.skinned_shadow.SetArray("u_joints", c.joints.data(), joint_count(c));
      r.character_mesh.Draw(gl::Primitive::kTriangles);
      count(r.character_mesh.index_count());
    }
  }
  r.shadow_map.EndWrite();

  // Main pass.
  gl::Viewport(width, height);
  gl::Clear(glm::vec4(kHorizon, 1.0f));
  gl::SetDepthTest(false);
  gl::SetDepthWrite(false);
  r.sky.Use();
  r.sky.Set("u_inv_view_proj", glm::inverse(f.projection * f.view));
  r.sky.Set("u_camera_pos", f.eye);
  r.sky.Set("u_sun_dir", kSunDir);
  r.sky.Set("u_zenith_color", kZenith);
  r.sky.Set("u_horizon_color", kHorizon);
  gl::DrawFullscreenTriangle();
  ++stats_.draw_calls;
  gl::SetDepthTest(true);
  gl::SetDepthWrite(true);
  r.shadow_map.BindTexture(kShadowUnit);
  r.white.Bind(kBaseColorUnit);

  if (r.has_level) {
    r.SetCommonLit(r.lit, f);
    r.lit.Set("u_model", glm::mat4(1.0f));
    r.lit.Set("u_grid", 0.18f);
    for (const LevelMesh& part : r.level_parts) {
      r.lit.Set("u_color", part.base_color);
      r.level_mesh.Draw(gl::Primitive::kTriangles, part.first_index, part.index_count);
      count(part.index_count);
    }
  }
  // Lit spheres (targets, and the debug view's IK targets and poles).
  const auto draw_spheres = [&](const std::vector<SphereDraw>& spheres) {
    r.SetCommonLit(r.lit, f);
    for (const SphereDraw& s : spheres) {
      r.lit.Set("u_model",
                glm::scale(glm::translate(glm::mat4(1.0f), s.center), glm::vec3(s.radius)));
      r.lit.Set("u_color", s.color);
      r.lit.Set("u_emissive", s.emissive);
      r.sphere_mesh.Draw(gl::Primitive::kTriangles);
      count(r.sphere_mesh.index_count());
    }
  };
  if (!f.spheres.empty()) draw_spheres(f.spheres);
  if (!f.boxes.empty()) {
    r.SetCommonLit(r.lit, f);
    for (const BoxDraw& b : f.boxes) {
      r.lit.Set("u_model", b.model);
      r.lit.Set("u_color", b.color);
      r.box_mesh.Draw(gl::Primitive::kTriangles);
      count(r.box_mesh.index_count());
    }
  }
  if (r.has_character && !f.characters.empty()) {
    r.SetCommonLit(r.skinned, f);
    r.skinned.Set("u_use_vertex_color", 1);
    // One draw per material: each has its own base colour factor and texture.
    for (const CharacterDraw& c : f.characters) {
      r.skinned.Set("u_model", c.model);
      r.skinned.Set("u_tint", c.tint);
      r.skinned.Set("u_opacity", c.opacity);
      r.skinned.SetArray("u_joints", c.joints.data(), joint_count(c));
      for (const SkinnedPartData& part : r.character_parts) {
        r.skinned.Set("u_color", part.base_color);
        if (part.texture >= 0) {
          r.character_textures[static_cast<size_t>(part.texture)]->Bind(kBaseColorUnit);
        } else {
          r.white.Bind(kBaseColorUnit);
        }
        r.character_mesh.Draw(gl::Primitive::kTriangles, part.first_index, part.index_count);
        count(part.index_count);
      }
    }
    r.white.Bind(kBaseColorUnit);
    r.skinned.Set("u_opacity", 1.0f);
  }

  // Glowing things: depth-tested against the scene, not writing depth, added on top.
  r.beam_vertices.clear();
  for (const BeamDraw& b : f.beams) {
    const glm::vec4 glow = b.color;
    const glm::vec4 core(glm::mix(glm::vec3(b.color), glm::vec3(1.0f), 0.35f), b.color.w);
    r.AddRibbon(b.from, b.to, glow, glow, b.width * 3.0f, f.eye);
    r.AddRibbon(b.from, b.to, core, core, b.width, f.eye);
  }
  for (const GlowDraw& g : f.glows)
    r.AddGlow(g, f);
  if (!r.beam_vertices.empty()) {
    gl::SetDepthWrite(false);
    gl::SetBlend(gl::Blend::kAdditive);
    r.beam.Use();
    r.beam.Set("u_view_proj", f.projection * f.view);
    r.beam.Set("u_soft", 1.0f);
    r.beam_mesh.Update(r.beam_vertices.data(), r.beam_vertices.size(), nullptr, 0);
    r.beam_mesh.Draw(gl::Primitive::kTriangles);
    count(r.beam_vertices.size());
    gl::SetBlend(gl::Blend::kNone);
    gl::SetDepthWrite(true);
  }

  // Debug overlay on top of everything: lines ignore depth, spheres only hide behind each other.
  if (f.debug) {
    gl::SetDepthTest(false);
    if (!f.debug_lines.empty()) {
      r.beam_vertices.clear();
      for (const LineDraw& l : f.debug_lines)
        r.AddRibbon(l.a, l.b, l.color, l.color, 0.025f, f.eye);
      r.beam.Use();
      r.beam.Set("u_view_proj", f.projection * f.view);
      r.beam.Set("u_soft", 0.0f);
      r.beam_mesh.Update(r.beam_vertices.data(), r.beam_vertices.size(), nullptr, 0);
      r.beam_mesh.Draw(gl::Primitive::kTriangles);
      count(r.beam_vertices.size());
    }
    if (!f.debug_spheres.empty()) {
      gl::ClearDepth();
      gl::SetDepthTest(true);
      draw_spheres(f.debug_spheres);
    }
    gl::SetDepthTest(true);
  }
}

}  // namespace howl
