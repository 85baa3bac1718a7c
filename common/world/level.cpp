#include "common/world/level.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <tiny_gltf.h>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "common/core/finite.hpp"
#include "common/world/gltf_file.hpp"

namespace howl {
namespace {

bool StartsWith(const std::string& s, const char* prefix) {
  return s.rfind(prefix, 0) == 0;
}

class Loader {
 public:
  Loader(const std::string& path, Level* out, std::string* error)
      : path_(path), out_(out), error_(error) {}

  bool Run() {
    if (!ReadGltfFile(path_, &model_, error_)) return false;
    *out_ = Level{};
    out_->path = path_;
    if (!Traverse()) return false;
    return Finish();
  }

 private:
  bool Fail(const std::string& message) {
    if (error_) *error_ = path_ + ": " + message;
    return false;
  }

  static glm::dmat4 LocalMatrix(const tinygltf::Node& node, bool* ok) {
    *ok = true;
    if (!node.matrix.empty()) {
      if (node.matrix.size() != 16) {
        *ok = false;
        return glm::dmat4(1.0);
      }
      glm::dmat4 m(1.0);
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
          m[c][r] = node.matrix[static_cast<size_t>(c * 4 + r)];
      return m;
    }
    glm::dmat4 t(1.0), r(1.0), s(1.0);
    if (!node.translation.empty()) {
      if (node.translation.size() != 3)
        *ok = false;
      else
        t[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1.0);
    }
    if (!node.rotation.empty()) {
      if (node.rotation.size() != 4) {
        *ok = false;
      } else {
        // glTF stores [x, y, z, w]; glm's constructor takes (w, x, y, z).
        glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
        const double len = glm::length(q);
        if (!(len > 1e-12) || !std::isfinite(len))
          *ok = false;
        else
          r = glm::mat4_cast(q / len);
      }
    }
    if (!node.scale.empty()) {
      if (node.scale.size() != 3)
        *ok = false;
      else
        s = glm::scale(glm::dmat4(1.0), glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    }
    return t * r * s;
  }

  bool Traverse() {
    const int node_count = static_cast<int>(model_.nodes.size());
    std::vector<int> roots;
    if (!model_.scenes.empty()) {
      int scene = model_.defaultScene;
      if (scene < 0 || scene >= static_cast<int>(model_.scenes.size())) scene = 0;
      roots = model_.scenes[static_cast<size_t>(scene)].nodes;
    } else {
      // No scene: every node that is nobody's child is a root.
      std::vector<char> is_child(static_cast<size_t>(node_count), 0);
      for (const auto& n : model_.nodes)
        for (int c : n.children)
          if (c >= 0 && c < node_count) is_child[static_cast<size_t>(c)] = 1;
      for (int i = 0; i < node_count; ++i)
        if (!is_child[static_cast<size_t>(i)]) roots.push_back(i);
    }
    visited_.assign(static_cast<size_t>(node_count), 0);
    for (int root : roots)
      if (!Visit(root, glm::dmat4(1.0))) return false;
    return true;
  }

  bool Visit(int index, const glm::dmat4& parent) {
    if (index < 0 || index >= static_cast<int>(model_.nodes.size()))
      return Fail("node index " + std::to_string(index) + " out of range");
    if (visited_[static_cast<size_t>(index)])
      return Fail("node " + std::to_string(index) + " is reached twice (cycle or shared child)");
    visited_[static_cast<size_t>(index)] = 1;
    const tinygltf::Node& node = model_.nodes[static_cast<size_t>(index)];
    bool ok = true;
    const glm::dmat4 world = parent * LocalMatrix(node, &ok);
    if (!ok) return Fail("node '" + node.name + "' has a malformed transform");
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        if (!std::isfinite(world[c][r]))
          return Fail("node '" + node.name + "' has a non-finite transform");
        else if (std::abs(world[c][r]) > std::numeric_limits<float>::max())
          return Fail("node '" + node.name + "' has a transform beyond float range");

    if (StartsWith(node.name, "target.")) {
      if (!AddTarget(node, world)) return false;
    } else if (StartsWith(node.name, "spawn.")) {
      AddSpawn(node, world);
    } else if (node.mesh >= 0) {
      if (node.mesh >= static_cast<int>(model_.meshes.size()))
        return Fail("node '" + node.name + "' refers to missing mesh " + std::to_string(node.mesh));
      if (!AddMesh(node, world)) return false;
    }
    for (int child : node.children)
      if (!Visit(child, world)) return false;
    return true;
  }

  bool ReadNumber(const tinygltf::Value& v, double* out) {
    if (!v.IsNumber()) return false;
    *out = v.GetNumberAsDouble();
    return std::isfinite(*out);
  }

  bool AddTarget(const tinygltf::Node& node, const glm::dmat4& world) {
    TargetSpec t;
    t.name = node.name;
    t.position = glm::vec3(world[3]);
    t.rail_end = t.position;
    const tinygltf::Value& extras = node.extras;
    if (extras.IsObject()) {
      if (extras.Has("radius")) {
        double r = 0.0;
        if (!ReadNumber(extras.Get("radius"), &r) || !(r > 0.0) || r > 100.0)
          return Fail("target '" + node.name + "': extras.radius must be a number in (0, 100]");
        t.radius = static_cast<float>(r);
      }
      const bool has_end = extras.Has("rail_end");
      const bool has_period = extras.Has("rail_period_s");
      if (has_end != has_period)
        return Fail("target '" + node.name + "': rail_end and rail_period_s go together");
      if (has_end) {
        const tinygltf::Value& end = extras.Get("rail_end");
        double e[3] = {};
        if (!end.IsArray() || end.ArrayLen() != 3 || !ReadNumber(end.Get(0), &e[0]) ||
            !ReadNumber(end.Get(1), &e[1]) || !ReadNumber(end.Get(2), &e[2]))
          return Fail("target '" + node.name + "': extras.rail_end must be [x, y, z]");
        double period = 0.0;
        if (!ReadNumber(extras.Get("rail_period_s"), &period) || !(period > 0.0) || period > 1e6)
          return Fail("target '" + node.name + "': extras.rail_period_s must be > 0");
        t.rail_end =
            glm::vec3(static_cast<float>(e[0]), static_cast<float>(e[1]), static_cast<float>(e[2]));
        t.rail_period_s = static_cast<float>(period);
      }
    }
    out_->targets.push_back(t);
    return true;
  }

  void AddSpawn(const tinygltf::Node& node, const glm::dmat4& world) {
    SpawnPoint s;
    s.position = glm::vec3(world[3]);
    // Yaw of the node's local +Z axis in world space, projected onto the ground plane.
    const glm::dvec3 f(world[2]);
    s.yaw =
        (std::abs(f.x) + std::abs(f.z) > 1e-12) ? static_cast<float>(std::atan2(f.x, f.z)) : 0.0f;
    spawns_.push_back({node.name, s});
  }

  // Reads a float VEC3 accessor into `out` (world transform applied by the caller).
  bool ReadVec3(int accessor_index, const char* what, std::vector<glm::vec3>* out) {
    const tinygltf::Accessor* acc = nullptr;
    const unsigned char* base = nullptr;
    size_t stride = 0;
    if (!Locate(accessor_index, what, TINYGLTF_TYPE_VEC3, 12, &acc, &base, &stride)) return false;
    if (acc->componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
      return Fail(std::string(what) + " accessor " + std::to_string(accessor_index) +
                  " must have FLOAT components");
    out->resize(acc->count);
    for (size_t i = 0; i < acc->count; ++i) {
      float v[3];
      std::memcpy(v, base + i * stride, sizeof v);
      (*out)[i] = glm::vec3(v[0], v[1], v[2]);
    }
    return true;
  }

  bool ReadIndices(int accessor_index, std::vector<uint32_t>* out) {
    const tinygltf::Accessor* acc = nullptr;
    const unsigned char* base = nullptr;
    size_t stride = 0;
    size_t size = 0;
    switch (accessor_index >= 0 && accessor_index < static_cast<int>(model_.accessors.size())
                ? model_.accessors[static_cast<size_t>(accessor_index)].componentType
                : -1) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        size = 1;
        break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        size = 2;
        break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        size = 4;
        break;
      case -1:
        return Fail("index accessor " + std::to_string(accessor_index) + " out of range");
      default:
        return Fail("index accessor " + std::to_string(accessor_index) +
                    " must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    }
    if (!Locate(accessor_index, "index", TINYGLTF_TYPE_SCALAR, size, &acc, &base, &stride))
      return false;
    out->resize(acc->count);
    for (size_t i = 0; i < acc->count; ++i) {
      const unsigned char* p = base + i * stride;
      uint32_t v = 0;
      if (size == 1) {
        v = p[0];
      } else if (size == 2) {
        uint16_t s;
        std::memcpy(&s, p, 2);
        v = s;
      } else {
        std::memcpy(&v, p, 4);
      }
      (*out)[i] = v;
    }
    return true;
  }

  // Validates an accessor's type and that every element lies inside its buffer view and buffer.
  bool Locate(int index, const char* what, int type, size_t element_size,
              const tinygltf::Accessor** acc_out, const unsigned char** base, size_t* stride) {
    const std::string label = std::string(what) + " accessor " + std::to_string(index);
    if (index < 0 || index >= static_cast<int>(model_.accessors.size()))
      return Fail(label + " out of range");
    const tinygltf::Accessor& acc = model_.accessors[static_cast<size_t>(index)];
    if (acc.type != type) return Fail(label + " has the wrong type");
    if (acc.sparse.isSparse) return Fail(label + " is sparse (unsupported)");
    if (acc.count == 0) return Fail(label + " is empty");
    if (acc.bufferView < 0 || acc.bufferView >= static_cast<int>(model_.bufferViews.size()))
      return Fail(label + " has no valid bufferView");
    const tinygltf::BufferView& view = model_.bufferViews[static_cast<size_t>(acc.bufferView)];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model_.buffers.size()))
      return Fail(label + ": bufferView " + std::to_string(acc.bufferView) + " has no buffer");
    const tinygltf::Buffer& buffer = model_.buffers[static_cast<size_t>(view.buffer)];
    const size_t s = view.byteStride != 0 ? view.byteStride : element_size;
    if (s < element_size || s > 1024) return Fail(label + " has a bad byteStride");
    // Element i occupies [offset + i*s, offset + i*s + element_size) within the view.
    const size_t max_count = std::numeric_limits<size_t>::max() / 2 / s;
    if (acc.count > max_count) return Fail(label + " count is too large");
    const size_t needed = acc.byteOffset + (acc.count - 1) * s + element_size;
    if (acc.byteOffset > view.byteLength || needed > view.byteLength)
      return Fail(label + " reads past the end of bufferView " + std::to_string(acc.bufferView));
    if (view.byteOffset > buffer.data.size() ||
        view.byteLength > buffer.data.size() - view.byteOffset)
      return Fail("bufferView " + std::to_string(acc.bufferView) +
                  " reads past the end of buffer " + std::to_string(view.buffer) +
                  " (truncated .bin?)");
    *acc_out = &acc;
    *base = buffer.data.data() + view.byteOffset + acc.byteOffset;
    *stride = s;
    return true;
  }

  bool AddMesh(const tinygltf::Node& node, const glm::dmat4& world) {
    const tinygltf::Mesh& mesh = model_.meshes[static_cast<size_t>(node.mesh)];
    const glm::mat4 m(world);
    const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(m)));
    // A mirroring transform flips winding; swap two indices to keep CCW front faces.
    const bool mirrored = glm::determinant(glm::mat3(m)) < 0.0f;
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = mesh.primitives[p];
      const std::string label =
          "mesh '" + mesh.name + "' (node '" + node.name + "') primitive " + std::to_string(p);
      if (prim.mode != -1 && prim.mode != TINYGLTF_MODE_TRIANGLES)
        return Fail(label + " is not a triangle list (mode " + std::to_string(prim.mode) + ")");
      auto pos_it = prim.attributes.find("POSITION");
      if (pos_it == prim.attributes.end()) return Fail(label + " has no POSITION");
      std::vector<glm::vec3> pos;
      if (!ReadVec3(pos_it->second, "POSITION", &pos)) return false;
      std::vector<glm::vec3> nrm;
      auto n_it = prim.attributes.find("NORMAL");
      if (n_it != prim.attributes.end()) {
        if (!ReadVec3(n_it->second, "NORMAL", &nrm)) return false;
        if (nrm.size() != pos.size()) return Fail(label + ": NORMAL and POSITION counts differ");
      }
      std::vector<uint32_t> idx;
      if (prim.indices >= 0) {
        if (!ReadIndices(prim.indices, &idx)) return false;
      } else {
        idx.resize(pos.size());
        for (size_t i = 0; i < idx.size(); ++i)
          idx[i] = static_cast<uint32_t>(i);
      }
      if (idx.size() % 3 != 0) return Fail(label + ": index count is not a multiple of 3");
      for (uint32_t i : idx)
        if (i >= pos.size())
          return Fail(label + ": index " + std::to_string(i) + " out of range (" +
                      std::to_string(pos.size()) + " vertices)");
      if (out_->positions.size() + pos.size() > std::numeric_limits<uint32_t>::max() / 2 ||
          out_->indices.size() + idx.size() > std::numeric_limits<uint32_t>::max() / 2)
        return Fail(label + ": too much geometry");

