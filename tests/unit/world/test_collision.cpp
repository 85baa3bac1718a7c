#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "common/world/collision.hpp"
#include "common/world/geometry.hpp"
#include "common/world/level.hpp"
#include "common/world/triangle_soup.hpp"

namespace howl {
namespace {

constexpr float kTol = 1e-4f;

CollisionWorld UnitBox() {
  TriangleSoup s;
  s.Box({-1, -1, -1}, {1, 1, 1});
  return s.Build();
}

TEST(CollisionRaycast, HitsBoxFaceWithDistancePointAndNormal) {
  const CollisionWorld w = UnitBox();
  EXPECT_EQ(w.TriangleCount(), 12u);
  RayHit hit;
  ASSERT_TRUE(w.Raycast({0.25f, 0.5f, -5.0f}, {0, 0, 1}, 100.0f, &hit));
  EXPECT_NEAR(hit.distance, 4.0f, kTol);
  EXPECT_NEAR(hit.point.x, 0.25f, kTol);
  EXPECT_NEAR(hit.point.y, 0.5f, kTol);
  EXPECT_NEAR(hit.point.z, -1.0f, kTol);
  EXPECT_NEAR(hit.normal.z, -1.0f, kTol);
  // The triangle index is the input triangle: the -z face is quad 5 (triangles 10 and 11).
  EXPECT_TRUE(hit.triangle == 10u || hit.triangle == 11u) << hit.triangle;
}

TEST(CollisionRaycast, NormalFacesTheRayFromInside) {
  const CollisionWorld w = UnitBox();
  RayHit hit;
  ASSERT_TRUE(w.Raycast({0, 0, 0}, {0, 1, 0}, 10.0f, &hit));
  EXPECT_NEAR(hit.distance, 1.0f, kTol);
  EXPECT_NEAR(hit.normal.y, -1.0f, kTol);  // top face's front normal is +y, flipped to the ray
}

TEST(CollisionRaycast, MissesAndRespectsMaxDistance) {
  const CollisionWorld w = UnitBox();
  RayHit hit;
  EXPECT_FALSE(w.Raycast({0, 5, 0}, {0, 1, 0}, 100.0f, &hit));   // pointing away
  EXPECT_FALSE(w.Raycast({3, 0, -5}, {0, 0, 1}, 100.0f, &hit));  // passes beside
  EXPECT_FALSE(w.Raycast({0, 0, -5}, {0, 0, 1}, 3.99f, &hit));   // too short
  EXPECT_TRUE(w.Raycast({0, 0, -5}, {0, 0, 1}, 4.01f, &hit));
  EXPECT_FALSE(CollisionWorld{}.Raycast({0, 0, 0}, {0, 0, 1}, 10.0f, &hit));  // empty world
}

TEST(CollisionRaycast, GrazingAlongAFaceAndAxisAlignedDirections) {
  const CollisionWorld w = UnitBox();
  RayHit hit;
  // Parallel to the top face just above it: no hit.
  EXPECT_FALSE(w.Raycast({-5, 1.001f, 0}, {1, 0, 0}, 100.0f, &hit));
  // Just below it: hits the -x face.
  ASSERT_TRUE(w.Raycast({-5, 0.999f, 0}, {1, 0, 0}, 100.0f, &hit));
  EXPECT_NEAR(hit.distance, 4.0f, kTol);
  EXPECT_NEAR(hit.normal.x, -1.0f, kTol);
  // Oblique ray hits the corner region.
  const glm::vec3 d = glm::normalize(glm::vec3(1, 1, 1));
  ASSERT_TRUE(w.Raycast({-3, -3, -3}, d, 100.0f, &hit));
  EXPECT_NEAR(hit.distance, std::sqrt(12.0f), 1e-3f);
}

TEST(CollisionRaycast, MatchesBruteForceOnManyBoxes) {
  TriangleSoup s;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> pos(-20.0f, 20.0f), size(0.2f, 3.0f);
  for (int i = 0; i < 200; ++i) {
    const glm::vec3 lo(pos(rng), pos(rng) * 0.2f, pos(rng));
    s.Box(lo, lo + glm::vec3(size(rng), size(rng), size(rng)));
  }
  const CollisionWorld w = s.Build();
  std::uniform_real_distribution<float> dir(-1.0f, 1.0f);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const glm::vec3 o(pos(rng), pos(rng) * 0.3f, pos(rng));
    glm::vec3 d(dir(rng), dir(rng), dir(rng));
    if (glm::length(d) < 1e-3f) continue;
    d = glm::normalize(d);
    // Brute force: every triangle through a one-triangle world.
    float best = 50.0f;
    bool any = false;
    for (size_t t = 0; t < s.indices.size(); t += 3) {
      CollisionWorld one;
      one.Build(
          {s.positions[s.indices[t]], s.positions[s.indices[t + 1]], s.positions[s.indices[t + 2]]},
          {0, 1, 2});
      RayHit h;
      if (one.Raycast(o, d, best, &h)) {
        best = h.distance;
        any = true;
      }
    }
    RayHit h;
    const bool got = w.Raycast(o, d, 50.0f, &h);
    ASSERT_EQ(got, any) << i;
    if (got) {
      ++hits;
      EXPECT_NEAR(h.distance, best, 1e-4f) << i;
    }
  }
  EXPECT_GT(hits, 100);
}

TEST(CollisionPointDepth, InsideOutsideAndAtConvexEdges) {
  const CollisionWorld w = UnitBox();
  EXPECT_NEAR(w.PointDepth({0.0f, 0.95f, 0.0f}, 0.5f), 0.05f, 1e-5f);  // under the top face
  EXPECT_NEAR(w.PointDepth({0.7f, 0.0f, 0.8f}, 0.5f), 0.2f, 1e-5f);    // nearest the +Z face
  EXPECT_NEAR(w.PointDepth({0.0f, 0.0f, 0.0f}, 1.5f), 1.0f, 1e-5f);    // the centre
  EXPECT_EQ(w.PointDepth({0.0f, 0.0f, 0.0f}, 0.5f), 0.0f);             // no face within the search
  EXPECT_EQ(w.PointDepth({0.0f, 1.05f, 0.0f}, 0.5f), 0.0f);            // above the top face
  // Outside, diagonally off the edge y = 1, z = 1: behind neither face there.
  EXPECT_EQ(w.PointDepth({0.0f, 1.03f, 1.03f}, 0.5f), 0.0f);
  // Outside but behind the top face's plane, beside the +Z face: nearest is the +Z face.
  EXPECT_EQ(w.PointDepth({0.0f, 0.98f, 1.02f}, 0.5f), 0.0f);
  EXPECT_EQ(CollisionWorld().PointDepth({0.0f, 0.0f, 0.0f}, 0.5f), 0.0f);
}

TEST(Geometry, SegmentTriangleDistanceCases) {
  const glm::vec3 a(0, 0, 0), b(2, 0, 0), c(0, 0, 2);
  // Crossing the interior.
  auto r = geometry::ClosestSegmentTriangle({0.5f, -1, 0.5f}, {0.5f, 1, 0.5f}, a, b, c);
  EXPECT_NEAR(r.distance, 0.0f, 1e-6f);
  // Above the interior, parallel.
  r = geometry::ClosestSegmentTriangle({0.2f, 0.5f, 0.2f}, {0.6f, 0.5f, 0.6f}, a, b, c);
  EXPECT_NEAR(r.distance, 0.5f, 1e-6f);
  // Beside an edge, crossing over it: the edge x + z = 2 is at distance 1/sqrt(2) from (1.5,
  // 0, 1.5).
  r = geometry::ClosestSegmentTriangle({1.5f, -1, 1.5f}, {1.5f, 1, 1.5f}, a, b, c);
  EXPECT_NEAR(r.distance, std::sqrt(0.5f), 1e-5f);
  // Beyond a vertex.
  r = geometry::ClosestSegmentTriangle({-1, 0, -1}, {-1, 3, -1}, a, b, c);
  EXPECT_NEAR(r.distance, std::sqrt(2.0f), 1e-5f);
  EXPECT_NEAR(glm::length(r.on_triangle - a), 0.0f, 1e-6f);
}

// Against a reference that samples the segment densely and takes the exact point-triangle
// distance at each sample: the distance along the segment is 1-Lipschitz, so the sampled minimum
// is at most length / (2 * samples) above the true one. Random segments and triangles (fixed
// seed, so the test is deterministic) reach every branch: crossing, either endpoint nearest,
// parallel, and edge or vertex nearest.
TEST(Geometry, SegmentTriangleDistanceMatchesDenseSampling) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  auto point = [&] { return glm::vec3(u(rng), u(rng), u(rng)); };
  constexpr int kSamples = 2000;
  for (int trial = 0; trial < 2000; ++trial) {
    const glm::vec3 a = point(), b = point(), c = point();
    glm::vec3 p = point(), q = point();
    if (trial % 4 == 0) q = p + glm::vec3(0.0f, u(rng), 0.0f);  // upright, as a capsule stands
    const geometry::SegmentTriangleResult r = geometry::ClosestSegmentTriangle(p, q, a, b, c);
    float reference = std::numeric_limits<float>::infinity();
    for (int i = 0; i <= kSamples; ++i) {
      const glm::vec3 s = p + (q - p) * (static_cast<float>(i) / kSamples);
      reference = std::min(reference, glm::length(s - geometry::ClosestPointTriangle(s, a, b, c)));
    }
    const float sampling = glm::length(q - p) / (2.0f * kSamples);
    EXPECT_LE(r.distance, reference + 1e-4f) << trial;
    EXPECT_GE(r.distance, reference - sampling - 1e-4f) << trial;
    // The reported pair is at the reported distance.
    EXPECT_NEAR(glm::length(r.on_segment - r.on_triangle), r.distance, 1e-4f) << trial;
  }
}

