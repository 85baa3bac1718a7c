#include "common/anim/skinned_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>

#include <tiny_gltf.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "common/world/gltf_file.hpp"

namespace howl {
namespace {

bool Fail(const std::string& path, const std::string& what, std::string* error) {
  if (error) *error = path + ": " + what;
  return false;
}

glm::mat4 NodeLocal(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) {
    glm::mat4 m;
    for (int i = 0; i < 16; ++i)
      glm::value_ptr(m)[i] = static_cast<float>(node.matrix[i]);
    return m;
  }
  glm::mat4 m(1.0f);
  if (node.translation.size() == 3) {
    m = glm::translate(m, glm::vec3(node.translation[0], node.translation[1], node.translation[2]));
  }
  if (node.rotation.size() == 4) {
    // glTF stores quaternions as x, y, z, w.
    const glm::quat q(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                      static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
    m = m * glm::mat4_cast(glm::normalize(q));
  }
  if (node.scale.size() == 3) {
    m = glm::scale(m, glm::vec3(node.scale[0], node.scale[1], node.scale[2]));
  }
  return m;
}

// Reads element `index` of `accessor` as up to 4 floats (normalised integers mapped to [0, 1],
// plain integers converted). Returns false on an out-of-range read.
class AccessorReader {
 public:
  bool Init(const tinygltf::Model& model, int accessor_index, std::string* what) {
    if (accessor_index < 0 || accessor_index >= static_cast<int>(model.accessors.size())) {
      *what = "accessor " + std::to_string(accessor_index) + " does not exist";
      return false;
    }
    acc_ = &model.accessors[accessor_index];
    if (acc_->sparse.isSparse) {
      *what = "sparse accessor " + std::to_string(accessor_index) + " is not supported";
      return false;
    }
    if (acc_->bufferView < 0 || acc_->bufferView >= static_cast<int>(model.bufferViews.size())) {
      *what = "accessor " + std::to_string(accessor_index) + " has no buffer view";
      return false;
    }
    const tinygltf::BufferView& view = model.bufferViews[acc_->bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size())) {
      *what = "buffer view " + std::to_string(acc_->bufferView) + " has no buffer";
      return false;
    }
    const std::vector<unsigned char>& buffer = model.buffers[view.buffer].data;
    components_ = tinygltf::GetNumComponentsInType(acc_->type);
    component_size_ = tinygltf::GetComponentSizeInBytes(acc_->componentType);
    if (components_ <= 0 || component_size_ <= 0) {
      *what = "accessor " + std::to_string(accessor_index) + " has an unknown type";
      return false;
    }
    const size_t element = static_cast<size_t>(components_ * component_size_);
    stride_ = view.byteStride ? view.byteStride : element;
    const size_t begin = view.byteOffset + acc_->byteOffset;
    const size_t needed = acc_->count == 0 ? 0 : (acc_->count - 1) * stride_ + element;
    if (begin > buffer.size() || needed > buffer.size() - begin ||
        acc_->byteOffset + needed > view.byteLength) {
      *what = "accessor " + std::to_string(accessor_index) + " reads past its buffer";
      return false;
    }
    data_ = buffer.data() + begin;
    return true;
  }
  size_t Count() const { return acc_->count; }
  int Components() const { return components_; }
  int ComponentType() const { return acc_->componentType; }

  glm::vec4 Read(size_t i) const {
    glm::vec4 out(0.0f);
    const unsigned char* src = data_ + i * stride_;
    for (int c = 0; c < components_ && c < 4; ++c) {
      out[c] = ReadComponent(src + c * component_size_);
    }
    return out;
  }
  glm::mat4 ReadMat4(size_t i) const {
    glm::mat4 m;
    const unsigned char* src = data_ + i * stride_;
    for (int c = 0; c < 16; ++c)
      glm::value_ptr(m)[c] = ReadComponent(src + c * component_size_);
    return m;
  }
  // Reads the element's first component as an unsigned integer of the component's own size,
  // so it never reads past the element whatever the accessor claims to hold.
  uint32_t ReadIndex(size_t i) const {
    const unsigned char* src = data_ + i * stride_;
    switch (component_size_) {
      case 1:
        return *src;
      case 2: {
        uint16_t v;
        std::memcpy(&v, src, 2);
        return v;
      }
      default: {
        uint32_t v;
        std::memcpy(&v, src, 4);
        return v;
      }
    }
  }

