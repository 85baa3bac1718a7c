// Header-only builder for the committed character assets: the generators in assets/generators
// describe a joint hierarchy and low-poly skinned geometry and write a .gltf + .bin pair.
// Output is a pure function of the input (fixed key order, no timestamps), so regenerating gives
// byte-identical files. Positions are in the model space the caller chooses.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace howl::gen {

struct Joint {
  std::string name;
  int parent = -1;     // index into the joint list, -1 for the root
  glm::vec3 position;  // rest position, model space; rest rotations are identity
};

// Up to four (joint, weight) pairs; weights are normalised when a vertex is written.
struct Weights {
  std::array<uint16_t, 4> joint{0, 0, 0, 0};
  std::array<float, 4> weight{0, 0, 0, 0};
};
inline Weights W(int a) {
  Weights w;
  w.joint[0] = static_cast<uint16_t>(a);
  w.weight[0] = 1.0f;
  return w;
}
inline Weights W(int a, float wa, int b, float wb) {
  Weights w;
  w.joint[0] = static_cast<uint16_t>(a);
  w.weight[0] = wa;
  w.joint[1] = static_cast<uint16_t>(b);
  w.weight[1] = wb;
  return w;
}

struct Material {
  std::string name;
  glm::vec4 color;   // linear RGBA base colour factor
  int texture = -1;  // base colour texture: index into WriteSkinnedGltf's `png_textures`, or -1
};

// Texture coordinates of a vertex from its position and face normal (model space): glTF texture
// space, (0, 0) the image's top-left corner.
using UvFunction = std::function<glm::vec2(glm::vec3 position, glm::vec3 normal)>;
// Vertex colour from a position (model space): linear RGBA in [0, 1].
using ColorFunction = std::function<glm::vec4(glm::vec3 position)>;

// Flat-shaded triangles grouped by material (one glTF primitive per material).
class MeshBuilder {
 public:
  explicit MeshBuilder(std::vector<Material> materials) : materials_(std::move(materials)) {
    groups_.resize(materials_.size());
  }

  // With `uv` set, every vertex added afterwards gets TEXCOORD_0 from it; with `color` set,
  // COLOR_0 (stored as normalized unsigned bytes). Set both before the first triangle, as every
  // vertex of the model needs them.
  void SetSurface(UvFunction uv, ColorFunction color) {
    uv_ = std::move(uv);
    color_ = std::move(color);
  }

  // Counter-clockwise seen from outside.
  void Triangle(int mat, glm::vec3 a, glm::vec3 b, glm::vec3 c, const Weights& wa,
                const Weights& wb, const Weights& wc) {
    glm::vec3 n = glm::cross(b - a, c - a);
    const float len = glm::length(n);
    if (len < 1e-12f) return;
    n /= len;
    Group& g = groups_[mat];
    const uint32_t base = static_cast<uint32_t>(g.positions.size());
    for (const auto& [p, w] : {std::pair{a, wa}, std::pair{b, wb}, std::pair{c, wc}}) {
      g.positions.push_back(p);
      g.normals.push_back(n);
      if (uv_) g.uvs.push_back(uv_(p, n));
      if (color_) g.colors.push_back(color_(p));
      Weights nw = w;
      float sum = 0.0f;
      for (float x : nw.weight)
        sum += x;
      for (float& x : nw.weight)
        x /= sum;
      g.weights.push_back(nw);
    }
    g.indices.insert(g.indices.end(), {base, base + 1, base + 2});
  }
  void Quad(int mat, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, const Weights& wa,
            const Weights& wb, const Weights& wc, const Weights& wd) {
    Triangle(mat, a, b, c, wa, wb, wc);
    Triangle(mat, a, c, d, wa, wc, wd);
  }

