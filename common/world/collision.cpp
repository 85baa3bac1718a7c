#include "common/world/collision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "common/world/geometry.hpp"

namespace howl {
namespace {

constexpr uint32_t kLeafSize = 4;
// Traversal stack size. Build() switches to median splits below kSahDepth, so no tree is deeper
// than kSahDepth + log2(triangles) < kMaxStack.
constexpr int kMaxStack = 96;
constexpr uint32_t kSahDepth = 32;

struct Aabb {
  glm::vec3 min{std::numeric_limits<float>::max()};
  glm::vec3 max{-std::numeric_limits<float>::max()};
  void Grow(const glm::vec3& p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
  }
  void Grow(const Aabb& b) {
    min = glm::min(min, b.min);
    max = glm::max(max, b.max);
  }
  float HalfArea() const {
    const glm::vec3 d = max - min;
    return d.x * d.y + d.y * d.z + d.z * d.x;
  }
};

bool Overlaps(const glm::vec3& amin, const glm::vec3& amax, const glm::vec3& bmin,
              const glm::vec3& bmax) {
  return amin.x <= bmax.x && amax.x >= bmin.x && amin.y <= bmax.y && amax.y >= bmin.y &&
         amin.z <= bmax.z && amax.z >= bmin.z;
}

// Slab test; returns the entry distance or +inf for a miss. `inv` is 1/dir with zeros replaced
// by huge values so the products stay finite.
float RayBox(const glm::vec3& o, const glm::vec3& inv, float tmax, const glm::vec3& bmin,
             const glm::vec3& bmax) {
  const glm::vec3 t0 = (bmin - o) * inv;
  const glm::vec3 t1 = (bmax - o) * inv;
  const glm::vec3 lo = glm::min(t0, t1);
  const glm::vec3 hi = glm::max(t0, t1);
  const float enter = std::max(std::max(lo.x, lo.y), std::max(lo.z, 0.0f));
  const float exit = std::min(std::min(hi.x, hi.y), std::min(hi.z, tmax));
  return enter <= exit ? enter : std::numeric_limits<float>::infinity();
}

float SafeInv(float d) {
  if (std::abs(d) < 1e-30f) return d < 0.0f ? -1e30f : 1e30f;
  return 1.0f / d;
}

}  // namespace

void CollisionWorld::Build(const std::vector<glm::vec3>& positions,
                           const std::vector<uint32_t>& indices) {
  tris_.clear();
  nodes_.clear();
  normal_lookup_.clear();
  const size_t count = indices.size() / 3;
  tris_.reserve(count);
  for (size_t t = 0; t < count; ++t) {
    const uint32_t i0 = indices[t * 3], i1 = indices[t * 3 + 1], i2 = indices[t * 3 + 2];
    if (i0 >= positions.size() || i1 >= positions.size() || i2 >= positions.size()) continue;
    Tri tri;
    tri.v0 = positions[i0];
    tri.v1 = positions[i1];
    tri.v2 = positions[i2];
    const glm::vec3 n = glm::cross(tri.v1 - tri.v0, tri.v2 - tri.v0);
    const float len = glm::length(n);
    // Degenerate and non-finite triangles cannot be hit and would poison the closest-point math.
    if (!(len > 1e-12f) || !std::isfinite(len)) continue;
    tri.normal = n / len;
    // Edge x normal points away from the triangle for a CCW front face.
    tri.edge_out[0] = glm::normalize(glm::cross(tri.v1 - tri.v0, tri.normal));
    tri.edge_out[1] = glm::normalize(glm::cross(tri.v2 - tri.v1, tri.normal));
    tri.edge_out[2] = glm::normalize(glm::cross(tri.v0 - tri.v2, tri.normal));
    tri.lo = glm::min(tri.v0, glm::min(tri.v1, tri.v2));
    tri.hi = glm::max(tri.v0, glm::max(tri.v1, tri.v2));
    tri.index = static_cast<uint32_t>(t);
    tris_.push_back(tri);
  }
  if (tris_.empty()) return;

  std::vector<glm::vec3> centroid(tris_.size());
  std::vector<Aabb> box(tris_.size());
  for (size_t i = 0; i < tris_.size(); ++i) {
    box[i].Grow(tris_[i].v0);
    box[i].Grow(tris_[i].v1);
    box[i].Grow(tris_[i].v2);
    centroid[i] = (box[i].min + box[i].max) * 0.5f;
  }
  std::vector<uint32_t> order(tris_.size());
  for (uint32_t i = 0; i < order.size(); ++i)
    order[i] = i;

  nodes_.reserve(tris_.size() * 2);
  nodes_.push_back(Node{});
  struct Job {
    uint32_t node, first, count, depth;
  };
  std::vector<Job> jobs{{0, 0, static_cast<uint32_t>(tris_.size()), 0}};
  while (!jobs.empty()) {
    const Job job = jobs.back();
    jobs.pop_back();
    Aabb bounds, cbounds;
    for (uint32_t i = job.first; i < job.first + job.count; ++i) {
      bounds.Grow(box[order[i]]);
      cbounds.Grow(centroid[order[i]]);
    }
    Node& node = nodes_[job.node];
    node.min = bounds.min;
    node.max = bounds.max;
    if (job.count <= kLeafSize) {
      node.first = job.first;
      node.count = job.count;
      continue;
    }
    // Binned SAH along the widest centroid axis.
    const glm::vec3 extent = cbounds.max - cbounds.min;
    int axis = 0;
    if (extent.y > extent.x) axis = 1;
    if (extent.z > extent[axis]) axis = 2;
    uint32_t mid = job.first + job.count / 2;
    bool split_done = false;
    if (extent[axis] > 1e-9f && job.depth < kSahDepth) {
      constexpr int kBins = 12;
      Aabb bin_box[kBins];
      uint32_t bin_count[kBins] = {};
      const float scale = kBins / extent[axis];
      auto bin_of = [&](uint32_t tri) {
        int b = static_cast<int>((centroid[tri][axis] - cbounds.min[axis]) * scale);
        return std::clamp(b, 0, kBins - 1);
      };
      for (uint32_t i = job.first; i < job.first + job.count; ++i) {
        const int b = bin_of(order[i]);
        bin_box[b].Grow(box[order[i]]);
        ++bin_count[b];
      }
      float best_cost = std::numeric_limits<float>::max();
      int best_split = -1;
      for (int split = 1; split < kBins; ++split) {
        Aabb l, r;
        uint32_t nl = 0, nr = 0;
        for (int b = 0; b < split; ++b) {
          if (bin_count[b]) l.Grow(bin_box[b]);
          nl += bin_count[b];
        }
        for (int b = split; b < kBins; ++b) {
          if (bin_count[b]) r.Grow(bin_box[b]);
          nr += bin_count[b];
        }
        if (nl == 0 || nr == 0) continue;
        const float cost =
            l.HalfArea() * static_cast<float>(nl) + r.HalfArea() * static_cast<float>(nr);
        if (cost < best_cost) {
          best_cost = cost;
          best_split = split;
        }
      }
      if (best_split > 0) {
        uint32_t* begin = order.data() + job.first;
        uint32_t* end = begin + job.count;
        uint32_t* split =
            std::stable_partition(begin, end, [&](uint32_t t) { return bin_of(t) < best_split; });
        mid = static_cast<uint32_t>(split - order.data());
        split_done = true;
      }
    }
    if (!split_done) {
      std::nth_element(
          order.begin() + job.first, order.begin() + mid, order.begin() + job.first + job.count,
          [&](uint32_t a, uint32_t b) { return centroid[a][axis] < centroid[b][axis]; });
    }
    const uint32_t left = static_cast<uint32_t>(nodes_.size());
    nodes_.push_back(Node{});
    nodes_.push_back(Node{});
    nodes_[job.node].first = left;
    nodes_[job.node].count = 0;
    jobs.push_back({left + 1, mid, job.first + job.count - mid, job.depth + 1});
    jobs.push_back({left, job.first, mid - job.first, job.depth + 1});
  }
  std::vector<Tri> sorted(tris_.size());
  for (size_t i = 0; i < order.size(); ++i)
    sorted[i] = tris_[order[i]];
  tris_ = std::move(sorted);
  normal_lookup_.assign(count, ~0u);
  for (uint32_t i = 0; i < tris_.size(); ++i)
    normal_lookup_[tris_[i].index] = i;
}

glm::vec3 CollisionWorld::TriangleNormal(uint32_t triangle) const {
  if (triangle >= normal_lookup_.size() || normal_lookup_[triangle] == ~0u)
    return glm::vec3(0.0f, 1.0f, 0.0f);
  return tris_[normal_lookup_[triangle]].normal;
}

bool CollisionWorld::Raycast(const glm::vec3& origin, const glm::vec3& dir, float max_distance,
                             RayHit* hit) const {
  if (nodes_.empty() || !(max_distance >= 0.0f)) return false;
  const glm::vec3 inv(SafeInv(dir.x), SafeInv(dir.y), SafeInv(dir.z));
  float best = max_distance;
  const Tri* best_tri = nullptr;
  uint32_t stack[kMaxStack];
  int sp = 0;
  if (RayBox(origin, inv, best, nodes_[0].min, nodes_[0].max) ==
      std::numeric_limits<float>::infinity())
    return false;
  stack[sp++] = 0;
  while (sp > 0) {
    const Node& node = nodes_[stack[--sp]];
    if (node.count > 0) {
      for (uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Tri& t = tris_[i];
        // Moller-Trumbore, double-sided.
        const glm::vec3 e1 = t.v1 - t.v0, e2 = t.v2 - t.v0;
        const glm::vec3 p = glm::cross(dir, e2);
        const float det = glm::dot(e1, p);
        if (std::abs(det) < 1e-12f) continue;
        const float inv_det = 1.0f / det;
        const glm::vec3 s = origin - t.v0;
        const float u = glm::dot(s, p) * inv_det;
        if (u < 0.0f || u > 1.0f) continue;
        const glm::vec3 q = glm::cross(s, e1);
        const float v = glm::dot(dir, q) * inv_det;
        if (v < 0.0f || u + v > 1.0f) continue;
        const float dist = glm::dot(e2, q) * inv_det;
        if (dist >= 0.0f && dist <= best) {
          best = dist;
          best_tri = &t;
        }
      }
      continue;
    }
    const uint32_t l = node.first, r = node.first + 1;
    const float tl = RayBox(origin, inv, best, nodes_[l].min, nodes_[l].max);
    const float tr = RayBox(origin, inv, best, nodes_[r].min, nodes_[r].max);
    constexpr float kMiss = std::numeric_limits<float>::infinity();
    // Push the farther child first so the nearer one is popped first.
    if (tl != kMiss && tr != kMiss && sp + 2 <= kMaxStack) {
      if (tl <= tr) {
        stack[sp++] = r;
        stack[sp++] = l;
      } else {
        stack[sp++] = l;
        stack[sp++] = r;
      }
    } else if (tl != kMiss && sp < kMaxStack) {
      stack[sp++] = l;
    } else if (tr != kMiss && sp < kMaxStack) {
      stack[sp++] = r;
    }
  }
  if (best_tri == nullptr) return false;
  if (hit) {
    hit->distance = best;
    hit->point = origin + dir * best;
    hit->normal = glm::dot(best_tri->normal, dir) > 0.0f ? -best_tri->normal : best_tri->normal;
    hit->triangle = best_tri->index;
  }
  return true;
}

template <typename Visit>
void CollisionWorld::ForEachInBox(const glm::vec3& bmin, const glm::vec3& bmax,
                                  Visit&& visit) const {
  if (nodes_.empty()) return;
  uint32_t stack[kMaxStack];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const Node& node = nodes_[stack[--sp]];
    if (!Overlaps(node.min, node.max, bmin, bmax)) continue;
    if (node.count > 0) {
      // A leaf's box bounds all its triangles; most of them lie outside the query box.
      for (uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Tri& tri = tris_[i];
        if (!Overlaps(tri.lo, tri.hi, bmin, bmax)) continue;
        if (!visit(tri)) return;
      }
    } else if (sp + 2 <= kMaxStack) {
      stack[sp++] = node.first + 1;
      stack[sp++] = node.first;
    }
  }
}

