#include "client/rig/scripted_walk.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include <glm/geometric.hpp>

#include "common/core/finite.hpp"
#include "common/sim/movement.hpp"
#include "common/world/collision.hpp"

namespace howl {
namespace {

constexpr float kPi = 3.14159265358979f;

float GroundUnder(const CollisionWorld& world, const glm::vec3& p, float above) {
  RayHit hit;
  if (world.Raycast(p + glm::vec3(0, above, 0), glm::vec3(0, -1, 0), above + 5.0f, &hit)) {
    return hit.point.y;
  }
  return -1e9f;
}

}  // namespace

void CaptureWalkFrame(const CharacterRig& rig, const CharacterAnimator& anim,
                      const AnimateInput& in, const CollisionWorld& world, WalkFrame* out) {
  WalkFrame& wf = *out;
  const RigProfile& profile = rig.profile();
  const int pelvis = profile.pelvis;
  const std::span<const glm::mat3> rest_inverse = rig.rest_linear_inverse();
  const size_t legs = rig.legs().size();
  const std::span<const glm::mat4> joint_world = anim.JointWorldMatrices();
  const std::span<const glm::mat4> joint_character = anim.JointCharacterMatrices();
  const glm::mat3 character_to_world(anim.CharacterToWorld());
  const AnimDebug& debug = anim.Debug();
  wf.root = in.root_position;
  wf.ground_y = GroundUnder(world, in.root_position, 0.5f);
  wf.pelvis_y = joint_world[pelvis][3].y;
  wf.roll_error_rad = MaxRollError(rig, joint_character);
  wf.aiming = profile.has_muzzle && in.aim;
  wf.aim_error_rad = wf.aiming ? debug.aim_error_rad : 0.0f;
  wf.support_held = debug.support_held;
  wf.grip_error_m = debug.grip_error_m;
  if (const ChainRuntime* support = rig.support_arm()) {
    const SocketProfile& grip = profile.support_grip;
    const glm::vec3 grip_point = glm::vec3(joint_world[grip.joint] * glm::vec4(grip.offset, 1.0f));
    wf.grip_reach_m = glm::length(grip_point - glm::vec3(joint_world[support->joints.front()][3]));
  }
  for (const glm::mat4& m : joint_world)
    wf.finite = wf.finite && Finite(m);
  wf.legs.resize(legs);
  for (size_t i = 0; i < legs; ++i) {
    const ChainRuntime& chain = rig.legs()[i];
    WalkLegFrame& leg = wf.legs[i];
    leg.planted = anim.Feet()[i].phase == FootPhase::kPlanted;
    for (int j : chain.joints)
      leg.joints.push_back(glm::vec3(joint_world[j][3]));
    const int foot = chain.joints.back();
    const glm::mat3 from_rest = glm::mat3(joint_character[foot]) * rest_inverse[foot];
    const glm::vec3 up = character_to_world * (from_rest * glm::vec3(0.0f, 1.0f, 0.0f));
    const float len = glm::length(up);
    leg.foot_up = len > 1e-6f ? up / len : up;
  }
  if (const ChainRuntime* tail = rig.tail()) {
    for (int j : tail->joints)
      wf.tail.push_back(glm::vec3(joint_world[j][3]));
  }
}

ScriptedWalk ArenaWalkScript() {
  ScriptedWalk w;
  w.start = glm::vec3(12.0f, 0.0f, 1.0f);
  w.start_yaw = 0.0f;
  const float east = 0.5f * kPi, west = -0.5f * kPi;
  w.segments = {
      {0.5f, 0.0f, 0.0f, 0.0f, false},   // idle
      {4.0f, 0.5f, 0.0f, 0.0f, false},   // walk up the stairs onto platform A
      {1.0f, 0.0f, 0.0f, 0.0f, false},   // stop mid-step
      {0.5f, 0.0f, 0.0f, 0.0f, true},    // pause
      {2.4f, 0.0f, -0.5f, 0.0f, false},  // strafe left (+X) off the ledge
      {4.0f, -0.5f, 0.0f, 0.0f, false},  // walk backwards
      {1.5f, 0.0f, 0.0f, west, false},   // turn on the spot to face -X
      {6.0f, 1.0f, 0.0f, west, false},   // run across the arena
      {0.5f, 0.0f, 0.0f, west, false},   // stop
      {1.0f, 0.0f, 0.0f, 0.0f, false},   // turn to face +Z
      {3.0f, 0.6f, 0.0f, 0.0f, false},   // up the gentle ramp onto platform B
      {0.3f, 0.0f, 0.0f, 0.0f, false},   // stop
      {0.4f, 0.0f, 0.0f, 0.0f, true},    // pause
      {3.0f, -0.6f, 0.0f, 0.0f, false},  // back down the ramp
      {1.0f, 0.0f, 0.0f, east, false},   // turn to face +X
      {3.4f, 0.7f, 0.0f, east, false},   // walk east
      {1.0f, 0.5f, 0.5f, east, false},   // diagonal forward-right
      {1.0f, 0.5f, -0.5f, east, false},  // diagonal forward-left
      {2.0f, 0.7f, 0.0f, east, false},   // walk home
      {1.0f, 0.0f, 0.0f, 0.0f, false},   // turn back to face +Z
      // As a bot moves against cover.02 (x = 13.85 m, z in [-5, -1]): backs off at full speed,
      // strafes into the wall, slides along it both ways with a dead stop between, turns to face
      // it and walks into it, turns back and returns. Each move starts from rest and is undone
      // by its mirror, and the wall stops the strafe, so the walk comes home to its start.
      {0.8f, -1.0f, 0.0f, 0.0f, false},   // backwards at full speed
      {0.15f, 0.0f, 0.0f, 0.0f, false},   // stop
      {0.6f, 0.0f, -1.0f, 0.0f, false},   // strafe left (+X) into the wall
      {0.15f, 0.0f, 0.0f, 0.0f, false},   // stop against it
      {0.4f, -0.6f, -0.6f, 0.0f, false},  // slide along it, backwards
      {0.1f, 0.0f, 0.0f, 0.0f, false},    // dead stop
      {0.4f, 0.6f, -0.6f, 0.0f, false},   // slide along it, forwards
      {0.15f, 0.0f, 0.0f, 0.0f, false},   // stop
      {0.3f, 0.0f, 0.0f, east, false},    // turn to face the wall
      {0.3f, 0.4f, 0.0f, east, false},    // walk into it
      {0.3f, 0.0f, 0.0f, 0.0f, false},    // turn back
      {0.6f, 0.0f, 0.5f, 0.0f, false},    // strafe right, away from it
      {0.15f, 0.0f, 0.0f, 0.0f, false},   // stop
      {0.8f, 1.0f, 0.0f, 0.0f, false},    // forwards at full speed, home
      {0.3f, 0.0f, 0.0f, 0.0f, false},    // stop
  };
  return w;
}

bool RunScriptedWalk(const CharacterRig& rig, const CollisionWorld& world, const ScriptedWalk& walk,
                     std::vector<WalkFrame>* frames, std::string* error) {
  MoveParams params;
  params.tick_dt = walk.dt;
  MoveState state;
  state.position = walk.start;
  CharacterAnimator anim(&rig);
  frames->clear();
  frames->reserve(walk.frames);

  size_t segment = 0;
  float segment_time = 0.0f;
  float yaw_from = walk.start_yaw;
  float yaw = walk.start_yaw;
  float time = 0.0f;
  for (int f = 0; f < walk.frames && !walk.segments.empty(); ++f) {
    const WalkSegment& seg = walk.segments[segment];
    const float dt = seg.paused ? 0.0f : walk.dt;
    // Paused frames still count against the segment's length, so the script terminates.
    segment_time += walk.dt;
    const float u = std::min(segment_time / seg.duration_s, 1.0f);
    yaw = yaw_from + (seg.yaw - yaw_from) * u;
    if (!seg.paused) {
      MoveInput input;
      input.forward = seg.forward;
      input.right = seg.right;
      input.yaw = yaw;
      SimulateMove(world, params, input, &state);
    }
    time += dt;
    AnimateInput in;
    in.root_position = state.position;
    in.yaw = yaw;
    in.velocity = seg.paused ? glm::vec3(0.0f) : state.velocity;
    in.aim_point = state.position + YawForward(yaw) * 10.0f + glm::vec3(0.0f, 1.4f, 0.0f);
    in.dt = dt;
    in.world = &world;
    if (!anim.Update(in)) {
      if (error) *error = "frame " + std::to_string(f) + ": the animator refused its input";
      return false;
    }

    WalkFrame wf;
    wf.frame = f;
    wf.time_s = time;
    wf.dt = dt;
    CaptureWalkFrame(rig, anim, in, world, &wf);
    frames->push_back(std::move(wf));

    if (segment_time >= seg.duration_s) {
      segment_time = 0.0f;
      yaw_from = seg.yaw;
      segment = (segment + 1) % walk.segments.size();
    }
  }
  return true;
}

}  // namespace howl
