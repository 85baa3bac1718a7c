// The tail's end effector on a damped spring whose anchor is fixed to the body, integrated with
// fixed sub-steps (TailProfile::substep) so the result does not depend on the frame rate, from 1
// to 1000 fps. World space, metres, seconds.
//
// Each sub-step is semi-implicit Euler with step h, stiffness k and damping c, which is stable
// only while h * c < 2 and h^2 * k + 2 * h * c < 4. The profile parser checks each value's range
// but not this bound; the default h = 1/240 s with the committed rigs' k <= 80 /s^2 and
// c <= 10 /s is far inside it.
#pragma once

#include <glm/vec3.hpp>

#include "common/anim/rig_profile.hpp"

namespace howl {

// Caller-owned spring state, one per tail.
struct TailSpringState {
  bool initialized = false;
  glm::vec3 tip{0.0f};       // world metres, after the last whole sub-step
  glm::vec3 previous{0.0f};  // world metres, one sub-step before `tip`
  glm::vec3 velocity{0.0f};  // world m/s
  glm::vec3 anchor{0.0f};    // world metres, the anchor at the end of the last run
  float accumulator = 0.0f;  // seconds carried over, < one sub-step
};

struct TailSpringJob {
  // Longest stretch of time integrated in one run, seconds; beyond it time is dropped (a
  // one-second hitch) so a frame's cost stays bounded.
  static constexpr float kMaxDt = 1.0f;

  const TailProfile* profile = nullptr;
  TailSpringState* state = nullptr;  // in/out
  glm::vec3 anchor{0.0f};            // where the spring rests this frame, world metres
  float dt = 0.0f;                   // seconds since the last run, >= 0

  glm::vec3 tip{0.0f};  // out: the tip to pull the tail to, world metres (sub-step interpolated)

  // False when: profile or state is null; anchor is not finite; dt is negative or not finite.
  bool Validate() const;
  bool Run();
};

}  // namespace howl