      const uint32_t base = static_cast<uint32_t>(out_->positions.size());
      for (size_t i = 0; i < pos.size(); ++i) {
        const glm::vec3 wp = glm::vec3(m * glm::vec4(pos[i], 1.0f));
        if (!Finite(wp)) return Fail(label + ": non-finite vertex position");
        out_->positions.push_back(wp);
      }
      if (!nrm.empty()) {
        for (const glm::vec3& n : nrm) {
          glm::vec3 wn = normal_matrix * n;
          const float len = glm::length(wn);
          out_->normals.push_back(len > 1e-20f && std::isfinite(len) ? wn / len
                                                                     : glm::vec3(0, 1, 0));
        }
      } else {
        // Face normals accumulated per vertex.
        std::vector<glm::vec3> acc(pos.size(), glm::vec3(0.0f));
        for (size_t t = 0; t + 2 < idx.size(); t += 3) {
          const glm::vec3& a = out_->positions[base + idx[t]];
          const glm::vec3& b = out_->positions[base + idx[t + 1]];
          const glm::vec3& c = out_->positions[base + idx[t + 2]];
          glm::vec3 n = glm::cross(b - a, c - a);
          if (mirrored) n = -n;
          for (int k = 0; k < 3; ++k)
            acc[idx[t + static_cast<size_t>(k)]] += n;
        }
        for (const glm::vec3& n : acc) {
          const float len = glm::length(n);
          out_->normals.push_back(len > 1e-20f && std::isfinite(len) ? n / len
                                                                     : glm::vec3(0, 1, 0));
        }
      }
      LevelMesh lm;
      lm.name = node.name;
      lm.first_index = static_cast<uint32_t>(out_->indices.size());
      lm.index_count = static_cast<uint32_t>(idx.size());
      if (prim.material >= 0 && prim.material < static_cast<int>(model_.materials.size())) {
        const auto& f = model_.materials[static_cast<size_t>(prim.material)]
                            .pbrMetallicRoughness.baseColorFactor;
        if (f.size() == 4)
          lm.base_color = glm::vec4(static_cast<float>(f[0]), static_cast<float>(f[1]),
                                    static_cast<float>(f[2]), static_cast<float>(f[3]));
      }
      for (size_t t = 0; t < idx.size(); t += 3) {
        out_->indices.push_back(base + idx[t]);
        out_->indices.push_back(base + idx[t + (mirrored ? 2 : 1)]);
        out_->indices.push_back(base + idx[t + (mirrored ? 1 : 2)]);
      }
      out_->meshes.push_back(lm);
    }
    return true;
  }

