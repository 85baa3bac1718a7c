#include "common/sim/hitscan.hpp"

#include <cmath>

#include <glm/geometric.hpp>

#include "common/world/collision.hpp"

namespace howl {

bool RaySphere(const glm::vec3& origin, const glm::vec3& dir, const glm::vec3& centre, float radius,
               float* t) {
  const glm::vec3 m = origin - centre;
  const float b = glm::dot(m, dir);
  const float c = glm::dot(m, m) - radius * radius;
  if (c > 0.0f && b > 0.0f) return false;
  const float disc = b * b - c;
  if (disc < 0.0f) return false;
  *t = std::fmax(0.0f, -b - std::sqrt(disc));
  return true;
}

bool RayCapsule(const glm::vec3& origin, const glm::vec3& dir, const glm::vec3& a,
                const glm::vec3& b, float radius, float* t) {
  // Infinite cylinder around the axis, clipped to the segment, plus the two end spheres.
  const glm::vec3 axis = b - a;
  const float axis_len2 = glm::dot(axis, axis);
  float best = INFINITY;
  if (axis_len2 > 1e-12f) {
    const glm::vec3 ao = origin - a;
    const float d_axis = glm::dot(dir, axis) / axis_len2;
    const float o_axis = glm::dot(ao, axis) / axis_len2;
    const glm::vec3 d_perp = dir - axis * d_axis;
    const glm::vec3 o_perp = ao - axis * o_axis;
    const float qa = glm::dot(d_perp, d_perp);
    const float qb = 2.0f * glm::dot(d_perp, o_perp);
    const float qc = glm::dot(o_perp, o_perp) - radius * radius;
    if (qa > 1e-12f) {
      const float disc = qb * qb - 4.0f * qa * qc;
      if (disc >= 0.0f) {
        const float s = (-qb - std::sqrt(disc)) / (2.0f * qa);
        const float along = o_axis + s * d_axis;
        if (s >= 0.0f && along >= 0.0f && along <= 1.0f) best = s;
      }
    }
  }
  float ts = 0.0f;
  if (RaySphere(origin, dir, a, radius, &ts)) best = std::fmin(best, ts);
  if (RaySphere(origin, dir, b, radius, &ts)) best = std::fmin(best, ts);
  if (!std::isfinite(best)) return false;
  *t = best;
  return true;
}

bool ResolveShot(const CollisionWorld& world, const MoveParams& move, const glm::vec3& origin,
                 const glm::vec3& aim_point, std::span<const ShotTarget> targets,
                 std::span<const ShotPlayer> players, ShotResult* result) {
  const glm::vec3 delta = aim_point - origin;
  const float len = glm::length(delta);
  if (!std::isfinite(len) || len < 1e-3f) return false;
  const glm::vec3 dir = delta / len;

  ShotResult best;
  best.distance = kShotRange;
  RayHit hit;
  if (world.Raycast(origin, dir, kShotRange, &hit)) {
    best.hit = HitKind::kLevel;
    best.distance = hit.distance;
  }
  for (size_t i = 0; i < targets.size(); ++i) {
    float t = 0.0f;
    if (RaySphere(origin, dir, targets[i].centre, targets[i].radius, &t) && t < best.distance) {
      best.hit = HitKind::kTarget;
      best.index = static_cast<uint8_t>(i);
      best.distance = t;
    }
  }
  for (const ShotPlayer& p : players) {
    const glm::vec3 a = p.feet + glm::vec3(0.0f, move.radius, 0.0f);
    const glm::vec3 b = p.feet + glm::vec3(0.0f, move.height - move.radius, 0.0f);
    float t = 0.0f;
    if (RayCapsule(origin, dir, a, b, move.radius, &t) && t < best.distance) {
      best.hit = HitKind::kPlayer;
      best.index = p.id;
      best.distance = t;
    }
  }
  best.end = origin + dir * best.distance;
  *result = best;
  return true;
}

bool ResolveShot(const CollisionWorld& world, const MoveParams& move, const GunPose& gun,
                 std::span<const ShotTarget> targets, std::span<const ShotPlayer> players,
                 ShotResult* result) {
  return ResolveShot(world, move, gun.muzzle, gun.muzzle + gun.forward * kShotRange, targets,
                     players, result);
}

}  // namespace howl
