#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/sim/hitscan.hpp"
#include "common/world/collision.hpp"

namespace howl {
namespace {

// A wall: the quad x in [-5, 5], y in [0, 5] at z = 10, facing -Z.
CollisionWorld WallWorld() {
  CollisionWorld w;
  std::vector<glm::vec3> p = {{-5, 0, 10}, {5, 0, 10}, {5, 5, 10}, {-5, 5, 10}};
  std::vector<uint32_t> i = {0, 2, 1, 0, 3, 2};
  w.Build(p, i);
  return w;
}

TEST(Hitscan, RaySphereAndCapsule) {
  float t = 0;
  EXPECT_TRUE(RaySphere({0, 0, 0}, {0, 0, 1}, {0, 0, 5}, 1.0f, &t));
  EXPECT_NEAR(t, 4.0f, 1e-5f);
  EXPECT_FALSE(RaySphere({0, 0, 0}, {0, 0, 1}, {0, 2, 5}, 1.0f, &t));
  EXPECT_FALSE(RaySphere({0, 0, 0}, {0, 0, 1}, {0, 0, -5}, 1.0f, &t));  // behind
  EXPECT_TRUE(RayCapsule({0, 1, 0}, {0, 0, 1}, {0, 0.3f, 5}, {0, 1.4f, 5}, 0.3f, &t));
  EXPECT_NEAR(t, 4.7f, 1e-4f);
  EXPECT_TRUE(RayCapsule({0, 0, 0}, {0, 1, 0}, {0, 3, 0}, {0, 5, 0}, 0.5f, &t));  // end cap
  EXPECT_NEAR(t, 2.5f, 1e-4f);
  EXPECT_FALSE(RayCapsule({2, 1, 0}, {0, 0, 1}, {0, 0.3f, 5}, {0, 1.4f, 5}, 0.3f, &t));
}

TEST(Hitscan, FirstHitWins) {
  const CollisionWorld world = WallWorld();
  const MoveParams move;
  const std::vector<ShotTarget> targets = {{{0, 1, 12}, 0.4f}, {{0, 1, 6}, 0.4f}};
  const std::vector<ShotPlayer> players = {{7, {0, 0, 8}}};
  ShotResult r;
  ASSERT_TRUE(ResolveShot(world, move, {0, 1, 0}, {0, 1, 20}, targets, players, &r));
  EXPECT_EQ(r.hit, HitKind::kTarget);
  EXPECT_EQ(r.index, 1);
  EXPECT_NEAR(r.distance, 5.6f, 1e-4f);

  // Without the near target, the player in front of the wall is hit.
  ASSERT_TRUE(ResolveShot(world, move, {0, 1, 0}, {0, 1, 20},
                          std::span<const ShotTarget>(targets.data(), 1), players, &r));
  EXPECT_EQ(r.hit, HitKind::kPlayer);
  EXPECT_EQ(r.index, 7);

  // Nothing but the wall; the target behind it is not hit.
  ASSERT_TRUE(ResolveShot(world, move, {0, 1, 0}, {0, 1, 20},
                          std::span<const ShotTarget>(targets.data(), 1), {}, &r));
  EXPECT_EQ(r.hit, HitKind::kLevel);
  EXPECT_NEAR(r.end.z, 10.0f, 1e-4f);
}

TEST(Hitscan, RangeAndDegenerateAim) {
  const CollisionWorld world = WallWorld();
  const MoveParams move;
  ShotResult r;
  ASSERT_TRUE(ResolveShot(world, move, {0, 1, 0}, {0, 1, -1}, {}, {}, &r));  // away from wall
  EXPECT_EQ(r.hit, HitKind::kNothing);
  EXPECT_NEAR(r.distance, kShotRange, 1e-3f);
  EXPECT_FALSE(ResolveShot(world, move, {0, 1, 0}, {0, 1, 0}, {}, {}, &r));
  EXPECT_FALSE(ResolveShot(world, move, {0, 1, 0}, {NAN, 1, 0}, {}, {}, &r));
}

TEST(Hitscan, MuzzleIsAtTheRightHand) {
  // Facing +Z, the right hand is toward -X.
  const glm::vec3 m = MuzzlePosition({0, 0, 0}, 0.0f);
  EXPECT_NEAR(m.x, -kMuzzleOffset.x, 1e-5f);
  EXPECT_NEAR(m.y, kMuzzleOffset.y, 1e-5f);
  EXPECT_NEAR(m.z, kMuzzleOffset.z, 1e-5f);
}

}  // namespace
}  // namespace howl
