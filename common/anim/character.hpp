// Procedural character animation: the runtime API the client, the bots, the tests and the
// benchmarks use.
//
// Usage:
//   howl::CharacterRig rig;                       // immutable, shared by every player
//   std::string error;
//   if (!howl::CharacterRig::Load("assets/characters/wolf.rig.json", &rig, &error)) ...
//   howl::CharacterAnimator anim(&rig);           // one per player; allocates here only
//   each frame:
//     howl::AnimateInput in;
//     in.root_position = feet;  in.yaw = yaw;  in.velocity = vel;  in.aim_point = aim;
//     in.dt = frame_seconds;    in.world = &collision_world;      // or null: flat floor
//     anim.Update(in);                            // no allocation
//     upload anim.SkinningMatrices()              // world x joint x inverse bind, per joint
//     draw rig.model().mesh with them (positions in bind space, JOINTS_0 / WEIGHTS_0)
//     gun: anim.MuzzleWorld(), where ComputeGunPose (common/sim) puts it; F1 view: anim.Debug()
//
// Spaces: character space is +Y up, +Z forward, metres, origin on the ground between the feet
// (the rig profile maps the file's model space onto it). World = CharacterToWorld() * character.
// Rig and animators are not thread-safe per object; distinct animators may update in parallel.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "common/anim/gait.hpp"
#include "common/anim/rig_profile.hpp"
#include "common/anim/skinned_model.hpp"
#include "common/anim/tail_spring.hpp"

namespace howl {

class CollisionWorld;

// An IK chain's rest data, character space, precomputed when the rig loads.
struct ChainRuntime {
  std::string name;
  std::vector<int> joints;
  std::vector<float> lengths;           // metres, joints.size() - 1
  std::vector<glm::vec3> rest_dirs;     // unit, per bone, rest direction (character space)
  std::vector<glm::vec3> rest_normals;  // unit, per bone, reference normal kept for the roll
  float length = 0.0f;                  // metres, sum of lengths
  float tolerance = 1e-3f;              // metres
  int max_iterations = 10;
  bool use_pole = false;
  glm::vec3 pole_offset{0.0f};  // character space metres from the chain root
  std::vector<int8_t> bend_signs;
};

class CharacterRig {
 public:
  CharacterRig() = default;
  // Copies and moves re-point chains() at the new object's own chain data.
  CharacterRig(const CharacterRig& other) { *this = other; }
  CharacterRig(CharacterRig&& other) noexcept { *this = std::move(other); }
  CharacterRig& operator=(const CharacterRig& other);
  CharacterRig& operator=(CharacterRig&& other) noexcept;

  // Loads the rig profile at `profile_path` and the skinned model it names. Errors name the
  // file and the problem (a joint missing from the model names the joint and the model).
  static bool Load(const std::string& profile_path, CharacterRig* out, std::string* error);
  // Same, with the model already loaded (tests build rigs this way).
  static bool Build(SkinnedModel model, const std::string& profile_json,
                    const std::string& profile_path, CharacterRig* out, std::string* error);

  const SkinnedModel& model() const { return model_; }
  const Skeleton& skeleton() const { return model_.skeleton; }
  const RigProfile& profile() const { return profile_; }
  // Rest pose, character space, per joint.
  std::span<const glm::mat4> rest_character() const { return rest_character_; }
  // Inverse of each rest joint's linear part (character space).
  std::span<const glm::mat3> rest_linear_inverse() const { return rest_linear_inverse_; }
  std::span<const ChainRuntime> legs() const { return legs_; }
  std::span<const GaitLeg> gait_legs() const { return gait_legs_; }
  const ChainRuntime* aim_arm() const { return profile_.has_aim_arm ? &aim_arm_ : nullptr; }
  const ChainRuntime* support_arm() const {
    return profile_.has_support_arm ? &support_arm_ : nullptr;
  }
  const ChainRuntime* tail() const { return profile_.has_tail ? &tail_ : nullptr; }
  // Every IK chain above, legs first, then aim arm, support arm, tail.
  std::span<const ChainRuntime* const> chains() const { return chains_; }
  // Rest pelvis height above the ground, metres.
  float pelvis_height() const { return pelvis_height_; }

 private:
  void LinkChains();

  SkinnedModel model_;
  RigProfile profile_;
  std::vector<glm::mat4> rest_character_;
  std::vector<glm::mat3> rest_linear_inverse_;
  std::vector<ChainRuntime> legs_;
  std::vector<GaitLeg> gait_legs_;
  ChainRuntime aim_arm_, support_arm_, tail_;
  std::vector<const ChainRuntime*> chains_;
  float pelvis_height_ = 0.0f;
};

struct AnimateInput {
  glm::vec3 root_position{0.0f};           // feet (bottom of the movement capsule), world metres
  float yaw = 0.0f;                        // radians about +Y, 0 faces +Z
  glm::vec3 velocity{0.0f};                // root velocity, world m/s
  glm::vec3 aim_point{0.0f, 1.5f, 10.0f};  // world metres; the gun and the head point here
  bool aim = true;                         // false: arms hang at rest, head looks ahead
  float dt = 0.0f;                         // seconds since the last update, 0..10
  const CollisionWorld* world = nullptr;   // ground for the feet; null is a floor at root height