// The culling in the capsule queries (bounding boxes, then planes the capsule stays clear of)
// drops no triangle the capsule touches: random upright capsules in a room of boxes, a ramp and
// a two-triangle floor, against every triangle by brute force. Fixed seed: deterministic.
TEST(CollisionCulling, OverlapAndSweepMissNoTriangleTheCapsuleTouches) {
  TriangleSoup s;
  s.Quad({-6, 0, -6}, {6, 0, -6}, {6, 0, 6}, {-6, 0, 6});
  s.Box({-2, 0, -2}, {-1, 1, -1});
  s.Box({1, 0, 0.5f}, {3, 0.3f, 2});
  s.Box({-5, 0, 3}, {-4.5f, 3, 5});
  s.Ramp(2.0f, 5.0f, -4.0f, 2.0f, 1.0f);
  const CollisionWorld w = s.Build();
  const size_t tris = s.indices.size() / 3;
  auto distance = [&](const glm::vec3& a, const glm::vec3& b, size_t t) {
    const glm::vec3& v0 = s.positions[s.indices[t * 3]];
    const glm::vec3& v1 = s.positions[s.indices[t * 3 + 1]];
    const glm::vec3& v2 = s.positions[s.indices[t * 3 + 2]];
    return geometry::ClosestSegmentTriangle(a, b, v0, v1, v2).distance;
  };
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> across(-5.5f, 5.5f), up(-0.1f, 2.0f), step(-0.6f, 0.6f);
  constexpr float kRadius = 0.3f, kHeight = 1.0f;
  constexpr int kMaxContacts = 64;
  int touching = 0, hits = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const glm::vec3 feet(across(rng), up(rng), across(rng));
    const Capsule c{feet + glm::vec3(0, kRadius, 0), feet + glm::vec3(0, kHeight - kRadius, 0),
                    kRadius};
    // Overlap: exactly the triangles nearer than the radius (away from the boundary, where
    // rounding may go either way).
    Contact contacts[kMaxContacts];
    const int n = w.OverlapCapsule(c, contacts, kMaxContacts);
    for (size_t t = 0; t < tris; ++t) {
      const float d = distance(c.a, c.b, t);
      if (std::abs(d - kRadius) < 1e-3f) continue;
      bool reported = false;
      for (int i = 0; i < n; ++i)
        reported = reported || contacts[i].triangle == t;
      EXPECT_EQ(reported, d < kRadius) << trial << " triangle " << t << " at " << d;
      touching += d < kRadius ? 1 : 0;
    }
    // Sweep: a move that comes clearly within the radius of some triangle (sampled densely
    // along the move) is reported, no later than there; one that stays clearly clear is not.
    const glm::vec3 delta(step(rng), step(rng) * 0.5f, step(rng));
    float first_touch = 2.0f, nearest = std::numeric_limits<float>::infinity();
    for (int k = 0; k <= 200; ++k) {
      const float f = static_cast<float>(k) / 200.0f;
      for (size_t t = 0; t < tris; ++t) {
        const float d = distance(c.a + delta * f, c.b + delta * f, t);
        nearest = std::min(nearest, d);
        if (d < kRadius - 1e-3f) first_touch = std::min(first_touch, f);
      }
    }
    SweepHit hit;
    const bool swept = w.SweepCapsule(c, delta, &hit);
    if (first_touch <= 1.0f) {
      EXPECT_TRUE(swept) << trial;
      if (swept) EXPECT_LE(hit.fraction, first_touch + 1e-3f) << trial;
      ++hits;
    } else if (nearest > kRadius + 1e-3f) {
      EXPECT_FALSE(swept) << trial;
    }
  }
  // The sample reaches both outcomes often.
  EXPECT_GT(touching, 300);
  EXPECT_GT(hits, 250);
}