 private:
  float ReadComponent(const unsigned char* src) const {
    const bool norm = acc_->normalized;
    switch (acc_->componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float v;
        std::memcpy(&v, src, 4);
        return v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return norm ? *src / 255.0f : static_cast<float>(*src);
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const float v = static_cast<float>(static_cast<int8_t>(*src));
        return norm ? std::max(v / 127.0f, -1.0f) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v;
        std::memcpy(&v, src, 2);
        return norm ? v / 65535.0f : static_cast<float>(v);
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t v;
        std::memcpy(&v, src, 2);
        return norm ? std::max(v / 32767.0f, -1.0f) : static_cast<float>(v);
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t v;
        std::memcpy(&v, src, 4);
        return static_cast<float>(v);
      }
      default:
        return 0.0f;
    }
  }

  const tinygltf::Accessor* acc_ = nullptr;
  const unsigned char* data_ = nullptr;
  size_t stride_ = 0;
  int components_ = 0;
  int component_size_ = 0;
};

// TEXCOORD_n and COLOR_0 hold floats or normalized unsigned bytes or shorts (glTF 2.0, 3.7.2.1).
bool IsFloatOrUnorm(const AccessorReader& r, const tinygltf::Accessor& a) {
  const int type = r.ComponentType();
  return type == TINYGLTF_COMPONENT_TYPE_FLOAT ||
         (a.normalized && (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                           type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT));
}

bool IsWrapMode(int mode) {
  return mode == TINYGLTF_TEXTURE_WRAP_REPEAT || mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE ||
         mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT;
}

// Turns glTF texture `index` into an entry of *textures (once per texture: *slot_of_texture maps
// glTF texture indices to entries) and sets *slot to it.
bool UseTexture(const tinygltf::Model& model, int index, std::vector<int>* slot_of_texture,
                std::vector<SkinnedTexture>* textures, int* slot, std::string* what) {
  const std::string name = "texture " + std::to_string(index);
  if (index < 0 || static_cast<size_t>(index) >= model.textures.size()) {
    *what = "base colour " + name + " does not exist (the file has " +
            std::to_string(model.textures.size()) + ")";
    return false;
  }
  int& known = (*slot_of_texture)[static_cast<size_t>(index)];
  if (known >= 0) {
    *slot = known;
    return true;
  }
  const tinygltf::Texture& texture = model.textures[static_cast<size_t>(index)];
  if (texture.source < 0 || static_cast<size_t>(texture.source) >= model.images.size()) {
    *what = name + " names image " + std::to_string(texture.source) + ", which does not exist";
    return false;
  }
  const tinygltf::Image& image = model.images[static_cast<size_t>(texture.source)];
  const std::string image_name =
      "image " + std::to_string(texture.source) +
      (image.uri.empty() || image.uri.rfind("data:", 0) == 0 ? std::string()
                                                             : " ('" + image.uri + "')");
  if (image.image.empty()) {
    *what = image_name + " of " + name + " could not be read";
    return false;
  }
  SkinnedTexture out;
  out.width = image.width;
  out.height = image.height;
  if (image.component != 4 || image.bits != 8 || out.width <= 0 || out.height <= 0 ||
      image.image.size() != static_cast<size_t>(out.width) * static_cast<size_t>(out.height) * 4) {
    *what = image_name + " of " + name + " is not decoded to 8-bit RGBA";
    return false;
  }
  out.rgba = image.image;
  if (texture.sampler >= 0) {
    if (static_cast<size_t>(texture.sampler) >= model.samplers.size()) {
      *what = name + " names sampler " + std::to_string(texture.sampler) + ", which does not exist";
      return false;
    }
    const tinygltf::Sampler& sampler = model.samplers[static_cast<size_t>(texture.sampler)];
    if (!IsWrapMode(sampler.wrapS) || !IsWrapMode(sampler.wrapT)) {
      *what = "sampler " + std::to_string(texture.sampler) + " has an unknown wrap mode";
      return false;
    }
    out.wrap_s = sampler.wrapS;
    out.wrap_t = sampler.wrapT;
  }
  known = static_cast<int>(textures->size());
  *slot = known;
  textures->push_back(std::move(out));
  return true;
}

}  // namespace

