// Level geometry for tests that build their own: a closed box of 12 outward-facing triangles.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace howl {

// Appends the box from corner `lo` to corner `hi` (world metres) to a triangle soup.
inline void AddBox(const glm::vec3& lo, const glm::vec3& hi, std::vector<glm::vec3>* pos,
                   std::vector<uint32_t>* idx) {
  const uint32_t b = static_cast<uint32_t>(pos->size());
  for (int i = 0; i < 8; ++i)
    pos->push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
  const uint32_t faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) {
    for (uint32_t v : f)
      idx->push_back(b + v);
  }
}

}  // namespace howl