// Movement asks a CollisionRegion instead of the world; every answer must be the world's own,
// bit for bit and in the same triangle order, whether the query stays inside the gathered box,
// reaches out of it, or the region overflowed.
TEST(CollisionRegion, AnswersExactlyAsTheWorldDoes) {
  TriangleSoup s;
  s.Quad({-6, 0, -6}, {6, 0, -6}, {6, 0, 6}, {-6, 0, 6});
  s.Box({-2, 0, -2}, {-1, 1, -1});
  s.Box({1, 0, 0.5f}, {3, 0.3f, 2});
  s.Ramp(2.0f, 5.0f, -4.0f, 2.0f, 1.0f);
  // A dense patch: a region over it holds more triangles than it keeps.
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      const float x = -5.0f + 0.1f * i, z = 3.0f + 0.1f * j;
      s.Quad({x, 0.01f, z}, {x + 0.1f, 0.01f, z}, {x + 0.1f, 0.01f, z + 0.1f},
             {x, 0.01f, z + 0.1f});
    }
  const CollisionWorld w = s.Build();
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> across(-5.5f, 5.5f), up(-0.1f, 1.5f), step(-0.8f, 0.8f),
      size(0.2f, 2.5f);
  constexpr float kRadius = 0.3f, kHeight = 1.0f;
  constexpr int kMaxContacts = 8;
  int gathered = 0, overflowed = 0, hits = 0, contacts_seen = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const glm::vec3 centre(across(rng), up(rng), across(rng));
    const glm::vec3 half(size(rng), size(rng), size(rng));
    const CollisionRegion region(w, centre - half, centre + half);
    (region.Gathered() ? gathered : overflowed) += 1;
    // Feet near the region's centre: some queries fit inside it, some reach out.
    const glm::vec3 feet = centre + glm::vec3(step(rng), step(rng) - kRadius, step(rng));
    const Capsule c{feet + glm::vec3(0, kRadius, 0), feet + glm::vec3(0, kHeight - kRadius, 0),
                    kRadius};
    const glm::vec3 delta(step(rng), step(rng) * 0.5f, step(rng));
    SweepHit a, b;
    const bool ha = w.SweepCapsule(c, delta, &a), hb = region.SweepCapsule(c, delta, &b);
    ASSERT_EQ(ha, hb) << trial;
    if (ha) {
      ++hits;
      EXPECT_EQ(a.fraction, b.fraction) << trial;
      EXPECT_EQ(a.point, b.point) << trial;
      EXPECT_EQ(a.normal, b.normal) << trial;
      EXPECT_EQ(a.triangle, b.triangle) << trial;
    }
    Contact ca[kMaxContacts], cb[kMaxContacts];
    const int na = w.OverlapCapsule(c, ca, kMaxContacts);
    ASSERT_EQ(na, region.OverlapCapsule(c, cb, kMaxContacts)) << trial;
    contacts_seen += na;
    for (int i = 0; i < na; ++i) {
      EXPECT_EQ(ca[i].triangle, cb[i].triangle) << trial;
      EXPECT_EQ(ca[i].depth, cb[i].depth) << trial;
      EXPECT_EQ(ca[i].normal, cb[i].normal) << trial;
      EXPECT_EQ(ca[i].point, cb[i].point) << trial;
    }
  }
  // The sample covers every path: gathered and overflowed regions, hits and contacts.
  EXPECT_GT(gathered, 1000);
  EXPECT_GT(overflowed, 20);
  EXPECT_GT(hits, 300);
  EXPECT_GT(contacts_seen, 300);
}

