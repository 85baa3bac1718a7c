// The gun as a function of a player's replicated state (feet, yaw, aim point). The server fires
// from it and every client computes it the same way: the animated gun is placed there first and
// the arms are solved onto it, so the laser each player sees starts where the server's ray does.
#pragma once

#include <glm/vec3.hpp>

namespace howl {

// Where a character holds its gun, relative to its feet in its yaw frame (x right, y up,
// z forward), metres and radians.
struct GunMount {
  glm::vec3 pivot{0.0f, 1.30f, 0.10f};  // the point the gun turns about: chest height, centred
  float reach = 0.72f;                  // metres from the pivot to the muzzle along the barrel
  float max_pitch = 1.2217305f;         // 70 degrees up or down
  float max_yaw = 1.0471976f;           // 60 degrees left or right of the body's facing
};

// The player character's mount (the wolf's two-handed hold in front of its chest).
inline constexpr GunMount kPlayerGunMount{};

struct GunPose {
  glm::vec3 pivot{0.0f};                // world metres
  glm::vec3 muzzle{0.0f};               // world metres: where the shot starts
  glm::vec3 forward{0.0f, 0.0f, 1.0f};  // unit, world: the barrel, which is the shot's direction
  glm::vec3 up{0.0f, 1.0f, 0.0f};       // unit, world: the gun's top, perpendicular to forward
};

// The barrel points from the pivot at the aim point, its pitch and its yaw off the facing
// clamped to the mount's limits, the gun upright (up in the vertical plane of the barrel). An
// aim point on the pivot, or not finite, points the gun straight ahead.
GunPose ComputeGunPose(const glm::vec3& feet, float yaw, const glm::vec3& aim_point,
                       const GunMount& mount = kPlayerGunMount);

// The body's facing (radians about +Y) that lets the gun reach `aim_point`: `yaw` while the aim
// lies within the mount's turn of it, else turned toward the aim just far enough that it lies
// `margin` radians inside the mount's turn, so a target beside the player is still hit.
float FacingForAim(const glm::vec3& feet, float yaw, const glm::vec3& aim_point,
                   const GunMount& mount = kPlayerGunMount, float margin = 0.2617994f);

}  // namespace howl
