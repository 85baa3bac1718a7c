// Finiteness checks for the values the simulation and the animation validate: a float, a vector
// or a matrix is finite when every component is neither infinite nor NaN.
#pragma once

#include <cmath>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace howl {

inline bool Finite(float v) {
  return std::isfinite(v);
}

inline bool Finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

inline bool Finite(const glm::mat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

}  // namespace howl