  // False when a vector or yaw is not finite, or dt is negative, not finite or above 10 s.
  bool Validate() const;
};

// One chain in the debug view.
struct ChainDebug {
  std::string_view name;
  uint32_t first_point = 0;  // into AnimDebug::points
  uint32_t point_count = 0;
  glm::vec3 target{0.0f};  // IK target, world metres
  bool has_pole = false;
  glm::vec3 pole{0.0f};  // world metres
};

struct AnimDebug {
  std::vector<glm::vec3> points;  // solved chain joint positions, world metres, chain by chain
  std::vector<ChainDebug> chains;
  std::vector<glm::vec3> feet;  // solved foot joint positions, world metres, per leg
  float aim_error_rad = 0.0f;   // the muzzle's forward against the simulation's barrel (GunPose)
  bool support_held = false;    // the support hand holds its grip this frame
  float grip_error_m = 0.0f;    // support hand joint to its grip point while held, metres
  float aim_hand_gap_m = 0.0f;  // how far the aim arm fell short of the hand on the gun, metres
  int ik_iterations = 0;        // FABRIK passes this frame, all chains together
};

class CharacterAnimator {
 public:
  // `rig` must outlive the animator.
  explicit CharacterAnimator(const CharacterRig* rig);

  // Forget the gait and tail state: the next update plants the feet under the body.
  void Reset();
  // Poses the character for this frame. Returns false (pose unchanged) on invalid input.
  bool Update(const AnimateInput& in);

  const CharacterRig& rig() const { return *rig_; }
  // Joint transforms, character space (joint local -> character), per skeleton joint.
  std::span<const glm::mat4> JointCharacterMatrices() const { return joint_character_; }
  // Joint transforms, world (joint local -> world).
  std::span<const glm::mat4> JointWorldMatrices() const { return joint_world_; }
  // World x joint x inverse bind: bind-space mesh vertex -> world, for GPU skinning.
  std::span<const glm::mat4> SkinningMatrices() const { return skinning_; }
  // Character space -> world (root, yaw and the gait's body offset).
  const glm::mat4& CharacterToWorld() const { return character_to_world_; }
  // Gun muzzle: columns right, up, forward (unit, world), translation = muzzle point (world).
  const glm::mat4& MuzzleWorld() const { return muzzle_world_; }
  const AnimDebug& Debug() const { return debug_; }
  std::span<const FootState> Feet() const { return feet_; }
  float BodyOffset() const { return body_offset_; }

 private:
  const glm::mat4& Global(int joint);
  // `floor`, when given: a plane (character space: unit normal xyz, w = -dot(normal, point))
  // the chain's inner joints stay at least `floor_clearance` metres above. `world`, when given:
  // the level, which the chain's bones do not pass into on the way from its root (a knee or hock
  // beside a wall, a box's edge), held as far out of it as `end_fixed` (the end must reach its
  // target: a planted foot) allows.
  void SolveChain(const ChainRuntime& chain, const glm::vec3& target, int end_mode,
                  const glm::mat3* end_rotation, uint32_t debug_index,
                  const glm::vec4* floor = nullptr, float floor_clearance = 0.0f,
                  const CollisionWorld* world = nullptr, bool end_fixed = false);
  // For a chain solved with a free end (debug chain `debug_index`): where its end should stop
  // instead when one of its bones passes into `world`, `clearance` metres short of the face.
  // World metres.
  bool FreeEndStop(const CollisionWorld& world, uint32_t debug_index, float clearance,
                   glm::vec3* stop) const;
  // Joint rotations of `chain` from its joint positions p[0..joints) (character space): each
  // bone turns from its rest direction with the least twist from its parent.
  void PoseChain(const ChainRuntime& chain, const glm::vec3* p, int end_mode,
                 const glm::mat3* end_rotation);
  // Turns `chain` toward `aim` (character space) by its weights on top of `base_share`;
  // returns the chain's total weight.
  float PoseTurn(const LookProfile& chain, const glm::vec3& aim, float base_share);
  // The gun where ComputeGunPose puts it, the aim hand on it, the support hand on its grip.
  void PoseGunArms(const AnimateInput& in, const glm::mat4& world_to_character);

  const CharacterRig* rig_;
  std::vector<glm::mat4> joint_character_, joint_world_, skinning_;
  std::vector<uint8_t> computed_;
  std::vector<glm::vec3> scratch_;
  std::vector<FootState> feet_;
  float body_offset_ = 0.0f;
  bool gait_initialized_ = false;
  TailState tail_state_;
  bool support_held_ = true;
  glm::mat4 character_to_world_{1.0f};
  glm::mat4 muzzle_world_{1.0f};
  AnimDebug debug_;
};

// Largest roll error over every chain bone of a pose (character-space joint matrices): the
// angle between each bone's reference normal and its parent's normal carried onto the bone.
// Radians; 0 when no bone twists against its parent.
float MaxRollError(const CharacterRig& rig, std::span<const glm::mat4> joint_character);

}  // namespace howl
