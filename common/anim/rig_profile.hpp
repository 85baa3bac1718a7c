// Rig profile: the JSON file beside a model that maps its joints onto the animation system
// (legs with phase groups, aim and support arms, tail, neck/head, gun muzzle) with per-chain
// settings. Parsed once and resolved against a Skeleton into joint indices.
//
// Spaces: "model space" is the glTF file's scene space; "character space" is +Y up, +Z forward,
// metres, origin between the feet on the ground. The profile's `model_space` block says how the
// first maps onto the second (its `origin` is a model-space point, in model units). Chain poles
// are character space, metres; socket offsets and directions (`muzzle`, `support_arm.grip`) are
// in their joint's local space, model units; gait and tail lengths are metres.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "common/anim/skinned_model.hpp"

namespace howl {

// Settings shared by every IK chain.
struct ChainProfile {
  std::string name;
  std::vector<int> joints;  // skeleton joint indices, root first; each the parent of the next
  float tolerance = 1e-3f;  // FABRIK end-effector tolerance, metres
  int max_iterations = 10;  // FABRIK passes per solve
  bool use_pole = false;
  // Pole, character space metres, relative to the chain's root joint (the body moves it).
  glm::vec3 pole_offset{0.0f};
  std::vector<int8_t> bend_signs;  // per inner joint, +1 bends toward the pole, -1 away
};

// Phase groups a rig may have: a leg's phase_group is in 0..kMaxPhaseGroups-1.
inline constexpr int kMaxPhaseGroups = 16;

struct LegProfile {
  ChainProfile chain;
  int phase_group = 0;  // legs of one group step together; groups take turns
  // Optional toe: a child of the chain's end joint that reaches further along the foot. It turns
  // with the foot, and the gait keeps it on the tread and out of the level. -1 when none.
  int toe = -1;
};

struct GaitProfile {
  float step_height = 0.12f;      // swing apex above the higher end of the path, metres
  float swing_time_slow = 0.34f;  // seconds per swing at walking speed and below
  float swing_time_fast = 0.16f;  // seconds per swing at run_speed and above
  float run_speed = 5.0f;         // m/s at which swing_time_fast applies
  float idle_threshold = 0.12f;   // metres a foot may be off its home before an idle step
  float stop_speed = 0.05f;       // m/s below which the character counts as stopped
  float body_rate = 12.0f;        // 1/s, how fast the body eases to its target height
  float max_lift = 0.40f;         // metres the body may rise above the root
  float max_drop = 0.45f;         // metres the body may sink below its rest height
  float fall_speed = 2.5f;        // m/s a foot reaching for ground moves down
  float ray_up = 0.8f;            // metres above the root a ground ray starts
  float ray_down = 1.6f;          // metres below the root a ground ray reaches
  float reach = 0.985f;           // fraction of a leg's length a planted foot may be away
  // Fraction of a leg's length its hip stays above its planted foot when the body sinks for
  // another foot's reach: a leg folded tighter pushes its knee or hock into the ground.
  float min_leg_height = 0.7f;
  float swing_clearance = 0.02f;  // metres the swinging foot keeps above the ground under it
  float tread_margin = 0.06f;     // metres a landing spot keeps from a step's edge
  float foot_max_tilt = 0.5236f;  // radians the foot turns from its rest to meet the ground
};

// Most joints a tail may have (the tail's state is a fixed-size value).
inline constexpr int kMaxTailJoints = 16;

// The tail: a chain of particles sprung toward the rest shape the body carries (tail_spring.hpp).
struct TailProfile {
  ChainProfile chain;  // 2..kMaxTailJoints joints
  // 1/s^2: each joint's spring acceleration per metre away from where the rest shape puts it
  // beside its parent joint. At rest, gravity sags each joint gravity / stiffness below that.
  float stiffness = 250.0f;
  float damping = 12.0f;         // 1/s, damps each joint's velocity relative to that place
  float max_deflection = 0.06f;  // metres a joint may be from that place
  float gravity = 0.4f;          // m/s^2 pulling the joints down (world -Y)
  // Fraction of the body's vertical motion the joints feel (0..1); the rest carries them with the
  // body, so the gait's bob does not whip the tail up and down.
  float vertical_inertia = 0.3f;
  float clearance = 0.02f;  // metres every joint and bone keeps above the ground under it
  // Seconds per fixed integration step; the parser requires substep * damping < 2 and
  // substep^2 * stiffness + 2 * substep * damping < 4, the sub-step's stability bound.
  float substep = 1.0f / 120.0f;
};

struct ArmProfile {
  ChainProfile chain;
  // Fraction of the arm's length at which the hand is held toward its target.
  float reach = 0.9f;
};

// A point and direction fixed to a joint: the gun muzzle, the support hand's grip.
struct SocketProfile {
  int joint = -1;
  glm::vec3 offset{0.0f};               // joint local space, model units
  glm::vec3 forward{0.0f, 0.0f, 1.0f};  // joint local space, unit
};

// A chain that turns toward the aim point: the head's look, or the spine's share of the aim.
struct LookProfile {
  std::vector<int> joints;  // neck ... head (or lower spine ... chest), root first
  // Share of the rotation each joint takes, cumulative along the chain: summing to 1 for the
  // look, to at most 1 for the spine (the fraction of the aim the upper body turns).
  std::vector<float> weights;
  float max_yaw = 1.2f;    // radians left/right of the body's facing
  float max_pitch = 0.7f;  // radians up/down
};

struct RigProfile {
  std::string path;        // the profile file
  std::string model_path;  // resolved model file

  // Model space -> character space: rotation and uniform scale, no translation beyond moving
  // `model_space.origin` (a model-space point) to the character origin.
  glm::mat4 model_to_character{1.0f};
  int pelvis = -1;  // the joint the body height moves with (for metrics and debug)

  std::vector<LegProfile> legs;
  int phase_group_count = 0;
  GaitProfile gait;
  bool has_aim_arm = false;
  ArmProfile aim_arm;
  bool has_support_arm = false;
  ArmProfile support_arm;
  SocketProfile support_grip;  // where the support hand holds
  bool has_tail = false;
  TailProfile tail;
  bool has_spine = false;
  LookProfile spine;  // turns before the arms aim, carrying the shoulders toward the aim
  bool has_look = false;
  LookProfile look;
  bool has_muzzle = false;
  SocketProfile muzzle;
};

// Parses `json_text` (the contents of `path`) against `skeleton`, the skeleton of the model file
// `skeleton_path`, which is recorded as the result's `model_path`. Errors name `path` and, for
// joints, the joint and `skeleton_path`.
bool ParseRigProfile(const std::string& json_text, const std::string& path,
                     const Skeleton& skeleton, const std::string& skeleton_path, RigProfile* out,
                     std::string* error);

// Model space -> character space, as a profile's `model_space` block says it: `up` and
// `forward` (model space, any length) become character +Y and +Z, the model-space point `origin`
// (model units) the character origin, and one model unit `metres_per_unit` metres. Returns false
// with *why when up or forward is zero, they are not perpendicular, or a value is not finite or
// the scale not positive.
bool ModelToCharacter(glm::vec3 up, glm::vec3 forward, const glm::vec3& origin,
                      float metres_per_unit, glm::mat4* out, std::string* why);

// Reads the "model" entry of the profile at `path`, resolved relative to the profile's folder.
bool ReadRigProfileModelPath(const std::string& path, std::string* model_path, std::string* error);

}  // namespace howl
