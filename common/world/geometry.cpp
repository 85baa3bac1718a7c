#include "common/world/geometry.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace howl::geometry {

namespace {

// Ericson's region test. In the face region the point is projected onto the plane with the unit
// normal `n` when one is given: the barycentric reconstruction loses precision on large
// triangles (products of squared edge lengths), the projection does not.
glm::vec3 ClosestPointTriangleImpl(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b,
                                   const glm::vec3& c, const glm::vec3* n) {
  const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0f && d2 <= 0.0f) return a;
  const glm::vec3 bp = p - b;
  const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0f && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) {
    const float den = d1 - d3;
    return den > 0.0f ? a + ab * (d1 / den) : a;
  }
  const glm::vec3 cp = p - c;
  const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0f && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) {
    const float den = d2 - d6;
    return den > 0.0f ? a + ac * (d2 / den) : a;
  }
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f) {
    const float den = (d4 - d3) + (d5 - d6);
    return den > 0.0f ? b + (c - b) * ((d4 - d3) / den) : b;
  }
  if (n != nullptr) return p - *n * glm::dot(p - a, *n);
  const float sum = va + vb + vc;
  if (!(sum > 0.0f)) return a;  // degenerate triangle
  const float denom = 1.0f / sum;
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

glm::vec3 ClosestPointTriangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b,
                               const glm::vec3& c) {
  return ClosestPointTriangleImpl(p, a, b, c, nullptr);
}

void ClosestSegmentSegment(const glm::vec3& p1, const glm::vec3& q1, const glm::vec3& p2,
                           const glm::vec3& q2, glm::vec3* c1, glm::vec3* c2) {
  constexpr float kEps = 1e-12f;
  const glm::vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const float a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  float s = 0.0f, t = 0.0f;
  if (a <= kEps && e <= kEps) {
    *c1 = p1;
    *c2 = p2;
    return;
  }
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0f, 1.0f);
  } else {
    const float c = glm::dot(d1, r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0f, 1.0f);
    } else {
      const float b = glm::dot(d1, d2);
      const float denom = a * e - b * b;
      s = denom > kEps * a * e ? std::clamp((b * f - c * e) / denom, 0.0f, 1.0f) : 0.0f;
      t = (b * s + f) / e;
      if (t < 0.0f) {
        t = 0.0f;
        s = std::clamp(-c / a, 0.0f, 1.0f);
      } else if (t > 1.0f) {
        t = 1.0f;
        s = std::clamp((b - c) / a, 0.0f, 1.0f);
      }
    }
  }
  *c1 = p1 + d1 * s;
  *c2 = p2 + d2 * t;
}

SegmentTriangleResult ClosestSegmentTriangle(const glm::vec3& p, const glm::vec3& q,
                                             const glm::vec3& a, const glm::vec3& b,
                                             const glm::vec3& c) {
  SegmentTriangleResult best;
  // Segment crossing the triangle's interior: distance 0.
  const glm::vec3 n = glm::cross(b - a, c - a);
  const float dp = glm::dot(p - a, n), dq = glm::dot(q - a, n);
  // Inside test, for a point in the plane, by edge orientation against n.
  auto inside = [&](const glm::vec3& x) {
    return glm::dot(glm::cross(b - a, x - a), n) >= 0.0f &&
           glm::dot(glm::cross(c - b, x - b), n) >= 0.0f &&
           glm::dot(glm::cross(a - c, x - c), n) >= 0.0f;
  };
  if ((dp <= 0.0f && dq >= 0.0f) || (dp >= 0.0f && dq <= 0.0f)) {
    if (dp != dq) {
      const glm::vec3 x = p + (q - p) * (dp / (dp - dq));
      if (inside(x)) {
        best.distance = 0.0f;
        best.on_segment = x;
        best.on_triangle = x;
        return best;
      }
    }
  } else if (std::abs(dp) != std::abs(dq)) {
    // Wholly on one side and not parallel: no point of the segment is nearer the plane than
    // the nearer endpoint, so when that endpoint projects inside the triangle, the projection
    // is the closest pair. This is a capsule standing on a floor or beside a wall, the common
    // case in movement queries.
    const bool p_nearer = std::abs(dp) < std::abs(dq);
    const glm::vec3& e = p_nearer ? p : q;
    const float de = p_nearer ? dp : dq;
    const float n2 = glm::dot(n, n);
    const glm::vec3 x = e - n * (de / n2);
    if (inside(x)) {
      best.distance = std::abs(de) / std::sqrt(n2);
      best.on_segment = e;
      best.on_triangle = x;
      return best;
    }
  }
  // Otherwise the closest pair involves a segment endpoint or a triangle edge.
  float best_d2 = 0.0f;
  bool have = false;
  auto consider = [&](const glm::vec3& on_seg, const glm::vec3& on_tri) {
    const glm::vec3 d = on_seg - on_tri;
    const float d2 = glm::dot(d, d);
    if (!have || d2 < best_d2) {
      have = true;
      best_d2 = d2;
      best.on_segment = on_seg;
      best.on_triangle = on_tri;
    }
  };
  const float nl = glm::length(n);
  const glm::vec3 unit = nl > 0.0f ? n / nl : glm::vec3(0.0f);
  const glm::vec3* un = nl > 0.0f ? &unit : nullptr;
  consider(p, ClosestPointTriangleImpl(p, a, b, c, un));
  consider(q, ClosestPointTriangleImpl(q, a, b, c, un));
  const glm::vec3* edges[3][2] = {{&a, &b}, {&b, &c}, {&c, &a}};
  for (const auto& e : edges) {
    glm::vec3 s, t;
    ClosestSegmentSegment(p, q, *e[0], *e[1], &s, &t);
    consider(s, t);
  }
  best.distance = std::sqrt(best_d2);
  return best;
}

}  // namespace howl::geometry