  bool Finish() {
    if (out_->targets.empty()) return Fail("no node named target.* (a level needs targets)");
    if (spawns_.empty()) return Fail("no node named spawn.* (a level needs spawn points)");
    if (out_->indices.empty()) return Fail("no level geometry (no mesh nodes)");
    std::stable_sort(out_->targets.begin(), out_->targets.end(),
                     [](const TargetSpec& a, const TargetSpec& b) { return a.name < b.name; });
    for (size_t i = 1; i < out_->targets.size(); ++i)
      if (out_->targets[i].name == out_->targets[i - 1].name)
        return Fail("two targets are named '" + out_->targets[i].name + "'");
    std::stable_sort(spawns_.begin(), spawns_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& s : spawns_)
      out_->spawns.push_back(s.second);
    out_->bounds_min = out_->bounds_max = out_->positions.front();
    for (const glm::vec3& p : out_->positions) {
      out_->bounds_min = glm::min(out_->bounds_min, p);
      out_->bounds_max = glm::max(out_->bounds_max, p);
    }
    return true;
  }

  const std::string& path_;
  Level* out_;
  std::string* error_;
  tinygltf::Model model_;
  std::vector<char> visited_;
  std::vector<std::pair<std::string, SpawnPoint>> spawns_;
};

}  // namespace

bool LoadLevel(const std::string& path, Level* out, std::string* error) {
  if (out == nullptr) {
    if (error) *error = path + ": no output level given";
    return false;
  }
  Level level;
  Loader loader(path, &level, error);
  bool ok = false;
  try {
    ok = loader.Run();
  } catch (const std::exception& e) {
    if (error) *error = path + ": " + e.what();
    ok = false;
  }
  if (ok) *out = std::move(level);
  return ok;
}

glm::vec3 TargetPositionAt(const TargetSpec& target, double time_s) {
  if (!target.OnRail() || !std::isfinite(time_s)) return target.position;
  const double period = target.rail_period_s;
  const double cycles = time_s / period;
  const double phase = cycles - std::floor(cycles);  // [0, 1)
  // Cosine ease: 0 at phase 0, 1 at phase 0.5 (rail_end), back to 0; velocity is continuous.
  const double s = 0.5 - 0.5 * std::cos(2.0 * 3.14159265358979323846 * phase);
  const glm::dvec3 a(target.position), b(target.rail_end);
  return glm::vec3(a + (b - a) * s);
}

}  // namespace howl
