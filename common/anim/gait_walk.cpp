#include "common/anim/gait_walk.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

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
  };
  return w;
}

bool RunScriptedWalk(const CharacterRig& rig, const CollisionWorld& world, const ScriptedWalk& walk,
                     const std::string& csv_path, std::vector<WalkFrame>* frames,
                     std::string* error) {
  std::ofstream csv;
  const size_t legs = rig.legs().size();
  if (!csv_path.empty()) {
    csv.open(csv_path);
    if (!csv) {
      if (error) *error = csv_path + ": cannot write";
      return false;
    }
    csv << "frame,time_s,dt,root_x,root_y,root_z,ground_y,pelvis_y,roll_error_deg,aim_error_deg,"
           "finite";
    for (size_t i = 0; i < legs; ++i) {
      csv << ",foot" << i << "_x,foot" << i << "_y,foot" << i << "_z,contact" << i << ",pen" << i;
    }
    csv << "\n";
  }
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
  const int pelvis = rig.profile().pelvis;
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
    anim.Update(in);

    WalkFrame wf;
    wf.frame = f;
    wf.time_s = time;
    wf.dt = dt;
    wf.root = state.position;
    wf.ground_y = GroundUnder(world, state.position, 0.5f);
    wf.pelvis_y = anim.JointWorldMatrices()[pelvis][3].y;
    wf.roll_error_rad = MaxRollError(rig, anim.JointCharacterMatrices());
    wf.aim_error_rad = anim.Debug().aim_error_rad;
    for (const glm::mat4& m : anim.JointWorldMatrices())
      wf.finite = wf.finite && Finite(m);
    for (size_t i = 0; i < legs; ++i) {
      const glm::vec3 foot = anim.Debug().feet[i];
      wf.feet.push_back(foot);
      wf.contact.push_back(anim.Feet()[i].phase == FootPhase::kPlanted ? 1 : 0);
      const float sole = foot.y - rig.gait_legs()[i].home.y;
      const float ground = GroundUnder(world, foot, 0.3f);
      wf.penetration.push_back(std::max(0.0f, ground - sole));
    }
    if (csv) {
      char line[256];
      std::snprintf(line, sizeof line, "%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.6f,%.6f,%d", f,
                    wf.time_s, wf.dt, wf.root.x, wf.root.y, wf.root.z, wf.ground_y, wf.pelvis_y,
                    wf.roll_error_rad * 180.0f / kPi, wf.aim_error_rad * 180.0f / kPi,
                    wf.finite ? 1 : 0);
      csv << line;
      for (size_t i = 0; i < legs; ++i) {
        std::snprintf(line, sizeof line, ",%.5f,%.5f,%.5f,%d,%.5f", wf.feet[i].x, wf.feet[i].y,
                      wf.feet[i].z, wf.contact[i], wf.penetration[i]);
        csv << line;
      }
      csv << "\n";
    }
    frames->push_back(std::move(wf));

    if (segment_time >= seg.duration_s) {
      segment_time = 0.0f;
      yaw_from = seg.yaw;
      segment = (segment + 1) % walk.segments.size();
    }
  }
  if (csv_path.empty()) return true;
  csv.flush();
  if (!csv) {
    if (error) *error = csv_path + ": write failed";
    return false;
  }
  return true;
}

}  // namespace howl