namespace {

// Unit push-out direction from the triangle toward the segment, from a closest-point result.
glm::vec3 ContactNormal(const geometry::SegmentTriangleResult& r, const glm::vec3& face_normal,
                        const glm::vec3& seg_mid, const glm::vec3& tri_v0) {
  if (r.distance > 1e-6f) return (r.on_segment - r.on_triangle) / r.distance;
  // The segment touches or crosses the triangle: push out along the face normal, toward the
  // side the segment's midpoint lies on (front side when it lies in the plane).
  return glm::dot(seg_mid - tri_v0, face_normal) < 0.0f ? -face_normal : face_normal;
}

// Rounding allowance, metres, for the separation test below: far above float error in the dot
// products at arena coordinates (~1e-5 m), far below anything a player could notice.
constexpr float kPlaneSlack = 1e-4f;

// Whether the segment [a, b], moved by anything from zero to `delta`, stays farther than
// `clearance` from the triangle: true when one plane through the triangle (its own, or the
// plane through an edge perpendicular to it) has the whole swept segment beyond it by more.
// Signed distances to a plane are affine in the segment parameter and the move fraction, so
// their extremes are at the four corners. Most triangles a query box reaches are rejected here
// before the closest-point search: walls beside a player, the floor below a jump, and the
// other half of a floor quad, whose box covers the whole floor.
template <typename Tri>
bool Separated(const Tri& tri, const glm::vec3& a, const glm::vec3& b, const glm::vec3& delta,
               float clearance) {
  const float c = clearance + kPlaneSlack;
  auto beyond = [&](const glm::vec3& origin, const glm::vec3& axis) {
    const float da = glm::dot(a - origin, axis), db = glm::dot(b - origin, axis);
    const float dd = glm::dot(delta, axis);
    const float lo = std::min(std::min(da, db), std::min(da, db) + dd);
    return lo > c;
  };
  if (beyond(tri.v0, tri.normal) || beyond(tri.v0, -tri.normal)) return true;
  return beyond(tri.v0, tri.edge_out[0]) || beyond(tri.v1, tri.edge_out[1]) ||
         beyond(tri.v2, tri.edge_out[2]);
}

}  // namespace

