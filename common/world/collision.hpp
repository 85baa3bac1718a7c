// Static collision world built from level triangles: a bounding volume hierarchy answering
// raycasts and capsule sweeps/overlaps. World space, metres.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace howl {

struct RayHit {
  float distance = 0.0f;   // metres along the (unit) ray direction
  glm::vec3 point{0.0f};   // world space
  glm::vec3 normal{0.0f};  // unit geometric normal of the hit triangle, facing the ray origin
  uint32_t triangle = 0;   // index of the triangle (first index / 3)
};

// A capsule is the set of points within `radius` of the segment [a, b].
struct Capsule {
  glm::vec3 a{0.0f};
  glm::vec3 b{0.0f};
  float radius = 0.0f;
};

struct SweepHit {
  float fraction = 1.0f;   // of the motion travelled before contact, in [0, 1]
  glm::vec3 point{0.0f};   // contact point, world space
  glm::vec3 normal{0.0f};  // unit, pointing from the geometry toward the capsule
  uint32_t triangle = 0;
};

// One penetration found by an overlap query.
struct Contact {
  glm::vec3 normal{0.0f};  // unit push-out direction, from the geometry toward the capsule
  float depth = 0.0f;      // metres the capsule must move along normal to stop touching
  uint32_t triangle = 0;
  glm::vec3 point{0.0f};  // closest point on the triangle, world space
};

// Sweeps report contact once the capsule's surface is within this distance (metres) of the
// geometry. A capsule that starts within it and moves parallel to or away from a triangle does
// not collide with that triangle, so movement can slide along surfaces it rests on.
inline constexpr float kSweepTolerance = 1e-4f;

class CollisionRegion;

class CollisionWorld {
 public:
  // Builds the BVH. `indices` is a triangle list into `positions`.
  void Build(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices);

  // First hit along origin + t * dir for t in [0, max_distance]; `dir` must be unit length.
  bool Raycast(const glm::vec3& origin, const glm::vec3& dir, float max_distance,
               RayHit* hit) const;

  // Moves `capsule` by `delta` and reports the first contact, if any. A capsule that already
  // overlaps geometry at the start reports fraction 0.
  bool SweepCapsule(const Capsule& capsule, const glm::vec3& delta, SweepHit* hit) const;

  // Writes up to `max_contacts` penetrations of `capsule` to out[0..max_contacts), the deepest
  // ones when there are more; returns the number written.
  int OverlapCapsule(const Capsule& capsule, Contact* out, int max_contacts) const;

  // How far `point` lies inside closed geometry: the distance to the nearest surface when the
  // point is behind every face that is nearest to it (within 0.1 mm), else 0. Only surfaces
  // within `search` metres are considered: a point deeper than that reports 0, so pick `search`
  // above the depth that matters. Meant for closed, outward-facing meshes (the level's solids);
  // metres.
  float PointDepth(const glm::vec3& point, float search) const;

  uint32_t TriangleCount() const { return static_cast<uint32_t>(tris_.size()); }

  // Unit CCW face normal of triangle `triangle` (first index / 3, as in the hit structs);
  // +Y for a triangle that was dropped as degenerate or is out of range.
  glm::vec3 TriangleNormal(uint32_t triangle) const;

 private:
  friend class CollisionRegion;
  struct Tri {
    glm::vec3 v0, v1, v2;
    glm::vec3 normal;       // unit, CCW front face
    glm::vec3 edge_out[3];  // unit, in the plane, out of edges v0v1, v1v2, v2v0
    glm::vec3 lo, hi;       // bounding box, world metres
    uint32_t index;         // triangle number in the input (first index / 3)
  };
  // Calls visit(const Tri&) for every triangle whose own box overlaps [bmin, bmax] until it
  // returns false.
  template <typename Visit>
  void ForEachInBox(const glm::vec3& bmin, const glm::vec3& bmax, Visit&& visit) const;
  // The query bodies, over any triangle source with ForEachInBox's signature and order.
  template <typename ForEach>
  static bool Sweep(ForEach&& for_each, const Capsule& capsule, const glm::vec3& delta,
                    SweepHit* hit);
  template <typename ForEach>
  static int Overlap(ForEach&& for_each, const Capsule& capsule, Contact* out, int max_contacts);

  struct Node {
    glm::vec3 min, max;
    uint32_t first;  // first triangle (leaf) or left child index (inner)
    uint32_t count;  // triangles in a leaf; 0 for an inner node (right child = left + 1)
  };
  std::vector<Tri> tris_;
  std::vector<Node> nodes_;
  std::vector<uint32_t> normal_lookup_;  // input triangle number -> index into tris_, or ~0u
};

// The triangles of a world near one place, gathered from the BVH once so that the many capsule
// queries of one movement tick scan a short list instead of walking the tree each time. A query
// whose box reaches outside the gathered box, or any query once more triangles lie in it than
// the list holds, goes to the whole world. The list keeps the BVH's order, so every answer is
// exactly the world's own: movement stays bit-identical on the server and in prediction.
class CollisionRegion {
 public:
  // Gathers the triangles whose boxes overlap [bmin, bmax] (world metres).
  CollisionRegion(const CollisionWorld& world, const glm::vec3& bmin, const glm::vec3& bmax);

  bool SweepCapsule(const Capsule& capsule, const glm::vec3& delta, SweepHit* hit) const;
  int OverlapCapsule(const Capsule& capsule, Contact* out, int max_contacts) const;
  glm::vec3 TriangleNormal(uint32_t triangle) const { return world_.TriangleNormal(triangle); }

  // False when the region held too many triangles and answers from the whole world.
  bool Gathered() const { return count_ >= 0; }

 private:
  static constexpr int kCapacity = 96;
  bool Contains(const glm::vec3& bmin, const glm::vec3& bmax) const;
  template <typename Visit>
  void ForEachInBox(const glm::vec3& bmin, const glm::vec3& bmax, Visit&& visit) const;

  const CollisionWorld& world_;
  glm::vec3 min_, max_;
  int count_ = 0;  // -1 after an overflow
  const CollisionWorld::Tri* tris_[kCapacity];
};

}  // namespace howl
