// Closest-point queries between points, segments and triangles (after Ericson, "Real-Time
// Collision Detection", 5.1). Used by the collision world; any space, any consistent unit.
#pragma once

#include <glm/vec3.hpp>

namespace howl::geometry {

// Closest point on triangle (a, b, c) to p. Handles degenerate triangles.
glm::vec3 ClosestPointTriangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b,
                               const glm::vec3& c);

// Closest points between segments [p1, q1] and [p2, q2].
void ClosestSegmentSegment(const glm::vec3& p1, const glm::vec3& q1, const glm::vec3& p2,
                           const glm::vec3& q2, glm::vec3* c1, glm::vec3* c2);

struct SegmentTriangleResult {
  float distance = 0.0f;        // between the two closest points, >= 0
  glm::vec3 on_segment{0.0f};   // closest point on the segment
  glm::vec3 on_triangle{0.0f};  // closest point on the triangle
};

// Closest points between segment [p, q] and triangle (a, b, c); distance 0 when they cross.
SegmentTriangleResult ClosestSegmentTriangle(const glm::vec3& p, const glm::vec3& q,
                                             const glm::vec3& a, const glm::vec3& b,
                                             const glm::vec3& c);

}  // namespace howl::geometry