int Skeleton::FindJoint(std::string_view name) const {
  for (size_t i = 0; i < joint_names.size(); ++i) {
    if (joint_names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

bool LoadSkinnedModel(const std::string& path, SkinnedModel* out, std::string* error) {
  tinygltf::Model model;
  if (!ReadGltfFile(path, &model, error, GltfImages::kDecodeRgba8)) return false;
  if (model.skins.empty()) return Fail(path, "no skin (the model is not rigged)", error);
  const tinygltf::Skin& skin = model.skins[0];
  if (skin.joints.empty()) return Fail(path, "skin 0 has no joints", error);

  const int node_count = static_cast<int>(model.nodes.size());
  std::vector<int> node_parent(node_count, -1);
  for (int n = 0; n < node_count; ++n) {
    for (int c : model.nodes[n].children) {
      if (c < 0 || c >= node_count || node_parent[c] != -1 || c == n) {
        return Fail(path, "node " + std::to_string(n) + " has a bad child " + std::to_string(c),
                    error);
      }
      node_parent[c] = n;
    }
  }
  // Global (scene) transform of every node; depth is bounded by node_count against cycles.
  std::vector<glm::mat4> node_global(node_count);
  std::vector<char> done(node_count, 0);
  std::function<bool(int, int)> global = [&](int n, int depth) -> bool {
    if (done[n]) return true;
    if (depth > node_count) return false;
    glm::mat4 parent(1.0f);
    if (node_parent[n] >= 0) {
      if (!global(node_parent[n], depth + 1)) return false;
      parent = node_global[node_parent[n]];
    }
    node_global[n] = parent * NodeLocal(model.nodes[n]);
    done[n] = 1;
    return true;
  };
  for (int n = 0; n < node_count; ++n) {
    if (!global(n, 0)) return Fail(path, "node hierarchy has a cycle", error);
  }

  SkinnedModel result;
  result.path = path;
  Skeleton& sk = result.skeleton;
  const int joint_count = static_cast<int>(skin.joints.size());
  if (joint_count > 65535) return Fail(path, "more than 65535 joints", error);
  std::vector<int> joint_of_node(node_count, -1);
  for (int j = 0; j < joint_count; ++j) {
    const int n = skin.joints[j];
    if (n < 0 || n >= node_count) {
      return Fail(path, "skin joint " + std::to_string(j) + " names no node", error);
    }
    if (joint_of_node[n] != -1) return Fail(path, "node listed twice in the skin", error);
    joint_of_node[n] = j;
  }
  sk.joint_names.resize(joint_count);
  sk.parents.assign(joint_count, -1);
  sk.rest_local.resize(joint_count);
  sk.rest_model.resize(joint_count);
  for (int j = 0; j < joint_count; ++j) {
    const int n = skin.joints[j];
    sk.joint_names[j] =
        model.nodes[n].name.empty() ? "joint" + std::to_string(j) : model.nodes[n].name;
    // The nearest ancestor that is a joint is the parent; other ancestors fold into the local.
    int a = node_parent[n];
    while (a >= 0 && joint_of_node[a] < 0)
      a = node_parent[a];
    if (a >= 0) {
      sk.parents[j] = joint_of_node[a];
      sk.rest_local[j] = glm::inverse(node_global[a]) * node_global[n];
    } else {
      sk.rest_local[j] = node_global[n];
    }
    sk.rest_model[j] = node_global[n];
  }
  for (int j = 0; j < joint_count; ++j) {
    if (std::count(sk.joint_names.begin(), sk.joint_names.end(), sk.joint_names[j]) > 1) {
      return Fail(path, "joint name '" + sk.joint_names[j] + "' is used twice", error);
    }
  }
  // Parents before children: repeatedly emit joints whose parent has been emitted.
  std::vector<char> emitted(joint_count, 0);
  while (static_cast<int>(sk.order.size()) < joint_count) {
    const size_t before = sk.order.size();
    for (int j = 0; j < joint_count; ++j) {
      if (!emitted[j] && (sk.parents[j] < 0 || emitted[sk.parents[j]])) {
        emitted[j] = 1;
        sk.order.push_back(j);
      }
    }
    if (sk.order.size() == before) return Fail(path, "joint hierarchy has a cycle", error);
  }

  std::string what;
  sk.inverse_bind.assign(joint_count, glm::mat4(1.0f));
  if (skin.inverseBindMatrices >= 0) {
    AccessorReader ibm;
    if (!ibm.Init(model, skin.inverseBindMatrices, &what)) return Fail(path, what, error);
    if (ibm.Count() < static_cast<size_t>(joint_count) || ibm.Components() != 16 ||
        ibm.ComponentType() != TINYGLTF_COMPONENT_TYPE_FLOAT) {
      return Fail(path, "inverseBindMatrices must be one float MAT4 per joint", error);
    }
    for (int j = 0; j < joint_count; ++j)
      sk.inverse_bind[j] = ibm.ReadMat4(j);
  }

  SkinnedMesh& mesh = result.mesh;
  std::vector<int> slot_of_texture(model.textures.size(), -1);
  for (int n = 0; n < node_count; ++n) {
    const tinygltf::Node& node = model.nodes[n];
    if (node.mesh < 0 || node.skin != 0) continue;
    if (node.mesh >= static_cast<int>(model.meshes.size())) {
      return Fail(path, "node " + std::to_string(n) + " names a missing mesh", error);
    }
    for (const tinygltf::Primitive& prim : model.meshes[node.mesh].primitives) {
      if (prim.mode != -1 && prim.mode != TINYGLTF_MODE_TRIANGLES) continue;
      auto attr = [&](const char* name) {
        auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -1 : it->second;
      };
      const int pos_index = attr("POSITION");
      const int joints_index = attr("JOINTS_0");
      const int weights_index = attr("WEIGHTS_0");
      if (pos_index < 0 || joints_index < 0 || weights_index < 0) {
        return Fail(
            path,
            "mesh '" + model.meshes[node.mesh].name + "' lacks POSITION, JOINTS_0 or WEIGHTS_0",
            error);
      }
      AccessorReader pos, nrm, jnt, wgt;
      if (!pos.Init(model, pos_index, &what) || !jnt.Init(model, joints_index, &what) ||
          !wgt.Init(model, weights_index, &what)) {
        return Fail(path, what, error);
      }
      const int normal_index = attr("NORMAL");
      if (normal_index >= 0 && !nrm.Init(model, normal_index, &what))
        return Fail(path, what, error);
      const size_t count = pos.Count();
      if (jnt.Count() != count || wgt.Count() != count ||
          (normal_index >= 0 && nrm.Count() != count)) {
        return Fail(path, "vertex attributes of one primitive differ in count", error);
      }
      const std::string prim_name = "mesh '" + model.meshes[node.mesh].name + "'";

      // Base colour: the material's factor and texture, then the vertex colours.
      SkinnedPrimitive out_prim;
      int tex_coord = 0;
      if (prim.material >= 0) {
        if (static_cast<size_t>(prim.material) >= model.materials.size()) {
          return Fail(path,
                      prim_name + " names material " + std::to_string(prim.material) +
                          ", which does not exist",
                      error);
        }
        const tinygltf::PbrMetallicRoughness& pbr =
            model.materials[static_cast<size_t>(prim.material)].pbrMetallicRoughness;
        const std::vector<double>& c = pbr.baseColorFactor;
        if (c.size() == 4) out_prim.base_color = glm::vec4(c[0], c[1], c[2], c[3]);
        if (pbr.baseColorTexture.index >= 0) {
          if (!UseTexture(model, pbr.baseColorTexture.index, &slot_of_texture, &mesh.textures,
                          &out_prim.texture, &what)) {
            return Fail(path, "material " + std::to_string(prim.material) + ": " + what, error);
          }
          tex_coord = pbr.baseColorTexture.texCoord;
          if (tex_coord < 0 || tex_coord > 7) {
            return Fail(path,
                        "material " + std::to_string(prim.material) +
                            " names texture coordinate set " + std::to_string(tex_coord),
                        error);
          }
        }
      }
      const std::string uv_name = "TEXCOORD_" + std::to_string(tex_coord);
      const int uv_index = attr(uv_name.c_str());
      const int color_index = attr("COLOR_0");
      if (out_prim.texture >= 0 && uv_index < 0) {
        return Fail(path, prim_name + " has a base colour texture but no " + uv_name, error);
      }
      AccessorReader uv, col;
      if (uv_index >= 0) {
        if (!uv.Init(model, uv_index, &what)) return Fail(path, what, error);
        if (uv.Components() != 2 || !IsFloatOrUnorm(uv, model.accessors[uv_index])) {
          return Fail(path,
                      prim_name + ": " + uv_name +
                          " must be a VEC2 of floats or normalized unsigned bytes or shorts",
                      error);
        }
        if (uv.Count() != count) {
          return Fail(path,
                      prim_name + ": " + uv_name + " holds " + std::to_string(uv.Count()) +
                          " elements for " + std::to_string(count) + " vertices",
                      error);
        }
      }
      if (color_index >= 0) {
        if (!col.Init(model, color_index, &what)) return Fail(path, what, error);
        if ((col.Components() != 3 && col.Components() != 4) ||
            !IsFloatOrUnorm(col, model.accessors[color_index])) {
          return Fail(path,
                      prim_name +
                          ": COLOR_0 must be a VEC3 or VEC4 of floats or normalized unsigned "
                          "bytes or shorts",
                      error);
        }
        if (col.Count() != count) {
          return Fail(path,
                      prim_name + ": COLOR_0 holds " + std::to_string(col.Count()) +
                          " elements for " + std::to_string(count) + " vertices",
                      error);
        }
      }

      const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
      for (size_t v = 0; v < count; ++v) {
        mesh.positions.push_back(glm::vec3(pos.Read(v)));
        mesh.normals.push_back(normal_index >= 0 ? glm::vec3(nrm.Read(v)) : glm::vec3(0, 1, 0));
        mesh.uvs.push_back(uv_index >= 0 ? glm::vec2(uv.Read(v)) : glm::vec2(0.0f));
        glm::vec4 color(1.0f);
        if (color_index >= 0) {
          color = col.Read(v);
          if (col.Components() == 3) color.w = 1.0f;
          // Float colours may hold anything; glTF's range is [0, 1] (NaN reads as 0).
          for (int c = 0; c < 4; ++c)
            color[c] = color[c] >= 0.0f ? std::min(color[c], 1.0f) : 0.0f;
        }
        mesh.colors.push_back(color);
        const glm::vec4 jv = jnt.Read(v);
        glm::vec4 wv = wgt.Read(v);
        glm::u16vec4 ji(0);
        for (int c = 0; c < 4; ++c) {
          if (!(jv[c] >= 0.0f && jv[c] < static_cast<float>(joint_count))) {
            if (wv[c] != 0.0f) {
              // The joint index as the file gave it (a float accessor may hold anything).
              char named[32];
              std::snprintf(named, sizeof(named), "%.6g", static_cast<double>(jv[c]));
              return Fail(path,
                          "vertex " + std::to_string(v) + " names joint " + named + " of " +
                              std::to_string(joint_count),
                          error);
            }
            wv[c] = 0.0f;
            continue;
          }
          ji[c] = static_cast<uint16_t>(jv[c]);
          if (!(wv[c] >= 0.0f)) wv[c] = 0.0f;
        }
        const float sum = wv.x + wv.y + wv.z + wv.w;
        if (!(sum > 0.0f) || !std::isfinite(sum)) {
          return Fail(path, "vertex " + std::to_string(v) + " has no skin weight", error);
        }
        mesh.joints.push_back(ji);
        mesh.weights.push_back(wv / sum);
      }
      out_prim.first_index = static_cast<uint32_t>(mesh.indices.size());
      if (prim.indices >= 0) {
        AccessorReader idx;
        if (!idx.Init(model, prim.indices, &what)) return Fail(path, what, error);
        const int type = idx.ComponentType();
        if (idx.Components() != 1 || (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                                      type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                                      type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
          return Fail(path, "indices must be unsigned scalars", error);
        }
        for (size_t i = 0; i < idx.Count(); ++i) {
          const uint32_t k = idx.ReadIndex(i);
          if (k >= count) return Fail(path, "index " + std::to_string(k) + " out of range", error);
          mesh.indices.push_back(base + k);
        }
      } else {
        for (size_t i = 0; i < count; ++i)
          mesh.indices.push_back(base + static_cast<uint32_t>(i));
      }
      out_prim.index_count = static_cast<uint32_t>(mesh.indices.size()) - out_prim.first_index;
      mesh.primitives.push_back(out_prim);
    }
  }
  *out = std::move(result);
  return true;
}

}  // namespace howl