  // A tapered prism from `a` (radius ra) to `b` (radius rb) with `sides` faces, a middle ring,
  // and caps; the rings at a, the middle and b take weights wa, wm and wb.
  void Prism(int mat, glm::vec3 a, glm::vec3 b, float ra, float rb, int sides, const Weights& wa,
             const Weights& wm, const Weights& wb, glm::vec3 squash = glm::vec3(1.0f)) {
    const glm::vec3 axis = glm::normalize(b - a);
    const glm::vec3 ref = std::abs(axis.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 u = glm::normalize(glm::cross(axis, ref));
    const glm::vec3 v = glm::cross(axis, u);
    const glm::vec3 m = (a + b) * 0.5f;
    const float rm = (ra + rb) * 0.5f;
    auto ring = [&](glm::vec3 c, float r, int i) {
      const double ang = 2.0 * 3.14159265358979323846 * i / sides;
      const glm::vec3 off =
          (u * static_cast<float>(std::cos(ang)) + v * static_cast<float>(std::sin(ang))) * r;
      return c + off * squash;
    };
    for (int i = 0; i < sides; ++i) {
      const int k = (i + 1) % sides;
      Quad(mat, ring(a, ra, i), ring(a, ra, k), ring(m, rm, k), ring(m, rm, i), wa, wa, wm, wm);
      Quad(mat, ring(m, rm, i), ring(m, rm, k), ring(b, rb, k), ring(b, rb, i), wm, wm, wb, wb);
      Triangle(mat, a, ring(a, ra, k), ring(a, ra, i), wa, wa, wa);
      Triangle(mat, b, ring(b, rb, i), ring(b, rb, k), wb, wb, wb);
    }
  }

  // An axis-aligned box, centre `c`, half extents `h`, every vertex weighted `w`.
  void Box(int mat, glm::vec3 c, glm::vec3 h, const Weights& w) {
    auto p = [&](float x, float y, float z) { return c + glm::vec3(x, y, z) * h; };
    Quad(mat, p(-1, -1, 1), p(1, -1, 1), p(1, 1, 1), p(-1, 1, 1), w, w, w, w);      // +Z
    Quad(mat, p(1, -1, -1), p(-1, -1, -1), p(-1, 1, -1), p(1, 1, -1), w, w, w, w);  // -Z
    Quad(mat, p(1, -1, 1), p(1, -1, -1), p(1, 1, -1), p(1, 1, 1), w, w, w, w);      // +X
    Quad(mat, p(-1, -1, -1), p(-1, -1, 1), p(-1, 1, 1), p(-1, 1, -1), w, w, w, w);  // -X
    Quad(mat, p(-1, 1, 1), p(1, 1, 1), p(1, 1, -1), p(-1, 1, -1), w, w, w, w);      // +Y
    Quad(mat, p(-1, -1, -1), p(1, -1, -1), p(1, -1, 1), p(-1, -1, 1), w, w, w, w);  // -Y
  }

  // A four-sided pyramid from a square base (centre c, half size h, normal toward apex).
  void Pyramid(int mat, glm::vec3 c, glm::vec3 apex, float h, const Weights& wbase,
               const Weights& wapex) {
    const glm::vec3 axis = glm::normalize(apex - c);
    const glm::vec3 ref = std::abs(axis.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 u = glm::normalize(glm::cross(axis, ref)) * h;
    const glm::vec3 v = glm::cross(axis, glm::normalize(u)) * h;
    const glm::vec3 q[4] = {c + u + v, c - u + v, c - u - v, c + u - v};
    for (int i = 0; i < 4; ++i) {
      Triangle(mat, q[i], q[(i + 1) % 4], apex, wbase, wbase, wapex);
    }
    Quad(mat, q[3], q[2], q[1], q[0], wbase, wbase, wbase, wbase);
  }

  struct Group {
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;     // empty without SetSurface's uv
    std::vector<glm::vec4> colors;  // empty without SetSurface's color
    std::vector<Weights> weights;
    std::vector<uint32_t> indices;
  };
  const std::vector<Material>& materials() const { return materials_; }
  const std::vector<Group>& groups() const { return groups_; }

 private:
  std::vector<Material> materials_;
  std::vector<Group> groups_;
  UvFunction uv_;
  ColorFunction color_;
};

inline bool WriteText(const std::string& path, const std::string& text, std::string* error) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) {
    if (error) *error = path + ": cannot write";
    return false;
  }
  return true;
}