template <typename ForEach>
bool CollisionWorld::Sweep(ForEach&& for_each, const Capsule& capsule, const glm::vec3& delta,
                           SweepHit* hit) {
  if (!(capsule.radius >= 0.0f)) return false;
  const float len = glm::length(delta);
  if (!std::isfinite(len)) return false;
  float best = std::numeric_limits<float>::infinity();
  SweepHit result;
  auto query_box = [&](float t_end, glm::vec3* bmin, glm::vec3* bmax) {
    const glm::vec3 lo = glm::min(capsule.a, capsule.b), hi = glm::max(capsule.a, capsule.b);
    const glm::vec3 d = delta * t_end;
    const glm::vec3 pad(capsule.radius + kSweepTolerance);
    *bmin = glm::min(lo, lo + d) - pad;
    *bmax = glm::max(hi, hi + d) + pad;
  };
  glm::vec3 bmin, bmax;
  query_box(1.0f, &bmin, &bmax);
  const glm::vec3 mid = (capsule.a + capsule.b) * 0.5f;

  for_each(bmin, bmax, [&](const Tri& tri) {
    if (Separated(tri, capsule.a, capsule.b, delta, capsule.radius + kSweepTolerance)) {
      return true;
    }
    // Conservative advancement with Newton steps. The distance between a translating convex
    // segment and a convex triangle is a convex function of t, so its tangent never overshoots
    // the first time of contact, and a non-negative slope means the two never get closer.
    float t = 0.0f;
    for (int iter = 0; iter < 32; ++iter) {
      const glm::vec3 a = capsule.a + delta * t, b = capsule.b + delta * t;
      const geometry::SegmentTriangleResult r =
          geometry::ClosestSegmentTriangle(a, b, tri.v0, tri.v1, tri.v2);
      const float gap = r.distance - capsule.radius;
      const glm::vec3 n = ContactNormal(r, tri.normal, mid + delta * t, tri.v0);
      // Rate of change of the distance per unit t (moving along n increases it).
      const float slope = glm::dot(delta, n);
      const bool approaching = slope < -1e-4f * len;
      // Already touching (within the tolerance) and sliding or separating: no contact.
      if (gap <= kSweepTolerance && (gap < -kSweepTolerance || approaching || iter > 0)) {
        if (t < best) {
          best = t;
          result.fraction = t;
          result.point = r.on_triangle;
          result.normal = n;
          result.triangle = tri.index;
        }
        return true;
      }
      if (!approaching) return true;  // never closer than now
      t += (gap - 0.5f * kSweepTolerance) / -slope;
      if (t >= best || t > 1.0f) return true;
    }
    // Out of iterations: report the conservative time reached so far.
    if (t < best && t <= 1.0f) {
      const glm::vec3 a = capsule.a + delta * t, b = capsule.b + delta * t;
      const geometry::SegmentTriangleResult r =
          geometry::ClosestSegmentTriangle(a, b, tri.v0, tri.v1, tri.v2);
      best = t;
      result.fraction = t;
      result.point = r.on_triangle;
      result.normal = ContactNormal(r, tri.normal, mid + delta * t, tri.v0);
      result.triangle = tri.index;
    }
    return true;
  });
  if (!(best <= 1.0f)) return false;
  if (hit) *hit = result;
  return true;
}

