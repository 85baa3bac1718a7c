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

// One glTF primitive of the skinned mesh: a range of SkinnedMesh::indices with one material.
struct SkinnedPrimitive {
  glm::vec4 base_color{1.0f};  // material baseColorFactor, linear RGBA
  uint32_t first_index = 0;    // into SkinnedMesh::indices
  uint32_t index_count = 0;
};

// Every primitive of every mesh node bound to the skin, merged into one vertex array.
struct SkinnedMesh {
  std::vector<glm::vec3> positions;  // bind space (the mesh's own space), model units
  std::vector<glm::vec3> normals;    // bind space, unit
  std::vector<glm::u16vec4> joints;  // JOINTS_0: skeleton joint indices
  std::vector<glm::vec4> weights;    // WEIGHTS_0, renormalised to sum to 1
  std::vector<uint32_t> indices;     // triangle list into the vertex arrays
  std::vector<SkinnedPrimitive> primitives;
};

struct SkinnedModel {
  std::string path;
  Skeleton skeleton;
  SkinnedMesh mesh;
};

// Loads the first skin of `path` and the meshes bound to it. On failure returns false and sets
// *error to a message naming the file and the problem.
bool LoadSkinnedModel(const std::string& path, SkinnedModel* out, std::string* error);

}  // namespace howl