// Writes `<dir>/<name>.gltf` and `<dir>/<name>.bin`: one skinned mesh node, the joint nodes
// (translation-only rest transforms) and inverse bind matrices. Each of `png_textures` (the bytes
// of a PNG file) is embedded in the .bin as an image behind a texture with a repeating, mipmapped
// sampler, for materials to name.
inline bool WriteSkinnedGltf(const std::string& dir, const std::string& name,
                             const std::vector<Joint>& joints, const MeshBuilder& mesh,
                             std::string* error,
                             const std::vector<std::vector<unsigned char>>& png_textures = {}) {
  using nlohmann::ordered_json;
  std::vector<unsigned char> bin;
  auto align4 = [&] {
    while (bin.size() % 4)
      bin.push_back(0);
  };
  auto put = [&](const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    bin.insert(bin.end(), p, p + bytes);
  };
  ordered_json views = ordered_json::array();
  ordered_json accessors = ordered_json::array();
  auto add_view = [&](size_t offset, size_t length, int target) {
    ordered_json v;
    v["buffer"] = 0;
    v["byteOffset"] = offset;
    v["byteLength"] = length;
    if (target) v["target"] = target;
    views.push_back(v);
    return static_cast<int>(views.size()) - 1;
  };
  auto add_accessor = [&](int view, int component, size_t count, const char* type) {
    ordered_json a;
    a["bufferView"] = view;
    a["componentType"] = component;
    a["count"] = count;
    a["type"] = type;
    accessors.push_back(a);
    return static_cast<int>(accessors.size()) - 1;
  };

  // Joint nodes are 0..n-1 in joint order; the mesh node follows.
  ordered_json nodes = ordered_json::array();
  const int n = static_cast<int>(joints.size());
  for (int i = 0; i < n; ++i) {
    ordered_json node;
    node["name"] = joints[i].name;
    const glm::vec3 parent =
        joints[i].parent >= 0 ? joints[joints[i].parent].position : glm::vec3(0);
    const glm::vec3 t = joints[i].position - parent;
    node["translation"] = {t.x, t.y, t.z};
    ordered_json children = ordered_json::array();
    for (int c = 0; c < n; ++c) {
      if (joints[c].parent == i) children.push_back(c);
    }
    if (!children.empty()) node["children"] = children;
    nodes.push_back(node);
  }

  // Inverse bind matrices: rest rotations are identity, so each is a translation by -position.
  align4();
  const size_t ibm_offset = bin.size();
  for (const Joint& j : joints) {
    const float m[16] = {
        1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -j.position.x, -j.position.y, -j.position.z, 1};
    put(m, sizeof m);
  }
  const int ibm_accessor =
      add_accessor(add_view(ibm_offset, bin.size() - ibm_offset, 0), 5126, joints.size(), "MAT4");

  ordered_json materials = ordered_json::array();
  ordered_json primitives = ordered_json::array();
  for (size_t m = 0; m < mesh.materials().size(); ++m) {
    const MeshBuilder::Group& g = mesh.groups()[m];
    const Material& mat = mesh.materials()[m];
    ordered_json mj;
    mj["name"] = mat.name;
    mj["pbrMetallicRoughness"]["baseColorFactor"] = {mat.color.x, mat.color.y, mat.color.z,
                                                     mat.color.w};
    if (mat.texture >= 0) {
      if (static_cast<size_t>(mat.texture) >= png_textures.size()) {
        if (error) *error = name + ": material '" + mat.name + "' names a missing texture";
        return false;
      }
      mj["pbrMetallicRoughness"]["baseColorTexture"]["index"] = mat.texture;
    }
    mj["pbrMetallicRoughness"]["metallicFactor"] = 0.0;
    mj["pbrMetallicRoughness"]["roughnessFactor"] = 0.8;
    materials.push_back(mj);
    if (g.positions.empty()) continue;
    const size_t count = g.positions.size();
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : g.positions) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    align4();
    size_t off = bin.size();
    put(g.positions.data(), count * sizeof(glm::vec3));
    const int pos = add_accessor(add_view(off, bin.size() - off, 34962), 5126, count, "VEC3");
    accessors[pos]["min"] = {lo.x, lo.y, lo.z};
    accessors[pos]["max"] = {hi.x, hi.y, hi.z};
    off = bin.size();
    put(g.normals.data(), count * sizeof(glm::vec3));
    const int nrm = add_accessor(add_view(off, bin.size() - off, 34962), 5126, count, "VEC3");
    int uv = -1, color = -1;
    if (!g.uvs.empty()) {
      off = bin.size();
      put(g.uvs.data(), count * sizeof(glm::vec2));
      uv = add_accessor(add_view(off, bin.size() - off, 34962), 5126, count, "VEC2");
    }
    if (!g.colors.empty()) {
      off = bin.size();
      for (const glm::vec4& c : g.colors) {
        for (int k = 0; k < 4; ++k) {
          const float x = c[k] < 0.0f ? 0.0f : (c[k] > 1.0f ? 1.0f : c[k]);
          bin.push_back(static_cast<unsigned char>(std::lround(x * 255.0f)));
        }
      }
      color = add_accessor(add_view(off, bin.size() - off, 34962), 5121, count, "VEC4");
      accessors[color]["normalized"] = true;
    }
    off = bin.size();
    for (const Weights& w : g.weights)
      put(w.joint.data(), 8);
    const int jnt = add_accessor(add_view(off, bin.size() - off, 34962), 5123, count, "VEC4");
    off = bin.size();
    for (const Weights& w : g.weights)
      put(w.weight.data(), 16);
    const int wgt = add_accessor(add_view(off, bin.size() - off, 34962), 5126, count, "VEC4");
    off = bin.size();
    put(g.indices.data(), g.indices.size() * 4);
    const int idx =
        add_accessor(add_view(off, bin.size() - off, 34963), 5125, g.indices.size(), "SCALAR");
    ordered_json prim;
    prim["attributes"]["POSITION"] = pos;
    prim["attributes"]["NORMAL"] = nrm;
    prim["attributes"]["JOINTS_0"] = jnt;
    prim["attributes"]["WEIGHTS_0"] = wgt;
    if (uv >= 0) prim["attributes"]["TEXCOORD_0"] = uv;
    if (color >= 0) prim["attributes"]["COLOR_0"] = color;
    prim["indices"] = idx;
    prim["material"] = static_cast<int>(m);
    primitives.push_back(prim);
  }
  ordered_json images = ordered_json::array();
  ordered_json textures = ordered_json::array();
  for (size_t t = 0; t < png_textures.size(); ++t) {
    align4();
    const size_t off = bin.size();
    put(png_textures[t].data(), png_textures[t].size());
    ordered_json image;
    image["bufferView"] = add_view(off, png_textures[t].size(), 0);
    image["mimeType"] = "image/png";
    images.push_back(image);
    textures.push_back(ordered_json{{"sampler", 0}, {"source", static_cast<int>(t)}});
  }
  align4();

  ordered_json mesh_node;
  mesh_node["name"] = name;
  mesh_node["mesh"] = 0;
  mesh_node["skin"] = 0;
  nodes.push_back(mesh_node);

  ordered_json root_joints = ordered_json::array();
  for (int i = 0; i < n; ++i) {
    if (joints[i].parent < 0) root_joints.push_back(i);
  }
  ordered_json scene_nodes = root_joints;
  scene_nodes.push_back(n);
  ordered_json joint_list = ordered_json::array();
  for (int i = 0; i < n; ++i)
    joint_list.push_back(i);

  ordered_json doc;
  doc["asset"]["version"] = "2.0";
  doc["asset"]["generator"] = "howl-gen-" + name;
  doc["scene"] = 0;
  doc["scenes"] = ordered_json::array({ordered_json{{"nodes", scene_nodes}}});
  doc["nodes"] = nodes;
  doc["meshes"] = ordered_json::array({ordered_json{{"name", name}, {"primitives", primitives}}});
  ordered_json skin;
  skin["name"] = name + "_skin";
  skin["inverseBindMatrices"] = ibm_accessor;
  skin["joints"] = joint_list;
  if (root_joints.size() == 1) skin["skeleton"] = root_joints[0];
  doc["skins"] = ordered_json::array({skin});
  doc["materials"] = materials;
  if (!textures.empty()) {
    doc["textures"] = textures;
    doc["images"] = images;
    // Linear filtering with trilinear mipmaps, repeating in both directions.
    doc["samplers"] = ordered_json::array({ordered_json{
        {"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 10497}, {"wrapT", 10497}}});
  }
  doc["accessors"] = accessors;
  doc["bufferViews"] = views;
  doc["buffers"] =
      ordered_json::array({ordered_json{{"byteLength", bin.size()}, {"uri", name + ".bin"}}});

  const std::string gltf_path = dir + "/" + name + ".gltf";
  const std::string bin_path = dir + "/" + name + ".bin";
  std::ofstream gltf(gltf_path, std::ios::binary);
  std::ofstream binf(bin_path, std::ios::binary);
  if (!gltf || !binf) {
    if (error) *error = dir + ": cannot write " + name + ".gltf/.bin";
    return false;
  }
  gltf << doc.dump(1) << "\n";
  binf.write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size()));
  if (!gltf || !binf) {
    if (error) *error = dir + ": write failed for " + name;
    return false;
  }
  return true;
}

}  // namespace howl::gen