template <typename ForEach>
int CollisionWorld::Overlap(ForEach&& for_each, const Capsule& capsule, Contact* out,
                            int max_contacts) {
  if (out == nullptr || max_contacts <= 0 || !(capsule.radius > 0.0f)) return 0;
  const glm::vec3 pad(capsule.radius);
  const glm::vec3 bmin = glm::min(capsule.a, capsule.b) - pad;
  const glm::vec3 bmax = glm::max(capsule.a, capsule.b) + pad;
  const glm::vec3 mid = (capsule.a + capsule.b) * 0.5f;
  int written = 0;
  for_each(bmin, bmax, [&](const Tri& tri) {
    if (Separated(tri, capsule.a, capsule.b, glm::vec3(0.0f), capsule.radius)) {
      return true;
    }
    const geometry::SegmentTriangleResult r =
        geometry::ClosestSegmentTriangle(capsule.a, capsule.b, tri.v0, tri.v1, tri.v2);
    if (r.distance >= capsule.radius) return true;
    Contact c;
    c.normal = ContactNormal(r, tri.normal, mid, tri.v0);
    c.point = r.on_triangle;
    c.triangle = tri.index;
    if (r.distance > 1e-6f) {
      c.depth = capsule.radius - r.distance;
    } else {
      // Crossing the plane: the deepest endpoint behind the push-out plane sets the depth.
      const float da = glm::dot(capsule.a - tri.v0, c.normal);
      const float db = glm::dot(capsule.b - tri.v0, c.normal);
      c.depth = capsule.radius + std::max(0.0f, -std::min(da, db));
    }
    if (written < max_contacts) {
      out[written++] = c;
    } else {
      // Full: keep the deepest contacts.
      int shallowest = 0;
      for (int i = 1; i < written; ++i)
        if (out[i].depth < out[shallowest].depth) shallowest = i;
      if (c.depth > out[shallowest].depth) out[shallowest] = c;
    }
    return true;
  });
  return written;
}

