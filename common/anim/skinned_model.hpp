// Skeleton and skinned mesh of any skinned glTF 2.0 file (.gltf or .glb), loaded with tinygltf.
// Spaces: "model space" is the glTF scene space of the file (whatever axes and unit it uses);
// a rig profile later maps it onto the character space the animation runs in.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/ext/vector_uint4_sized.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace howl {

// Runtime skeleton: flat arrays indexed by joint, in the skin's joint order (so a vertex's
// JOINTS_0 value indexes these arrays directly).
struct Skeleton {
  std::vector<std::string> joint_names;
  std::vector<int> parents;  // parent joint index, -1 for a root joint
  // Joint indices with every parent before its children: the order to evaluate poses in.
  std::vector<int> order;
  // Rest transform of each joint relative to its parent joint, model units; for a root joint,
  // relative to model space with the transforms of its non-joint ancestor nodes folded in.
  std::vector<glm::mat4> rest_local;
  // Rest transform of each joint, model space (rest_local composed down the hierarchy).
  std::vector<glm::mat4> rest_model;
  // Maps a mesh vertex (bind space, as stored in the file) into the joint's local space.
  std::vector<glm::mat4> inverse_bind;

  int JointCount() const { return static_cast<int>(joint_names.size()); }
  // Index of the joint named `name`, or -1.
  int FindJoint(std::string_view name) const;
};

// A material's base colour texture: its image decoded to 8-bit RGBA and its sampler's wrap modes.
struct SkinnedTexture {
  int width = 0;              // pixels
  int height = 0;             // pixels
  std::vector<uint8_t> rgba;  // width * height * 4 bytes, sRGB-encoded, rows top to bottom
  // glTF sampler wrap modes (the GL enum values): 10497 repeat, 33071 clamp to edge, 33648
  // mirrored repeat.
  int wrap_s = 10497;
  int wrap_t = 10497;
};

// One glTF primitive of the skinned mesh: a range of SkinnedMesh::indices with one material.
struct SkinnedPrimitive {
  glm::vec4 base_color{1.0f};  // material baseColorFactor, linear RGBA
  int texture = -1;            // baseColorTexture, into SkinnedMesh::textures; -1 for none
  uint32_t first_index = 0;    // into SkinnedMesh::indices
  uint32_t index_count = 0;
};

// Every primitive of every mesh node bound to the skin, merged into one vertex array. The
// colour of a surface point is texture(uv) * base_color * color (glTF's base colour).
struct SkinnedMesh {
  std::vector<glm::vec3> positions;  // bind space (the mesh's own space), model units
  std::vector<glm::vec3> normals;    // bind space, unit
  std::vector<glm::u16vec4> joints;  // JOINTS_0: skeleton joint indices
  std::vector<glm::vec4> weights;    // WEIGHTS_0, renormalised to sum to 1
  // The TEXCOORD_n set the primitive's base colour texture names (TEXCOORD_0 without one):
  // glTF texture space, (0, 0) the image's top-left corner, (1, 1) its bottom-right; (0, 0)
  // where the primitive has no such attribute.
  std::vector<glm::vec2> uvs;
  std::vector<glm::vec4> colors;  // COLOR_0, linear RGBA (alpha 1 for RGB); white without one
  std::vector<uint32_t> indices;  // triangle list into the vertex arrays
  std::vector<SkinnedPrimitive> primitives;
  std::vector<SkinnedTexture> textures;  // one per glTF texture the primitives use
};

struct SkinnedModel {
  std::string path;
  Skeleton skeleton;
  SkinnedMesh mesh;
};

// Loads the first skin of `path` and the meshes bound to it, with each primitive's base colour
// (factor, texture and vertex colours). On failure returns false and sets *error to a message
// naming the file and the problem: among others, vertex attributes whose counts differ or whose
// types glTF does not allow (TEXCOORD_n: float or normalized unsigned byte/short VEC2; COLOR_0:
// the same as VEC3 or VEC4), a material, texture or image index out of range, or an image that
// is missing or does not decode.
bool LoadSkinnedModel(const std::string& path, SkinnedModel* out, std::string* error);

}  // namespace howl
