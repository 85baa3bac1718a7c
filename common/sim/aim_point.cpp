#include "common/sim/aim_point.hpp"

#include <algorithm>

#include <glm/geometric.hpp>

#include "common/sim/gun_pose.hpp"
#include "common/world/collision.hpp"

namespace howl {

namespace {

// Distance along the unit `dir` from `origin` to the ray's closest approach to segment a-b.
float ClosestApproach(const glm::vec3& origin, const glm::vec3& dir, const glm::vec3& a,
                      const glm::vec3& b) {
  const glm::vec3 axis = b - a;
  const glm::vec3 w = origin - a;
  const float aa = glm::dot(axis, axis);
  const float ad = glm::dot(axis, dir);
  const float denom = aa - ad * ad;  // |axis|^2 sin^2 of the angle between them
  float s = 0.0f;                    // along the segment, 0..1
  if (aa > 1e-12f) {
    s = denom > 1e-9f ? (glm::dot(axis, w) - ad * glm::dot(dir, w)) / denom
                      : glm::dot(axis, w) / aa;
    s = std::clamp(s, 0.0f, 1.0f);
  }
  return glm::dot(a + axis * s - origin, dir);
}

}  // namespace

glm::vec3 AimPointOnRay(const CollisionWorld& world, const MoveParams& move,
                        const glm::vec3& origin, const glm::vec3& dir,
                        std::span<const ShotTarget> targets, std::span<const ShotPlayer> players) {
  ShotResult first;
  if (!ResolveShot(world, move, origin, origin + dir, targets, players, &first)) {
    return origin + dir * kShotRange;
  }
  float deepest = first.distance;
  if (first.hit == HitKind::kTarget) {
    deepest = glm::dot(targets[first.index].centre - origin, dir);
  } else if (first.hit == HitKind::kPlayer) {
    for (const ShotPlayer& p : players) {
      if (p.id != first.index) continue;
      deepest = ClosestApproach(origin, dir, p.feet + glm::vec3(0.0f, move.radius, 0.0f),
                                p.feet + glm::vec3(0.0f, move.height - move.radius, 0.0f));
    }
  }
  deepest = std::max(deepest, first.distance);
  if (deepest > first.distance) {
    // A target sunk into a wall: stay on this side of the wall.
    RayHit wall;
    if (world.Raycast(origin, dir, deepest, &wall)) {
      deepest = std::max(first.distance, (first.distance + wall.distance) * 0.5f);
    }
  }
  return origin + dir * deepest;
}

bool GunLineBlocked(const CollisionWorld& world, const MoveParams& move, const glm::vec3& eye,
                    const glm::vec3& dir, const GunPose& gun, const glm::vec3& aim_point,
                    std::span<const ShotTarget> targets, std::span<const ShotPlayer> players,
                    glm::vec3* stop) {
  ShotResult covered, shot;
  if (!ResolveShot(world, move, eye, eye + dir, targets, players, &covered)) return false;
  if (!ResolveShot(world, move, gun, targets, players, &shot)) return false;
  *stop = shot.end;
  if (covered.hit == HitKind::kTarget || covered.hit == HitKind::kPlayer) {
    return shot.hit != covered.hit || shot.index != covered.index;
  }
  // The level or nothing under the crosshair: anything nearer than the aim point takes the shot
  // (5 cm short of it: the same wall met a little off the eye's point is no block).
  constexpr float kSlack_m = 0.05f;
  return shot.hit != HitKind::kNothing &&
         shot.distance < glm::length(aim_point - gun.muzzle) - kSlack_m;
}

}  // namespace howl
