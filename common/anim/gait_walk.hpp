// Headless scripted walk: drives a character with the real movement code over a level along a
// scripted path (forward, strafe, back, stop, pause, turn, start again), animates it every frame
// and records what the gait tests measure. World space, metres, seconds.
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "common/anim/character.hpp"

namespace howl {

class CollisionWorld;

// One stretch of the script. Inputs are held for `duration_s`; yaw turns linearly from the
// previous segment's end to `yaw`. A paused segment advances nothing (dt = 0 frames).
struct WalkSegment {
  float duration_s = 1.0f;
  float forward = 0.0f;  // [-1, 1], movement input along the facing
  float right = 0.0f;    // [-1, 1], movement input to the right of the facing
  float yaw = 0.0f;      // radians about +Y at the segment's end, 0 faces +Z
  bool paused = false;
};

struct WalkFrame {
  int frame = 0;
  float time_s = 0.0f;
  float dt = 0.0f;
  glm::vec3 root{0.0f};         // feet of the capsule, world metres
  float ground_y = 0.0f;        // ground under the root, world metres
  float pelvis_y = 0.0f;        // pelvis joint, world metres
  float roll_error_rad = 0.0f;  // MaxRollError of the pose
  float aim_error_rad = 0.0f;
  bool finite = true;              // every joint matrix finite
  std::vector<glm::vec3> feet;     // solved foot joint positions, world metres, per leg
  std::vector<char> contact;       // 1 while the leg is planted
  std::vector<float> penetration;  // metres the sole is below the ground under it (>= 0)
};

struct ScriptedWalk {
  glm::vec3 start{0.0f};  // world metres, feet
  float start_yaw = 0.0f;
  std::vector<WalkSegment> segments;  // repeated until `frames` frames have run
  int frames = 10000;
  float dt = 1.0f / 60.0f;  // seconds per (unpaused) frame
};

// The arena walk: up the stairs onto platform A, stop, pause, strafe off its 1.2 m ledge,
// back, turn on the spot, run to the gentle ramp, up onto platform B, down backwards, diagonal
// zig-zag and home. Starts at (12, 0, 1) facing +Z (see assets/generators/arena.cpp).
ScriptedWalk ArenaWalkScript();

// Runs `walk` with `rig` over `world`. Writes one row per frame to `csv_path` when it is not
// empty. Returns false with *error naming the file when it cannot be written.
bool RunScriptedWalk(const CharacterRig& rig, const CollisionWorld& world, const ScriptedWalk& walk,
                     const std::string& csv_path, std::vector<WalkFrame>* frames,
                     std::string* error);

}  // namespace howl
