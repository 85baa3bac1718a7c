// Hit-scan shots: a ray from the player's muzzle toward the aim point; the first hit among the
// level, the targets and other players' capsules wins. Used by the server to resolve shots and by
// clients to predict what their own shots hit.
#pragma once

#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "common/net/protocol.hpp"
#include "common/sim/gun_pose.hpp"
#include "common/sim/movement.hpp"

namespace howl {

class CollisionWorld;

constexpr float kShotRange = 100.0f;    // metres
constexpr float kFireCooldown = 0.25f;  // seconds between shots, enforced by the server
struct ShotTarget {
  glm::vec3 centre{0.0f};
  float radius = 0.0f;
};

struct ShotPlayer {
  uint8_t id = 0;
  glm::vec3 feet{0.0f};
};

struct ShotResult {
  HitKind hit = HitKind::kNothing;
  uint8_t index = 0;      // target index or player id
  glm::vec3 end{0.0f};    // where the beam stops, world metres
  float distance = 0.0f;  // metres from the muzzle
};

// Resolves a shot from `origin` toward `aim_point`. `players` excludes the shooter. Returns false
// if the direction is undefined (aim point on the origin, or not finite).
bool ResolveShot(const CollisionWorld& world, const MoveParams& move, const glm::vec3& origin,
                 const glm::vec3& aim_point, std::span<const ShotTarget> targets,
                 std::span<const ShotPlayer> players, ShotResult* result);

// The shot of a gun: from its muzzle along its barrel, kShotRange long.
bool ResolveShot(const CollisionWorld& world, const MoveParams& move, const GunPose& gun,
                 std::span<const ShotTarget> targets, std::span<const ShotPlayer> players,
                 ShotResult* result);

// Ray against sphere / capsule; distance along the unit `dir` to the first intersection.
bool RaySphere(const glm::vec3& origin, const glm::vec3& dir, const glm::vec3& centre, float radius,
               float* t);
bool RayCapsule(const glm::vec3& origin, const glm::vec3& dir, const glm::vec3& a,
                const glm::vec3& b, float radius, float* t);

}  // namespace howl
