// Headless scripted walk: drives a character with the real movement code over a level along a
// scripted path (forward, strafe, back, stop, pause, turn, start again), animates it every frame
// and records what the rig metrics measure. World space, metres, seconds.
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

// One leg in one frame.
struct WalkLegFrame {
  bool planted = false;  // the gait holds the foot in stance
  // Solved chain joint positions, world metres, root (hip) first, foot joint last.
  std::vector<glm::vec3> joints;
  // The foot joint's up: its rotation from rest (character space) applied to character +Y, then
  // turned into the world by CharacterToWorld. Unit, world.
  glm::vec3 foot_up{0.0f, 1.0f, 0.0f};
};

struct WalkFrame {
  int frame = 0;
  float time_s = 0.0f;
  float dt = 0.0f;
  glm::vec3 root{0.0f};         // feet of the capsule, world metres
  float ground_y = 0.0f;        // ground under the root, world metres
  float pelvis_y = 0.0f;        // pelvis joint, world metres
  float roll_error_rad = 0.0f;  // MaxRollError of the pose
  bool aiming = false;          // the rig has a muzzle and aimed this frame
  float aim_error_rad = 0.0f;   // Debug().aim_error_rad, when aiming
  bool support_held = false;    // Debug().support_held
  float grip_error_m = 0.0f;    // Debug().grip_error_m, while held
  // Support chain root joint to the grip point, world metres (0 without a support arm): the
  // grip is reachable when this is within the support chain's length.
  float grip_reach_m = 0.0f;
  bool finite = true;              // every joint matrix finite
  std::vector<WalkLegFrame> legs;  // per leg, in the profile's order
  std::vector<glm::vec3> tail;     // tail chain joint positions, world metres, root first
};

// Fills everything of `*out` but frame, time_s and dt from the animator's pose after it ran on
// `in` (the ground and penetration are measured against `world`).
void CaptureWalkFrame(const CharacterRig& rig, const CharacterAnimator& anim,
                      const AnimateInput& in, const CollisionWorld& world, WalkFrame* out);

struct ScriptedWalk {
  glm::vec3 start{0.0f};  // world metres, feet
  float start_yaw = 0.0f;
  std::vector<WalkSegment> segments;  // repeated until `frames` frames have run
  int frames = 10000;
  float dt = 1.0f / 60.0f;  // seconds per (unpaused) frame
};

// The arena walk: up the stairs onto platform A, stop, pause, strafe off its 1.2 m ledge,
// back, turn on the spot, run to the gentle ramp, up onto platform B, down backwards, diagonal
// zig-zag and home, then against cover.02 as a bot presses a wall (backing off, strafing into
// it, sliding both ways with a dead stop, turning to it and walking in). Starts at (12, 0, 1)
// facing +Z (see assets/generators/arena.cpp).
ScriptedWalk ArenaWalkScript();

// Runs `walk` with `rig` over `world`, one WalkFrame per frame into *frames. Returns false with
// *error when the animator refuses a frame's input.
bool RunScriptedWalk(const CharacterRig& rig, const CollisionWorld& world, const ScriptedWalk& walk,
                     std::vector<WalkFrame>* frames, std::string* error);

}  // namespace howl
