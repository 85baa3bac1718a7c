#include <gtest/gtest.h>

#include <glm/geometric.hpp>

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

TEST(GunPose, PointsFromThePivotAtTheAimPointWithinTheMountsLimits) {
  const GunMount& mount = kPlayerGunMount;
  const glm::vec3 feet(2.0f, 0.5f, -1.0f);
  const float yaw = 0.7f;
  // Ahead, up and to the right: the barrel lies on the pivot-to-aim line, so a shot along it
  // passes through the aim point.
  const glm::vec3 pivot = feet + YawRight(yaw) * mount.pivot.x + glm::vec3(0, mount.pivot.y, 0) +
                          YawForward(yaw) * mount.pivot.z;
  const glm::vec3 aim = pivot + YawForward(yaw) * 8.0f + YawRight(yaw) * 2.0f + glm::vec3(0, 3, 0);
  const GunPose g = ComputeGunPose(feet, yaw, aim);
  EXPECT_LT(glm::length(g.pivot - pivot), 1e-5f);
  EXPECT_LT(glm::length(g.forward - glm::normalize(aim - pivot)), 1e-5f);
  EXPECT_LT(glm::length(g.muzzle - (pivot + g.forward * mount.reach)), 1e-5f);
  EXPECT_NEAR(glm::dot(g.up, g.forward), 0.0f, 1e-5f);
  EXPECT_GT(g.up.y, 0.0f);
  EXPECT_NEAR(glm::dot(glm::cross(g.forward, g.up), glm::vec3(0, 1, 0)), 0.0f, 1e-5f);
  // Straight up and straight behind are clamped to the limits.
  const GunPose high = ComputeGunPose(feet, yaw, pivot + glm::vec3(0, 50, 0));
  EXPECT_NEAR(std::asin(high.forward.y), mount.max_pitch, 1e-4f);
  const GunPose back = ComputeGunPose(feet, yaw, pivot - YawForward(yaw) * 5.0f + YawRight(yaw));
  EXPECT_NEAR(std::acos(glm::dot(back.forward, YawForward(yaw))), mount.max_yaw, 1e-4f);
  // Undefined aim: straight ahead.
  const GunPose none = ComputeGunPose(feet, yaw, glm::vec3(NAN, 0, 0));
  EXPECT_LT(glm::length(none.forward - YawForward(yaw)), 1e-5f);
}

}  // namespace
}  // namespace howl