bool CollisionWorld::SweepCapsule(const Capsule& capsule, const glm::vec3& delta,
                                  SweepHit* hit) const {
  if (nodes_.empty()) return false;
  return Sweep([this](const glm::vec3& lo, const glm::vec3& hi,
                      auto&& visit) { ForEachInBox(lo, hi, visit); },
               capsule, delta, hit);
}

int CollisionWorld::OverlapCapsule(const Capsule& capsule, Contact* out, int max_contacts) const {
  if (nodes_.empty()) return 0;
  return Overlap([this](const glm::vec3& lo, const glm::vec3& hi,
                        auto&& visit) { ForEachInBox(lo, hi, visit); },
                 capsule, out, max_contacts);
}

float CollisionWorld::PointDepth(const glm::vec3& point, float search) const {
  if (nodes_.empty() || !(search > 0.0f)) return 0.0f;
  const glm::vec3 pad(search);
  float nearest = search;
  bool inside = false;
  // Faces sharing the nearest point (an edge or corner of a solid) must all face away from the
  // point for it to be inside: at a convex edge the point can be behind one face's plane and
  // still outside.
  constexpr float kTie = 1e-4f;
  ForEachInBox(point - pad, point + pad, [&](const Tri& tri) {
    const glm::vec3 q = geometry::ClosestPointTriangle(point, tri.v0, tri.v1, tri.v2);
    const float d = glm::length(point - q);
    if (d > nearest + kTie) return true;
    const bool behind = glm::dot(point - tri.v0, tri.normal) < 0.0f;
    if (d < nearest - kTie) {
      nearest = d;
      inside = behind;
    } else {
      nearest = std::min(nearest, d);
      inside = inside && behind;
    }
    return true;
  });
  return inside ? nearest : 0.0f;
}

