// Bone rotations from solved joint positions, in character space: the rotation that points a
// bone along its new direction while its reference normal follows the parent, so bones keep
// their roll. Shared by the rig builder and the animator.
#pragma once

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

namespace howl::bone_math {

inline glm::vec3 Translation(const glm::mat4& m) {
  return glm::vec3(m[3]);
}

// A unit vector perpendicular to `d`, from the character axis least aligned with it.
inline glm::vec3 ReferenceNormal(const glm::vec3& d) {
  const glm::vec3 axis = std::abs(d.x) < 0.7f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(axis - d * glm::dot(axis, d));
}

// Shortest rotation taking unit `a` onto unit `b`.
inline glm::quat FromTo(const glm::vec3& a, const glm::vec3& b) {
  const float c = glm::dot(a, b);
  if (c < -0.999999f) {
    glm::vec3 axis = glm::cross(glm::vec3(1, 0, 0), a);
    if (glm::length(axis) < 1e-3f) axis = glm::cross(glm::vec3(0, 1, 0), a);
    return glm::angleAxis(3.14159265f, glm::normalize(axis));
  }
  const glm::vec3 axis = glm::cross(a, b);
  return glm::normalize(glm::quat(1.0f + c, axis.x, axis.y, axis.z));
}

// The rotation taking the basis (d0, n0) onto (d1, n1); all unit, n perpendicular to d.
inline glm::mat3 BasisRotation(const glm::vec3& d0, const glm::vec3& n0, const glm::vec3& d1,
                               const glm::vec3& n1) {
  const glm::mat3 from(d0, n0, glm::cross(d0, n0));
  const glm::mat3 to(d1, n1, glm::cross(d1, n1));
  return to * glm::transpose(from);
}

// Rotation of a bone whose rest direction is `rest_dir` and reference normal `rest_normal`,
// now pointing along `dir` (unit), with its normal kept as close as possible to the parent's
// rotation of the rest normal: the bone never rolls against its parent.
inline glm::mat3 BoneRotation(const glm::mat3& parent_delta, const glm::vec3& rest_dir,
                              const glm::vec3& rest_normal, const glm::vec3& dir) {
  const glm::vec3 carried = parent_delta * rest_normal;
  glm::vec3 n = carried - dir * glm::dot(carried, dir);
  const float len = glm::length(n);
  if (len < 1e-4f) {
    // The carried normal lies along the bone: fall back to the smallest turn from the parent.
    const glm::quat q = FromTo(glm::normalize(parent_delta * rest_dir), dir);
    return glm::mat3_cast(q) * parent_delta;
  }
  return BasisRotation(rest_dir, rest_normal, dir, n / len);
}

}  // namespace howl::bone_math
