// Triangle soups built in code: boxes, ramps and floors for tests, benchmarks and tools that need
// a small collision world without a level file. World space, metres, CCW front faces.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "common/world/collision.hpp"

namespace howl {

struct TriangleSoup {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;

  void Quad(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    const uint32_t base = static_cast<uint32_t>(positions.size());
    positions.insert(positions.end(), {a, b, c, d});
    indices.insert(indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  void Tri(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const uint32_t base = static_cast<uint32_t>(positions.size());
    positions.insert(positions.end(), {a, b, c});
    indices.insert(indices.end(), {base, base + 1, base + 2});
  }
  // Axis-aligned box from lo to hi with outward CCW faces.
  void Box(glm::vec3 lo, glm::vec3 hi) {
    const float x0 = lo.x, y0 = lo.y, z0 = lo.z, x1 = hi.x, y1 = hi.y, z1 = hi.z;
    Quad({x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0});
    Quad({x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1});
    Quad({x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1});
    Quad({x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0});
    Quad({x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1});
    Quad({x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0});
  }
  // Ramp rising along +z from (x0..x1, y=0, z=z0) to height h at z0 + len, with a vertical back.
  void Ramp(float x0, float x1, float z0, float len, float h) {
    const float z1 = z0 + len;
    Quad({x0, 0, z0}, {x0, h, z1}, {x1, h, z1}, {x1, 0, z0});
    Quad({x0, 0, z1}, {x1, 0, z1}, {x1, h, z1}, {x0, h, z1});
    Tri({x1, 0, z0}, {x1, h, z1}, {x1, 0, z1});
    Tri({x0, 0, z0}, {x0, 0, z1}, {x0, h, z1});
  }
  // Large floor slab with its top at y = 0 (split into a grid so seams are exercised).
  void Floor(float half = 30.0f, float cell = 5.0f, float thickness = 0.5f) {
    for (float x = -half; x < half; x += cell)
      for (float z = -half; z < half; z += cell)
        Box({x, -thickness, z}, {x + cell, 0.0f, z + cell});
  }

  CollisionWorld Build() const {
    CollisionWorld w;
    w.Build(positions, indices);
    return w;
  }
};

}  // namespace howl