TEST(CollisionSweep, CapsuleHitsWallAtTheRightFraction) {
  TriangleSoup s;
  s.Box({-5, 0, 2}, {5, 3, 2.5f});  // wall face at z = 2
  const CollisionWorld w = s.Build();
  const Capsule cap{{0, 0.5f, 0}, {0, 1.5f, 0}, 0.5f};
  SweepHit hit;
  ASSERT_TRUE(w.SweepCapsule(cap, {0, 0, 4}, &hit));
  // Contact when the capsule surface reaches z = 2: centre at z = 1.5, fraction 1.5 / 4.
  EXPECT_NEAR(hit.fraction, 1.5f / 4.0f, 1e-3f);
  EXPECT_NEAR(hit.normal.z, -1.0f, 1e-3f);
  EXPECT_NEAR(hit.point.z, 2.0f, 1e-3f);
  // Too short to reach it.
  EXPECT_FALSE(w.SweepCapsule(cap, {0, 0, 1.4f}, &hit));
  // Moving away or parallel: no hit.
  EXPECT_FALSE(w.SweepCapsule(cap, {0, 0, -4}, &hit));
  EXPECT_FALSE(w.SweepCapsule(cap, {4, 0, 0}, &hit));
}

TEST(CollisionSweep, CapsuleHitsEdgeWithRoundedNormal) {
  TriangleSoup s;
  s.Box({-5, -1, 0}, {5, 0, 5});  // step edge along x at (y = 0, z = 0)
  const CollisionWorld w = s.Build();
  // Sphere-like capsule (a = b) moving down just beyond the edge: touches the edge.
  const float off = 0.3f;
  const Capsule cap{{0, 2, -off}, {0, 2, -off}, 0.5f};
  SweepHit hit;
  ASSERT_TRUE(w.SweepCapsule(cap, {0, -3, 0}, &hit));
  const float contact_y = std::sqrt(0.25f - off * off);  // centre height at contact
  EXPECT_NEAR(hit.fraction, (2.0f - contact_y) / 3.0f, 1e-3f);
  EXPECT_NEAR(hit.normal.z, -off / 0.5f, 1e-3f);
  EXPECT_NEAR(hit.normal.y, contact_y / 0.5f, 1e-3f);
}