CollisionRegion::CollisionRegion(const CollisionWorld& world, const glm::vec3& bmin,
                                 const glm::vec3& bmax)
    : world_(world), min_(bmin), max_(bmax) {
  world.ForEachInBox(bmin, bmax, [&](const CollisionWorld::Tri& tri) {
    if (count_ == kCapacity) {
      count_ = -1;
      return false;
    }
    tris_[count_++] = &tri;
    return true;
  });
}

bool CollisionRegion::Contains(const glm::vec3& bmin, const glm::vec3& bmax) const {
  return count_ >= 0 && bmin.x >= min_.x && bmin.y >= min_.y && bmin.z >= min_.z &&
         bmax.x <= max_.x && bmax.y <= max_.y && bmax.z <= max_.z;
}

// A triangle whose box overlaps the query box overlaps the gathered box too, and the list is in
// the BVH's visiting order, so this visits exactly what the world's walk would, in its order.
template <typename Visit>
void CollisionRegion::ForEachInBox(const glm::vec3& bmin, const glm::vec3& bmax,
                                   Visit&& visit) const {
  if (!Contains(bmin, bmax)) {
    world_.ForEachInBox(bmin, bmax, visit);
    return;
  }
  for (int i = 0; i < count_; ++i) {
    const CollisionWorld::Tri& tri = *tris_[i];
    if (!Overlaps(tri.lo, tri.hi, bmin, bmax)) continue;
    if (!visit(tri)) return;
  }
}

bool CollisionRegion::SweepCapsule(const Capsule& capsule, const glm::vec3& delta,
                                   SweepHit* hit) const {
  if (world_.nodes_.empty()) return false;
  return CollisionWorld::Sweep([this](const glm::vec3& lo, const glm::vec3& hi,
                                      auto&& visit) { ForEachInBox(lo, hi, visit); },
                               capsule, delta, hit);
}

int CollisionRegion::OverlapCapsule(const Capsule& capsule, Contact* out, int max_contacts) const {
  if (world_.nodes_.empty()) return 0;
  return CollisionWorld::Overlap([this](const glm::vec3& lo, const glm::vec3& hi,
                                        auto&& visit) { ForEachInBox(lo, hi, visit); },
                                 capsule, out, max_contacts);
}

}  // namespace howl
