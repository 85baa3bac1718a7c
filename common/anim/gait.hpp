// Procedural gait as a job: per leg, the foot target follows the original path. Stance: the planted
// foot stays fixed in the world while the body moves over it. Swing: two slerps through the air
// (lift, then descend), only the descent reacting to the ground via raycasts; the apex is raised
// until the path (and the toe) clears the ground sampled under it, so a foot lifts clear of a
// higher tread before it moves over it. Landing spots keep off a step's edge, and are ones the leg
// reaches from the hip without passing through the level (beside or against a wall the stride
// shortens, or the spot draws in toward the hip); a planted foot the body has moved round a wall's
// edge from steps again. Phase groups take turns; the body height eases toward the planted feet and
// sinks when a foot would be out of reach, but never folds another leg below min_leg_height. Each
// foot carries the ground normal it turns to. World space is +Y up, metres.
#pragma once

#include <cstdint>
#include <span>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "common/anim/rig_profile.hpp"

namespace howl {

class CollisionWorld;

enum class FootPhase : uint8_t {
  kPlanted,   // on the ground, fixed in the world
  kSwing,     // on its lift/descend path
  kReaching,  // past the path's end (or stopped mid-step): moving down until it touches
};

// Per-leg gait state, owned by the caller (one per leg of each animated character).
struct FootState {
  FootPhase phase = FootPhase::kPlanted;
  bool moving_step = false;    // the swing started while the body was moving
  float swing_t = 0.0f;        // progress along the swing path, 0..1
  glm::vec3 position{0.0f};    // foot joint target, world metres
  glm::vec3 swing_from{0.0f};  // world metres, where the swing started
  glm::vec3 swing_to{0.0f};    // world metres, the path's end
  float stance_time = 0.0f;    // seconds planted since the last landing
  float apex_y = 0.0f;         // world metres, top of the swing path (clears what lies under it)
  // Footfalls since the first run (the first run's planting does not count): a listener that
  // remembers the last count hears each landing once, at `position`.
  uint32_t landings = 0;
  // Ground normals, world unit vectors: the one the foot is turned to now, and those at the
  // swing's start and end (the foot turns from one to the other along the swing).
  glm::vec3 normal{0.0f, 1.0f, 0.0f};
  glm::vec3 normal_from{0.0f, 1.0f, 0.0f};
  glm::vec3 normal_to{0.0f, 1.0f, 0.0f};
};

// Rest data of one leg, precomputed once per rig.
struct GaitLeg {
  glm::vec3 home{0.0f};  // rest foot joint position, character space (y = foot height, metres)
  glm::vec3 hip{0.0f};   // rest chain root position, character space metres
  float length = 0.0f;   // sum of the chain's bone lengths, metres
  int phase_group = 0;
  // Rest toe minus rest foot joint, character space metres; zero when the profile names none.
  glm::vec3 toe{0.0f};
};

// Foot rotation for a leg: the rotation (character space) that turns the rest foot's up onto
// `normal` (world, unit), at most `max_tilt` radians; `yaw` as GaitJob::yaw.
glm::mat3 FootTilt(const glm::vec3& normal, float yaw, float max_tilt);

struct GaitJob {
  const GaitProfile* profile = nullptr;
  std::span<const GaitLeg> legs;
  // In/out: one per leg.
  std::span<FootState> feet;
  // In/out: metres the body (character origin) sits above `root`, world +Y.
  float* body_offset = nullptr;
  // In/out: false before the first run; the first run plants every foot under its home.
  bool* initialized = nullptr;

  glm::vec3 root{0.0f};      // feet point of the movement capsule, world metres
  float yaw = 0.0f;          // radians about +Y, 0 faces +Z
  glm::vec3 velocity{0.0f};  // root velocity, world m/s
  float dt = 0.0f;           // seconds since the last run, >= 0
  // Ground for foot rays; null means a flat floor at root.y.
  const CollisionWorld* world = nullptr;

  // False when: profile, body_offset or initialized is null; legs is empty or feet.size() !=
  // legs.size(); a leg's phase group is outside 0..kMaxPhaseGroups-1 or its length is not
  // positive; root, velocity, yaw or dt is not finite; dt is negative.
  bool Validate() const;
  bool Run();
};

// The rotation part of the character's pose: world = root + yaw rotation of character space.
glm::vec3 RotateYaw(float yaw, const glm::vec3& v);

}  // namespace howl