TEST(CollisionSweep, StartingInsideReportsZeroAndTouchingSlidesFree) {
  TriangleSoup s;
  s.Box({-5, -1, -5}, {5, 0, 5});
  const CollisionWorld w = s.Build();
  SweepHit hit;
  // Overlapping by 0.1 m.
  ASSERT_TRUE(w.SweepCapsule({{0, 0.4f, 0}, {0, 1.0f, 0}, 0.5f}, {1, 0, 0}, &hit));
  EXPECT_EQ(hit.fraction, 0.0f);
  // Resting 1 mm above and sliding sideways or lifting: no hit; pushing down: immediate hit.
  const Capsule rest{{0, 0.501f, 0}, {0, 1.5f, 0}, 0.5f};
  EXPECT_FALSE(w.SweepCapsule(rest, {2, 0, 0}, &hit));
  EXPECT_FALSE(w.SweepCapsule(rest, {0, 1, 0}, &hit));
  ASSERT_TRUE(w.SweepCapsule(rest, {0, -1, 0}, &hit));
  EXPECT_NEAR(hit.fraction, 0.001f, 2e-4f);
  EXPECT_NEAR(hit.normal.y, 1.0f, 1e-3f);
}

TEST(CollisionSweep, FastSweepNeverPassesThroughAThinWall) {
  TriangleSoup s;
  s.Box({-5, 0, 0}, {5, 3, 0.01f});  // 1 cm wall
  const CollisionWorld w = s.Build();
  SweepHit hit;
  ASSERT_TRUE(w.SweepCapsule({{0, 0.5f, -1}, {0, 1.5f, -1}, 0.3f}, {0, 0, 100}, &hit));
  EXPECT_NEAR(hit.fraction * 100.0f, 0.7f, 1e-3f);
  // Sweep along the diagonal.
  ASSERT_TRUE(w.SweepCapsule({{-1, 0.5f, -1}, {-1, 1.5f, -1}, 0.3f}, {50, 0, 50}, &hit));
  EXPECT_LT(hit.fraction, 0.02f);
}

