// Leg clearance and foot tilt over the arena walk (stairs, the 1.2 m ledge, both ramps; forward,
// strafe, back, stop, pause, turn) for every committed rig and a quadruped variant with 4-joint
// hind legs: no point of a leg chain (its joints, and points along each bone at most 2 cm apart)
// lies more than 10 mm inside the level's solids on any frame, a planted foot's up follows the
// ground normal under it (and turns smoothly), planted feet do not slide, bones do not roll. A
// profile's toe counts as part of its leg. The metrics are printed so they can be quoted.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>

#include "common/anim/character.hpp"
#include "common/core/finite.hpp"
#include "common/sim/movement.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"
#include "tests/unit/anim/committed_assets.hpp"

namespace howl {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kDeg = 180.0f / kPi;
const std::string& kSource = anim_test::kSourceDir;

struct Segment {
  float duration_s;
  float forward, right;  // movement input along / to the right of the facing, [-1, 1]
  float yaw;             // radians at the segment's end
  bool paused;           // dt = 0 frames
};

// The arena walk from (12, 0, 1) facing +Z: up the stairs onto platform A, stop, pause, strafe
// off its ledge, back, turn, run to the gentle ramp, up onto platform B and down backwards, a
// diagonal zig-zag and home; repeated for 10,000 frames at 60 Hz.
std::vector<Segment> ArenaWalk() {
  const float east = 0.5f * kPi, west = -0.5f * kPi;
  return {
      {0.5f, 0.0f, 0.0f, 0.0f, false},  {4.0f, 0.5f, 0.0f, 0.0f, false},
      {1.0f, 0.0f, 0.0f, 0.0f, false},  {0.5f, 0.0f, 0.0f, 0.0f, true},
      {2.4f, 0.0f, -0.5f, 0.0f, false}, {4.0f, -0.5f, 0.0f, 0.0f, false},
      {1.5f, 0.0f, 0.0f, west, false},  {6.0f, 1.0f, 0.0f, west, false},
      {0.5f, 0.0f, 0.0f, west, false},  {1.0f, 0.0f, 0.0f, 0.0f, false},
      {3.0f, 0.6f, 0.0f, 0.0f, false},  {0.3f, 0.0f, 0.0f, 0.0f, false},
      {0.4f, 0.0f, 0.0f, 0.0f, true},   {3.0f, -0.6f, 0.0f, 0.0f, false},
      {1.0f, 0.0f, 0.0f, east, false},  {3.4f, 0.7f, 0.0f, east, false},
      {1.0f, 0.5f, 0.5f, east, false},  {1.0f, 0.5f, -0.5f, east, false},
      {2.0f, 0.7f, 0.0f, east, false},  {1.0f, 0.0f, 0.0f, 0.0f, false},
  };
}

struct Metrics {
  int frames = 0;
  int stances = 0;
  float penetration_m = 0.0f;  // deepest leg point inside the solids
  int pen_frame = -1, pen_leg = -1;
  std::string pen_where;  // joint name, or "a-b" for a point along a bone
  float slide_m = 0.0f;   // worst planted-foot drift within one stance
  float roll_deg = 0.0f;  // MaxRollError
  float tilt_deg = 0.0f;  // planted foot up vs ground normal, on ground > 2 deg off level
  int tilt_frame = -1;
  int sloped_planted_frames = 0;  // planted leg-frames the tilt bar applies to
  float flat_tilt_deg = 0.0f;     // the same on level ground
  int non_finite_frames = 0;
  float highest_root_y = 0.0f;
  float tilt_step_deg = 0.0f;  // largest turn of a foot's up from one frame to the next
  int tilt_step_frame = -1;
  float stairs_tilt_step_deg = 0.0f;  // the same for a foot over the stairs
  int stairs_tilt_step_frame = -1;
};

// Joints whose up the tilt bar measures, per leg: the chain's end and the profile's toe.
std::vector<int> FootJoints(const CharacterRig& rig, size_t leg) {
  std::vector<int> joints = {rig.legs()[leg].joints.back()};
  if (rig.profile().legs[leg].toe >= 0) joints.push_back(rig.profile().legs[leg].toe);
  return joints;
}

Metrics Walk(const CharacterRig& rig, int frames = 10000) {
  const CollisionWorld& world = anim_test::ArenaWorld();
  const std::vector<Segment> script = ArenaWalk();
  const size_t legs = rig.legs().size();
  const Skeleton& sk = rig.skeleton();
  Metrics m;
  MoveParams params;
  MoveState state;
  state.position = glm::vec3(12.0f, 0.0f, 1.0f);
  CharacterAnimator anim(&rig);
  std::vector<glm::vec3> stance_start(legs);
  std::vector<char> was_planted(legs, 0);
  std::vector<glm::vec3> last_up(legs, glm::vec3(0.0f));
  size_t segment = 0;
  float segment_time = 0.0f, yaw_from = 0.0f;
  for (int f = 0; f < frames; ++f) {
    const Segment& seg = script[segment];
    segment_time += params.tick_dt;
    const float u = std::min(segment_time / seg.duration_s, 1.0f);
    const float yaw = yaw_from + (seg.yaw - yaw_from) * u;
    if (!seg.paused) {
      MoveInput input;
      input.forward = seg.forward;
      input.right = seg.right;
      input.yaw = yaw;
      SimulateMove(world, params, input, &state);
    }
    AnimateInput in;
    in.root_position = state.position;
    in.yaw = yaw;
    in.velocity = seg.paused ? glm::vec3(0.0f) : state.velocity;
    in.aim_point = state.position + YawForward(yaw) * 10.0f + glm::vec3(0.0f, 1.4f, 0.0f);
    in.dt = seg.paused ? 0.0f : params.tick_dt;
    in.world = &world;
    EXPECT_TRUE(anim.Update(in));
    m.highest_root_y = std::max(m.highest_root_y, state.position.y);

    const std::span<const glm::mat4> pose = anim.JointWorldMatrices();
    bool finite = true;
    for (const glm::mat4& j : pose)
      finite = finite && Finite(j);
    if (!finite) ++m.non_finite_frames;
    m.roll_deg = std::max(m.roll_deg, MaxRollError(rig, anim.JointCharacterMatrices()) * kDeg);

    for (size_t i = 0; i < legs; ++i) {
      std::vector<int> joints = rig.legs()[i].joints;
      if (rig.profile().legs[i].toe >= 0) joints.push_back(rig.profile().legs[i].toe);
      auto deepest = [&](const glm::vec3& p, const std::string& where) {
        const float d = world.PointDepth(p, 0.5f);
        if (d > m.penetration_m) {
          m.penetration_m = d;
          m.pen_frame = f;
          m.pen_leg = static_cast<int>(i);
          m.pen_where = where;
        }
      };
      anim_test::ForEachPointAlongChain(pose, joints, sk.joint_names, 0.02f, deepest);

      const bool planted = anim.Feet()[i].phase == FootPhase::kPlanted;
      const glm::vec3 foot = anim.Debug().feet[i];
      // A landing starts a stance, also one in the frame the foot left another.
      if (planted && (!was_planted[i] || (anim.Feet()[i].stance_time == 0.0f && in.dt > 0.0f))) {
        stance_start[i] = foot;
        ++m.stances;
      } else if (planted) {
        m.slide_m = std::max(m.slide_m, glm::length(foot - stance_start[i]));
      }
      was_planted[i] = planted;
      {
        const int j = rig.legs()[i].joints.back();
        const glm::mat3 delta =
            glm::mat3(anim.JointCharacterMatrices()[j]) * rig.rest_linear_inverse()[j];
        const glm::vec3 up = glm::normalize(RotateYaw(yaw, delta * glm::vec3(0, 1, 0)));
        if (f > 0 && in.dt > 0.0f) {
          const float step = std::acos(std::clamp(glm::dot(up, last_up[i]), -1.0f, 1.0f)) * kDeg;
          if (step > m.tilt_step_deg) {
            m.tilt_step_deg = step;
            m.tilt_step_frame = f;
          }
          // The arena's stairs: x in [10, 14], z in [6.25, 8] (assets/generators/arena.cpp).
          const glm::vec3 foot = anim.Debug().feet[i];
          const bool on_stairs =
              foot.x > 10.0f && foot.x < 14.0f && foot.z > 6.25f && foot.z < 8.0f;
          if (on_stairs && step > m.stairs_tilt_step_deg) {
            m.stairs_tilt_step_deg = step;
            m.stairs_tilt_step_frame = f;
          }
        }
        last_up[i] = up;
      }
      if (!planted) continue;
      // Ground normal under the foot, from just above its sole.
      const float sole = foot.y - rig.gait_legs()[i].home.y;
      RayHit hit;
      if (!world.Raycast(glm::vec3(foot.x, sole + 0.1f, foot.z), glm::vec3(0, -1, 0), 0.5f, &hit)) {
        continue;
      }
      const bool sloped = hit.normal.y < std::cos(2.0f / kDeg);
      if (sloped) ++m.sloped_planted_frames;
      for (int j : FootJoints(rig, i)) {
        const glm::mat3 delta =
            glm::mat3(anim.JointCharacterMatrices()[j]) * rig.rest_linear_inverse()[j];
        const glm::vec3 up = RotateYaw(yaw, delta * glm::vec3(0, 1, 0));
        const float angle =
            std::acos(std::clamp(glm::dot(glm::normalize(up), hit.normal), -1.0f, 1.0f)) * kDeg;
        if (sloped && angle > m.tilt_deg) {
          m.tilt_deg = angle;
          m.tilt_frame = f;
        }
        if (!sloped) m.flat_tilt_deg = std::max(m.flat_tilt_deg, angle);
      }
    }

    if (segment_time >= seg.duration_s) {
      segment_time = 0.0f;
      yaw_from = seg.yaw;
      segment = (segment + 1) % script.size();
    }
    ++m.frames;
  }
  return m;
}

void Report(const char* label, const CharacterRig& rig, const Metrics& m) {
  std::printf(
      "%s: %d frames, %d stances\n"
      "  worst penetration %.2f mm (frame %d, leg %s, %s)\n"
      "  max slide per stance %.3f mm, max roll error %.5f deg, non-finite frames %d\n"
      "  planted foot up vs ground normal: %.2f deg on slopes (frame %d, %d leg-frames), "
      "%.2f deg on level ground\n"
      "  largest turn of a foot's up in one frame %.2f deg (frame %d), over the stairs %.2f deg "
      "(frame %d)\n",
      label, m.frames, m.stances, m.penetration_m * 1e3f, m.pen_frame,
      m.pen_leg >= 0 ? rig.legs()[m.pen_leg].name.c_str() : "-", m.pen_where.c_str(),
      m.slide_m * 1e3f, m.roll_deg, m.non_finite_frames, m.tilt_deg, m.tilt_frame,
      m.sloped_planted_frames, m.flat_tilt_deg, m.tilt_step_deg, m.tilt_step_frame,
      m.stairs_tilt_step_deg, m.stairs_tilt_step_frame);
}

void ExpectBars(const Metrics& m) {
  EXPECT_EQ(m.frames, 10000);
  EXPECT_GT(m.stances, 300);
  EXPECT_GT(m.highest_root_y, 1.45f);  // the walk really went up onto platform B
  EXPECT_GT(m.sloped_planted_frames, 50);
  EXPECT_LE(m.penetration_m, 0.010f);
  EXPECT_LE(m.slide_m, 0.001f);
  EXPECT_LT(m.roll_deg, 0.1f);
  EXPECT_LE(m.tilt_deg, 5.0f);
  EXPECT_LE(m.flat_tilt_deg, 5.0f);
  // No popping at the stair nosing: every tread is level, so a foot over the stairs never turns
  // by more than a degree in a frame. (Elsewhere the largest turns, up to a ramp's slope, are
  // feet that set down just across a ramp's crease from where they swung to; printed above.)
  EXPECT_LT(m.stairs_tilt_step_deg, 1.0f);
  EXPECT_EQ(m.non_finite_frames, 0);
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(LegClearance, WolfOverTheArena) {
  const CharacterRig& rig = anim_test::CommittedRig("wolf");
  const Metrics m = Walk(rig);
  Report("wolf", rig, m);
  ExpectBars(m);
}

TEST(LegClearance, QuadrupedOverTheArena) {
  const CharacterRig& rig = anim_test::CommittedRig("quadruped");
  const Metrics m = Walk(rig);
  Report("quadruped", rig, m);
  ExpectBars(m);
}

// Short legs under a long body (millimetres, +X forward).
TEST(LegClearance, BadgerOverTheArena) {
  const CharacterRig& rig = anim_test::CommittedRig("badger");
  const Metrics m = Walk(rig);
  Report("badger", rig, m);
  ExpectBars(m);
}

// Six 3-joint legs in a tripod gait (inches, +Z up).
TEST(LegClearance, HexapodOverTheArena) {
  const CharacterRig& rig = anim_test::CommittedRig("hexapod");
  const Metrics m = Walk(rig);
  Report("hexapod", rig, m);
  ExpectBars(m);
}

// The quadruped with its hind legs reaching down to the toe: 3-joint front legs, 4-joint hind
// legs, so the gait meets legs of different joint counts and lengths on one body.
TEST(LegClearance, QuadrupedWithFourJointHindLegsOverTheArena) {
  const std::string path = kSource + "/assets/characters/quadruped.rig.json";
  nlohmann::json profile = nlohmann::json::parse(ReadFile(path));
  for (nlohmann::json& leg : profile["legs"]) {
    const std::string name = leg["name"].get<std::string>();
    if (name.rfind("Hind", 0) != 0) continue;
    leg["joints"].push_back(name + "_Toe");
    // The knee bends toward the pole (forward), the ankle away from it, as at rest.
    leg["bend_signs"] = {1, -1};
    leg.erase("toe");
  }
  std::string model_path, error;
  ASSERT_TRUE(ReadRigProfileModelPath(path, &model_path, &error)) << error;
  SkinnedModel model;
  ASSERT_TRUE(LoadSkinnedModel(model_path, &model, &error)) << error;
  CharacterRig rig;
  ASSERT_TRUE(CharacterRig::Build(std::move(model), profile.dump(), path, &rig, &error)) << error;
  ASSERT_EQ(rig.legs()[0].joints.size(), 3u);
  ASSERT_EQ(rig.legs()[2].joints.size(), 4u);
  const Metrics m = Walk(rig);
  Report("quadruped, 4-joint hind legs", rig, m);
  ExpectBars(m);
}

// The toe a leg names must hang from the chain's end joint and be in no chain; the gait's new
// settings are range-checked like the others.
TEST(LegClearance, ToeAndFootSettingsAreChecked) {
  const std::string path = kSource + "/assets/characters/wolf.rig.json";
  std::string model_path, error;
  ASSERT_TRUE(ReadRigProfileModelPath(path, &model_path, &error)) << error;
  SkinnedModel model;
  ASSERT_TRUE(LoadSkinnedModel(model_path, &model, &error)) << error;
  const nlohmann::json good = nlohmann::json::parse(ReadFile(path));
  ASSERT_EQ(good["legs"][0]["toe"], "toe_L");
  auto build = [&](const nlohmann::json& profile) {
    CharacterRig rig;
    error.clear();
    return CharacterRig::Build(model, profile.dump(), path, &rig, &error);
  };
  EXPECT_TRUE(build(good)) << error;
  nlohmann::json j = good;
  j["legs"][0]["toe"] = "shin_L";
  EXPECT_FALSE(build(j));
  EXPECT_NE(error.find("toe 'shin_L' is not a child of 'paw_L'"), std::string::npos) << error;
  j = good;
  j["legs"][0]["toe"] = "no_such_joint";
  EXPECT_FALSE(build(j));
  EXPECT_NE(error.find("no_such_joint"), std::string::npos) << error;
  j = good;
  j["legs"][1]["toe"] = "toe_L";
  EXPECT_FALSE(build(j));
  EXPECT_NE(error.find("is not a child"), std::string::npos) << error;
  for (const char* key :
       {"foot_max_tilt_deg", "min_leg_height", "swing_clearance", "tread_margin"}) {
    j = good;
    j["gait"][key] = 120.0;
    EXPECT_FALSE(build(j)) << key;
    EXPECT_NE(error.find(key), std::string::npos) << error;
  }
  // Without a toe the rig still loads, and its legs have none.
  j = good;
  for (nlohmann::json& leg : j["legs"])
    leg.erase("toe");
  CharacterRig rig;
  ASSERT_TRUE(CharacterRig::Build(model, j.dump(), path, &rig, &error)) << error;
  EXPECT_EQ(rig.profile().legs[0].toe, -1);
  EXPECT_EQ(glm::length(rig.gait_legs()[0].toe), 0.0f);
}

}  // namespace
}  // namespace howl
