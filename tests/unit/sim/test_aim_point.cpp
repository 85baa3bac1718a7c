// The crosshair's aim point and the body's facing: a shot from the gun, beside and below the
// eye, toward the aim point hits what the eye's ray covers.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <vector>

#include "common/sim/aim_point.hpp"
#include "common/sim/gun_pose.hpp"
#include "common/sim/hitscan.hpp"
#include "common/world/collision.hpp"

namespace howl {
namespace {

// Ground (y = 0, x and z in [-20, 20], facing up) and a wall: x in [-20, 20], y in [0, 8] at
// z = 20, facing -Z.
CollisionWorld WallWorld() {
  CollisionWorld w;
  std::vector<glm::vec3> p = {{-20, 0, 20},  {20, 0, 20},  {20, 8, 20}, {-20, 8, 20},
                              {-20, 0, -20}, {20, 0, -20}, {20, 0, 20}, {-20, 0, 20}};
  std::vector<uint32_t> i = {0, 2, 1, 0, 3, 2, 4, 6, 5, 4, 7, 6};
  w.Build(p, i);
  return w;
}

// An over-the-shoulder eye: 0.6 m right of and 6 m behind a player at the origin facing +Z,
// 3 m up.
constexpr glm::vec3 kEye{-0.6f, 3.0f, -6.0f};

// The shot the server resolves for a player at the origin facing `yaw` who aims at `aim`.
ShotResult Shoot(const CollisionWorld& world, float yaw, const glm::vec3& aim,
                 const std::vector<ShotTarget>& targets, const std::vector<ShotPlayer>& players) {
  const GunPose gun = ComputeGunPose({0, 0, 0}, yaw, aim);
  ShotResult r;
  EXPECT_TRUE(ResolveShot(world, MoveParams{}, gun, targets, players, &r));
  return r;
}

TEST(AimPoint, EveryPointOfATargetUnderTheCrosshairIsHitFromTheGun) {
  const CollisionWorld world = WallWorld();
  const MoveParams move;
  int rays = 0;
  // Targets 3 to 19 m ahead, left and right, high and low; rays through points across each
  // disc as the eye sees it, out to 90% of its radius.
  for (float z : {3.0f, 8.0f, 14.0f, 19.0f}) {
    for (float x : {-4.0f, 0.0f, 3.0f}) {
      for (float y : {0.8f, 1.5f, 2.6f}) {
        const std::vector<ShotTarget> targets = {{{x, y, z}, 0.4f}};
        const glm::vec3 to_centre = glm::normalize(targets[0].centre - kEye);
        const glm::vec3 side = glm::normalize(glm::cross(to_centre, glm::vec3(0, 1, 0)));
        const glm::vec3 up = glm::cross(side, to_centre);
        for (int k = 0; k < 8; ++k) {
          const float a = static_cast<float>(k) * 0.785398f;
          const glm::vec3 through =
              targets[0].centre + (side * std::cos(a) + up * std::sin(a)) * (0.4f * 0.9f);
          const glm::vec3 dir = glm::normalize(through - kEye);
          const glm::vec3 aim = AimPointOnRay(world, move, kEye, dir, targets, {});
          const float yaw = FacingForAim({0, 0, 0}, 0.0f, aim);
          const ShotResult r = Shoot(world, yaw, aim, targets, {});
          EXPECT_EQ(r.hit, HitKind::kTarget)
              << "target at " << x << " " << y << " " << z << ", ray " << k;
          ++rays;
        }
      }
    }
  }
  EXPECT_EQ(rays, 4 * 3 * 3 * 8);
}

TEST(AimPoint, TheWallBehindATargetIsNotTheAim) {
  // As the level-only aim point did: the ray's wall point behind a near target sends the shot
  // from the gun past it.
  const CollisionWorld world = WallWorld();
  const std::vector<ShotTarget> targets = {{{1.5f, 1.5f, 4.0f}, 0.4f}};
  const glm::vec3 dir = glm::normalize(targets[0].centre + glm::vec3(0.3f, 0, 0) - kEye);
  RayHit wall;
  ASSERT_TRUE(world.Raycast(kEye, dir, 100.0f, &wall));
  EXPECT_NE(Shoot(world, 0.0f, wall.point, targets, {}).hit, HitKind::kTarget);
  const glm::vec3 aim = AimPointOnRay(world, MoveParams{}, kEye, dir, targets, {});
  EXPECT_EQ(Shoot(world, 0.0f, aim, targets, {}).hit, HitKind::kTarget);
}

TEST(AimPoint, AnotherPlayerUnderTheCrosshairIsHit) {
  const CollisionWorld world = WallWorld();
  const MoveParams move;
  const std::vector<ShotPlayer> players = {{3, {2.0f, 0.0f, 7.0f}}};
  for (float h : {0.3f, 0.9f, 1.5f}) {
    const glm::vec3 dir = glm::normalize(glm::vec3(2.0f, h, 7.0f) - kEye);
    const glm::vec3 aim = AimPointOnRay(world, move, kEye, dir, {}, players);
    const ShotResult r = Shoot(world, FacingForAim({0, 0, 0}, 0.0f, aim), aim, {}, players);
    EXPECT_EQ(r.hit, HitKind::kPlayer) << "at height " << h;
    EXPECT_EQ(r.index, 3);
  }
}

TEST(AimPoint, NothingHitIsFarAlongTheRay) {
  const CollisionWorld world = WallWorld();
  const glm::vec3 aim = AimPointOnRay(world, MoveParams{}, kEye, {0, 1, 0}, {}, {});
  EXPECT_NEAR(glm::distance(aim, kEye), kShotRange, 1e-3f);
}

// The HUD's blocked-shot warning: the crosshair on a far target, a hit target (still there,
// lit) or another player between the gun and it takes the shot, and the warning must say so;
// with the line clear, or the crosshair on the wall with nothing in front, it must not.
TEST(GunLineBlocked, WarnsOfATargetOrPlayerInTheWayAndOfNothingElse) {
  const CollisionWorld world = WallWorld();
  const MoveParams move;
  const ShotTarget far{{0.6f, 1.6f, 16.0f}, 0.4f};
  const glm::vec3 dir = glm::normalize(far.centre - kEye);
  auto blocked = [&](const std::vector<ShotTarget>& targets, const std::vector<ShotPlayer>& players,
                     const glm::vec3& ray, glm::vec3* stop) {
    const glm::vec3 aim = AimPointOnRay(world, move, kEye, ray, targets, players);
    const GunPose gun = ComputeGunPose({0, 0, 0}, FacingForAim({0, 0, 0}, 0.0f, aim), aim);
    return GunLineBlocked(world, move, kEye, ray, gun, aim, targets, players, stop);
  };
  glm::vec3 stop;
  EXPECT_FALSE(blocked({far}, {}, dir, &stop)) << "a clear line";
  // Another target on the gun's line, beside and below the eye's: just off the gun's side of
  // the line from the muzzle to the far target, 3 m out.
  const GunPose gun = ComputeGunPose({0, 0, 0}, 0.0f, far.centre);
  const glm::vec3 near_centre = gun.muzzle + glm::normalize(far.centre - gun.muzzle) * 3.0f;
  const ShotTarget near{near_centre, 0.4f};
  ShotResult eye_hit;
  ASSERT_TRUE(ResolveShot(world, move, kEye, kEye + dir, std::vector<ShotTarget>{far, near},
                          std::vector<ShotPlayer>{}, &eye_hit));
  ASSERT_EQ(eye_hit.index, 0)
      << "the eye's ray passes the near target by: the crosshair is on the far one";
  EXPECT_TRUE(blocked({far, near}, {}, dir, &stop)) << "a target in the way";
  EXPECT_LT(glm::length(stop - near_centre), 0.45f) << "the warning marks where the shot stops";
  // A player standing there instead.
  const ShotPlayer in_way{7, near_centre - glm::vec3(0.0f, 1.0f, 0.0f)};
  EXPECT_TRUE(blocked({far}, {in_way}, dir, &stop)) << "a player in the way";
  // The crosshair on the wall behind, nothing in front: clear.
  const glm::vec3 at_wall = glm::normalize(glm::vec3(-3.0f, 2.0f, 20.0f) - kEye);
  EXPECT_FALSE(blocked({far}, {}, at_wall, &stop));
}

TEST(FacingForAim, TurnsOnlyWhenTheGunCannotReach) {
  // Ahead, within the mount's turn: the camera's facing stays.
  EXPECT_FLOAT_EQ(FacingForAim({0, 0, 0}, 0.0f, {2, 1, 10}), 0.0f);
  // Square to the right (-X at yaw 0 is the right): turned until the aim is 15 degrees inside
  // the mount's 60.
  const float yaw = FacingForAim({0, 0, 0}, 0.0f, {-10, 1, 0});
  const float off = std::remainder(std::atan2(-10.0f, 0.0f) - yaw, 6.2831853f);
  EXPECT_NEAR(std::abs(off), kPlayerGunMount.max_yaw - 0.2617994f, 1e-4f);
  // Behind: the gun reaches it after the turn.
  const glm::vec3 behind{0.5f, 1.3f, -8.0f};
  const GunPose gun = ComputeGunPose({0, 0, 0}, FacingForAim({0, 0, 0}, 0.0f, behind), behind);
  EXPECT_GT(glm::dot(gun.forward, glm::normalize(behind - gun.pivot)), 0.999f);
}

}  // namespace
}  // namespace howl
