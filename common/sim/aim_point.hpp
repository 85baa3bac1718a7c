// The aim point under the crosshair: where a ray from the eye through the cursor points the gun.
// The gun sits beside and below the eye, so aiming at the wall behind a target would send the
// shot past it; the aim point is in the first thing the ray meets as it is drawn.
#pragma once

#include <span>

#include <glm/vec3.hpp>

#include "common/sim/hitscan.hpp"

namespace howl {

class CollisionWorld;

// The first of the level, `targets` and `players` (where they are drawn, the viewer excluded)
// that the ray from `origin` along the unit `dir` meets within kShotRange, as ResolveShot finds
// it. For a target or a player the point is the ray's deepest point inside it (nearest the
// sphere's centre, or the capsule's axis), so a shot from the gun toward it enters it even from
// the gun's offset; a wall behind a target cuts it short. Nothing hit: kShotRange along the
// ray. World metres.
glm::vec3 AimPointOnRay(const CollisionWorld& world, const MoveParams& move,
                        const glm::vec3& origin, const glm::vec3& dir,
                        std::span<const ShotTarget> targets, std::span<const ShotPlayer> players);

struct GunPose;

// Whether the shot of `gun` (aimed at `aim_point`) lands on something other than what the ray
// from `eye` along the unit `dir` covers (the crosshair): another target or player in its way,
// the level in front of the aim point, or, the gun turned as far as it goes, off the thing
// covered. `*stop` is where the shot does stop, world metres. The HUD warns with it, so a click
// whose crosshair is clear scores what the crosshair covers.
bool GunLineBlocked(const CollisionWorld& world, const MoveParams& move, const glm::vec3& eye,
                    const glm::vec3& dir, const GunPose& gun, const glm::vec3& aim_point,
                    std::span<const ShotTarget> targets, std::span<const ShotPlayer> players,
                    glm::vec3* stop);

}  // namespace howl