TEST(CollisionOverlap, ReportsDepthNormalAndPoint) {
  TriangleSoup s;
  s.Box({-5, -1, -5}, {5, 0, 5});  // floor top at 0
  s.Box({1, 0, -5}, {2, 3, 5});    // wall face at x = 1
  const CollisionWorld w = s.Build();
  Contact c[8];
  // Capsule bottom 0.1 m into the floor, 0.2 m into the wall.
  const Capsule cap{{0.7f, 0.4f, 0}, {0.7f, 1.5f, 0}, 0.5f};
  const int n = w.OverlapCapsule(cap, c, 8);
  ASSERT_GE(n, 2);
  bool floor = false, wall = false;
  for (int i = 0; i < n; ++i) {
    if (c[i].normal.y > 0.99f) {
      floor = true;
      EXPECT_NEAR(c[i].depth, 0.1f, 1e-4f);
      EXPECT_NEAR(c[i].point.y, 0.0f, 1e-5f);
    }
    if (c[i].normal.x < -0.99f) {
      wall = true;
      EXPECT_NEAR(c[i].depth, 0.2f, 1e-4f);
      EXPECT_NEAR(c[i].point.x, 1.0f, 1e-5f);
    }
  }
  EXPECT_TRUE(floor);
  EXPECT_TRUE(wall);
  // Free space: nothing.
  EXPECT_EQ(w.OverlapCapsule({{-2, 1, 0}, {-2, 2, 0}, 0.5f}, c, 8), 0);
  // Limit respected.
  EXPECT_EQ(w.OverlapCapsule(cap, c, 1), 1);
}

TEST(CollisionOverlap, SegmentThroughTrianglePushesOutAlongFrontNormal) {
  TriangleSoup s;
  s.Box({-5, -1, -5}, {5, 0, 5});
  const CollisionWorld w = s.Build();
  Contact c[8];
  // Segment from y = -0.3 to y = 1 crosses the top face.
  const int n = w.OverlapCapsule({{0, -0.3f, 0}, {0, 1, 0}, 0.3f}, c, 8);
  ASSERT_GE(n, 1);
  float deepest = 0.0f;
  glm::vec3 normal(0.0f);
  for (int i = 0; i < n; ++i)
    if (c[i].depth > deepest) {
      deepest = c[i].depth;
      normal = c[i].normal;
    }
  EXPECT_NEAR(normal.y, 1.0f, 1e-4f);
  EXPECT_NEAR(deepest, 0.6f, 1e-4f);
}

TEST(CollisionArena, RaysAgainstTheCommittedLevel) {
  Level level;
  std::string error;
  ASSERT_TRUE(LoadLevel(HOWL_SOURCE_DIR "/assets/levels/arena.gltf", &level, &error)) << error;
  CollisionWorld w;
  w.Build(level.positions, level.indices);
  EXPECT_EQ(w.TriangleCount(), level.indices.size() / 3);
  RayHit hit;
  ASSERT_TRUE(w.Raycast({3, 10, 3}, {0, -1, 0}, 100.0f, &hit));  // open ground
  EXPECT_NEAR(hit.point.y, 0.0f, 1e-4f);
  EXPECT_NEAR(hit.normal.y, 1.0f, 1e-4f);
  ASSERT_TRUE(w.Raycast({12, 10, 12}, {0, -1, 0}, 100.0f, &hit));  // platform A
  EXPECT_NEAR(hit.point.y, 1.2f, 1e-4f);
  ASSERT_TRUE(w.Raycast({0, 1, 0}, {1, 0, 0}, 100.0f, &hit));  // east wall inner face
  EXPECT_NEAR(hit.point.x, 19.5f, 1e-4f);
  // Nothing above the arena.
  EXPECT_FALSE(w.Raycast({0, 10, 0}, {0, 1, 0}, 100.0f, &hit));
}

}  // namespace
}  // namespace howl
