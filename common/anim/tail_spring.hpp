// The tail as a chain of particles, one per tail joint, carried by the body. Each particle is
// sprung toward where the rest pose puts it beside its parent particle (the parent's position
// plus the rest bone, turned with the body), so at rest the chain keeps its modelled curve; the
// particles live in the world, so the body's acceleration and turns leave them behind and the
// tail sways and lags. Bone lengths are kept exactly, every particle stays `clearance` above the
// ground under it, and the integration runs in fixed sub-steps (TailProfile::substep), so the
// result does not depend on the frame rate. World space, metres, seconds.
//
// Each sub-step is semi-implicit Euler with step h, stiffness k and damping c, which is stable
// only while h * c < 2 and h^2 * k + 2 * h * c < 4; the profile parser rejects a tail outside
// that bound.
#pragma once

#include <array>
#include <span>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "common/anim/rig_profile.hpp"

namespace howl {

class CollisionWorld;

// Caller-owned tail state, one per tail: a plain value (copyable, no pointers), changed only by
// TailJob::Run from its inputs and dt.
struct TailState {
  bool initialized = false;
  int count = 0;  // joints in use, root first
  // World metres and m/s after the last whole sub-step; [0] is the root, fixed to the body.
  std::array<glm::vec3, kMaxTailJoints> position{};
  std::array<glm::vec3, kMaxTailJoints> velocity{};
  // The same joints in rest character space (the body's motion taken out) after the last
  // sub-step and one sub-step before it: what the output interpolates between.
  std::array<glm::vec3, kMaxTailJoints> local{};
  std::array<glm::vec3, kMaxTailJoints> previous_local{};
  // World height (metres) below which each joint may not go: the highest ground found under it
  // and its neighbours at the last query, plus the clearance.
  std::array<float, kMaxTailJoints> floor{};
  glm::quat body_rotation{1.0f, 0.0f, 0.0f, 0.0f};  // TailJob::body at the end of the last run
  glm::vec3 body_translation{0.0f};                 // world metres
  glm::quat step_rotation{1.0f, 0.0f, 0.0f, 0.0f};  // the body's turn at the last sub-step
  float accumulator = 0.0f;                         // seconds carried over, < one sub-step
};

struct TailJob {
  // Longest stretch of time integrated in one run, seconds; beyond it time is dropped (a
  // one-second hitch) so a frame's cost stays bounded.
  static constexpr float kMaxDt = 1.0f;
  // A body that moves farther than this in one run (metres, plus kTeleportSpeed * dt) jumped: the
  // tail starts again at rest instead of swinging across the gap.
  static constexpr float kTeleportDistance = 2.0f;
  static constexpr float kTeleportSpeed = 20.0f;  // m/s
  // Sub-steps between ground queries within one long run (a hitch), so the ground under a tail
  // carried far in one run is looked up again on the way.
  static constexpr int kGroundRefreshSteps = 8;

  const TailProfile* profile = nullptr;
  TailState* state = nullptr;  // in/out
  // Rest pose of the tail's joints, character space metres, root first (2..kMaxTailJoints).
  std::span<const glm::vec3> rest;
  // Rest character space -> world this frame: the body carrying the tail (rotation and
  // translation only; character-to-world times the tail parent's turn from its rest).
  glm::mat4 body{1.0f};
  // Ground: downward rays into `world`; without one, a flat floor at `floor_height` (world y).
  const CollisionWorld* world = nullptr;
  float floor_height = 0.0f;
  float dt = 0.0f;  // seconds since the last run, >= 0

  // Out: the joints this frame, world metres, as many as `rest` (sub-step interpolated).
  std::span<glm::vec3> out;

  // False when: profile or state is null; rest has fewer than 2 or more than kMaxTailJoints
  // joints, or out a different count; a position, body or floor_height is not finite; dt is
  // negative or not finite.
  bool Validate() const;
  bool Run();
};

}  // namespace howl
