// Player movement: one function used by the server's simulation and by client-side prediction
// (like Quake 3's Pmove). Deterministic: the same state, input and world give bit-identical
// results, so a client replaying its unacknowledged inputs reproduces the server exactly.
#pragma once

#include <glm/vec3.hpp>

namespace howl {

class CollisionWorld;

struct MoveParams {
  float tick_dt = 1.0f / 60.0f;  // seconds per simulation tick
  float max_speed = 5.0f;        // m/s on the ground
  float ground_accel = 40.0f;    // m/s^2 toward the wished velocity
  float air_accel = 8.0f;        // m/s^2 while airborne
  float gravity = 20.0f;         // m/s^2, along -Y
  float max_fall_speed = 30.0f;  // m/s terminal velocity
  float step_height = 0.35f;     // tallest step climbed without jumping, metres
  float max_slope_deg = 45.0f;   // steeper ground is a wall
  float snap_distance = 0.4f;    // ground snapping reach when walking down, metres
  float radius = 0.3f;           // capsule radius, metres
  float height = 1.7f;           // capsule total height, metres
};

// What a player asks for in one tick. Axes are relative to `yaw`.
struct MoveInput {
  float forward = 0.0f;  // [-1, 1], +1 walks toward yaw's facing
  float right = 0.0f;    // [-1, 1], +1 strafes right
  float yaw = 0.0f;      // radians about +Y; 0 faces +Z, +pi/2 faces +X
};

struct MoveState {
  glm::vec3 position{0.0f};  // bottom of the capsule (the feet), world metres
  glm::vec3 velocity{0.0f};  // m/s
  glm::vec3 ground_normal{0.0f, 1.0f, 0.0f};
  bool grounded = false;
};

// Advances `state` by one tick of params.tick_dt. Inputs outside [-1, 1] are clamped and a
// wish vector longer than 1 is normalised, so no input moves faster than max_speed.
void SimulateMove(const CollisionWorld& world, const MoveParams& params, const MoveInput& input,
                  MoveState* state);

// The forward direction for a yaw (unit, horizontal): (sin yaw, 0, cos yaw).
glm::vec3 YawForward(float yaw);
// The right-hand direction for a yaw: forward x up = (-cos yaw, 0, sin yaw). MoveInput::right
// strafes along it.
inline glm::vec3 YawRight(float yaw) {
  const glm::vec3 f = YawForward(yaw);
  return glm::vec3(-f.z, 0.0f, f.x);
}

}  // namespace howl
