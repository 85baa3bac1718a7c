// The scripted arena walk (stairs, ramp, ledge; forward, strafe, back, stop, pause, turn) over
// 10,000 frames for every committed rig (assets/characters/*.rig.json), measured by the rig
// metrics howl-rig reports; and the metrics themselves on hand-made frame records and tiny
// worlds whose answers are known.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "client/rig/rig_metrics.hpp"
#include "client/rig/rig_report.hpp"
#include "client/rig/scripted_walk.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl {
namespace {

namespace fs = std::filesystem;

// ---- The metrics on hand-made records -----------------------------------------------------

// A closed, outward-facing box, world metres.
void AddBox(const glm::vec3& lo, const glm::vec3& hi, std::vector<glm::vec3>* p,
            std::vector<uint32_t>* idx) {
  const uint32_t b = static_cast<uint32_t>(p->size());
  for (int i = 0; i < 8; ++i) {
    p->push_back(glm::vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z));
  }
  // Two CCW-from-outside triangles per face.
  const uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    idx->insert(idx->end(), {b + f[0], b + f[1], b + f[2], b + f[0], b + f[2], b + f[3]});
  }
}

// A slab floor (top at y = 0) from x = -10 to 10, z = -10 to 10.
CollisionWorld Floor() {
  std::vector<glm::vec3> p;
  std::vector<uint32_t> idx;
  AddBox({-10, -1, -10}, {10, 0, 10}, &p, &idx);
  CollisionWorld w;
  w.Build(p, idx);
  return w;
}

RigShape TwoJointLeg() {
  RigShape s;
  s.legs.push_back({"leg", {"hip", "knee", "foot"}});
  return s;
}

WalkFrame Frame(int f, std::vector<glm::vec3> joints, bool planted) {
  WalkFrame wf;
  wf.frame = f;
  wf.legs.resize(1);
  wf.legs[0].joints = std::move(joints);
  wf.legs[0].planted = planted;
  return wf;
}

TEST(RigMetrics, FloorBoxIsClosedSoPointDepthSeesInside) {
  const CollisionWorld w = Floor();
  EXPECT_NEAR(w.PointDepth({0, -0.03f, 0}, 0.5f), 0.03f, 1e-5f);
  EXPECT_EQ(w.PointDepth({0, 0.03f, 0}, 0.5f), 0.0f);
}

TEST(RigMetrics, PenetrationFindsTheDeepestJoint) {
  const CollisionWorld w = Floor();
  // A hip at 1 m, a knee at 0.5 m, the foot joint 45 mm into the floor.
  std::vector<glm::vec3> chain = {{0, 1, 0}, {0, 0.5f, 0}, {0, -0.045f, 0}};
  int where = -1;
  EXPECT_NEAR(ChainPenetration(w, chain, &where), 0.045f, 1e-4f);
  EXPECT_EQ(where, 4);  // joint 2
  // A V: both ends 20 mm above the floor, the middle joint 30 mm into it.
  chain = {{-0.4f, 0.02f, 0}, {0.0f, -0.03f, 0}, {0.4f, 0.02f, 0}};
  EXPECT_NEAR(ChainPenetration(w, chain, &where), 0.03f, 1e-4f);
  EXPECT_EQ(where, 2);  // joint 1
  // Lying 10 mm above the floor: nothing inside.
  chain = {{-0.4f, 0.01f, 0}, {0.4f, 0.01f, 0}, {0.4f, 0.5f, 0}};
  EXPECT_EQ(ChainPenetration(w, chain, &where), 0.0f);
  EXPECT_EQ(where, -1);
}

TEST(RigMetrics, BoneSamplesCatchADipBetweenJointsAboveTheGround) {
  // A thin wall 10 cm thick (x in [-0.05, 0.05]) up to 1 m: a bone from x = -0.3 to x = 0.3 at
  // y = 0.5 crosses it with both joints outside; the middle sample is 50 mm from the faces.
  std::vector<glm::vec3> p;
  std::vector<uint32_t> idx;
  AddBox({-0.05f, 0, -1}, {0.05f, 1, 1}, &p, &idx);
  CollisionWorld w;
  w.Build(p, idx);
  const std::vector<glm::vec3> chain = {{-0.3f, 0.5f, 0}, {0.3f, 0.5f, 0}, {0.3f, 0.1f, 0}};
  int where = -1;
  const float d = ChainPenetration(w, chain, &where);
  EXPECT_EQ(where, 1);  // bone 0-1
  EXPECT_GT(d, 0.04f);
  EXPECT_LE(d, 0.05f + 1e-5f);
}

TEST(RigMetrics, SlideIsMeasuredWithinEachStance) {
  const CollisionWorld w = Floor();
  std::vector<WalkFrame> frames;
  const glm::vec3 hip(0, 1, 0), knee(0, 0.5f, 0.1f);
  // Stance 1: the foot drifts 0.4 mm then 0.8 mm; swing moves it 30 cm (not a slide); stance 2
  // drifts 2 mm.
  frames.push_back(Frame(0, {hip, knee, {0, 0.05f, 0}}, true));
  frames.push_back(Frame(1, {hip, knee, {0.0004f, 0.05f, 0}}, true));
  frames.push_back(Frame(2, {hip, knee, {0.0008f, 0.05f, 0}}, true));
  frames.push_back(Frame(3, {hip, knee, {0.15f, 0.2f, 0}}, false));
  frames.push_back(Frame(4, {hip, knee, {0.3f, 0.05f, 0}}, true));
  frames.push_back(Frame(5, {hip, knee, {0.3f, 0.05f, 0.002f}}, true));
  const RigMetrics m = MeasureWalk(TwoJointLeg(), w, frames);
  EXPECT_EQ(m.frames, 6);
  EXPECT_EQ(m.legs[0].stances, 2);
  EXPECT_NEAR(m.legs[0].max_slide_m, 0.002f, 1e-6f);
  EXPECT_EQ(m.legs[0].max_slide_frame, 5);
  EXPECT_EQ(m.overall.stances, 2);
  EXPECT_EQ(m.overall.max_penetration_m, 0.0f);
  EXPECT_EQ(m.non_finite_frames, 0);
  const std::vector<Bar> bars = EvaluateBars(m);
  for (const Bar& b : bars) {
    if (b.name == "slide") {
      EXPECT_FALSE(b.pass) << b.value;
    }
    if (b.name == "penetration") {
      EXPECT_TRUE(b.pass);
    }
    if (b.name == "aim" || b.name == "grip") {
      EXPECT_FALSE(b.applies);
    }
  }
}

TEST(RigMetrics, WorstPenetrationNamesFrameLegAndJoint) {
  const CollisionWorld w = Floor();
  RigShape shape;
  shape.legs.push_back({"front", {"f_hip", "f_knee", "f_foot"}});
  shape.legs.push_back({"back", {"b_hip", "b_knee", "b_foot"}});
  std::vector<WalkFrame> frames(3);
  for (int f = 0; f < 3; ++f) {
    frames[f].frame = f;
    frames[f].legs.resize(2);
    frames[f].legs[0].joints = {{0, 1, 1}, {0, 0.5f, 1.1f}, {0, 0.05f, 1}};
    frames[f].legs[1].joints = {{0, 1, -1}, {0, 0.5f, -0.9f}, {0, 0.05f, -1}};
  }
  frames[1].legs[1].joints[1].y = -0.012f;  // back knee 12 mm deep
  frames[2].legs[0].joints[2].y = -0.004f;  // front foot 4 mm deep
  const RigMetrics m = MeasureWalk(shape, w, frames);
  EXPECT_NEAR(m.legs[0].max_penetration_m, 0.004f, 1e-5f);
  EXPECT_EQ(m.legs[0].max_penetration_where, "f_foot");
  EXPECT_NEAR(m.overall.max_penetration_m, 0.012f, 1e-5f);
  EXPECT_EQ(m.overall.max_penetration_frame, 1);
  EXPECT_EQ(m.max_penetration_leg, 1);
  EXPECT_EQ(m.overall.max_penetration_where, "b_knee");
  const std::vector<Bar> bars = EvaluateBars(m);
  ASSERT_EQ(bars[0].name, "penetration");
  EXPECT_FALSE(bars[0].pass);
  EXPECT_NEAR(bars[0].value, 12.0f, 0.01f);
}

TEST(RigMetrics, FootAngleCountsOnlyPlantedFramesOnRamps) {
  // A 20 degree ramp rising toward +Z (a wedge, closed) beside flat ground.
  std::vector<glm::vec3> p;
  std::vector<uint32_t> idx;
  AddBox({-10, -1, -10}, {10, 0, 10}, &p, &idx);
  const float t = std::tan(glm::radians(20.0f));
  const uint32_t b = static_cast<uint32_t>(p.size());
  // Ramp top face from (x, 0, 0) to (x, 2t, 2): two triangles facing up the slope.
  p.insert(p.end(), {{-1, 0, 0}, {1, 0, 0}, {1, 2 * t, 2}, {-1, 2 * t, 2}});
  idx.insert(idx.end(), {b, b + 2, b + 1, b, b + 3, b + 2});
  CollisionWorld w;
  w.Build(p, idx);

  RigShape shape = TwoJointLeg();
  std::vector<WalkFrame> frames;
  const glm::vec3 on_ramp(0, t + 0.05f, 1);  // above the ramp's middle
  const glm::vec3 flat(5, 0.05f, 5);
  auto frame = [&](int f, glm::vec3 foot, bool planted, glm::vec3 up) {
    WalkFrame wf =
        Frame(f, {foot + glm::vec3(0, 0.9f, 0), foot + glm::vec3(0, 0.5f, 0.1f), foot}, planted);
    wf.legs[0].foot_up = glm::normalize(up);
    return wf;
  };
  // Foot up +Y on the ramp: 20 degrees off its normal. Tilted 15 degrees toward the slope: 5.
  // Swinging over the ramp: not counted. Planted on flat ground, tilted: not on a ramp.
  frames.push_back(frame(0, on_ramp, true, {0, 1, 0}));
  frames.push_back(
      frame(1, on_ramp, true, {0, std::cos(glm::radians(15.0f)), -std::sin(glm::radians(15.0f))}));
  frames.push_back(frame(2, on_ramp, false, {1, 0, 0}));
  frames.push_back(frame(3, flat, true, {0, 1, 1}));
  std::vector<std::vector<LegFrameMeasure>> per_frame;
  const RigMetrics m = MeasureWalk(shape, w, frames, &per_frame);
  EXPECT_EQ(m.legs[0].ramp_planted_frames, 2);
  EXPECT_NEAR(glm::degrees(m.legs[0].max_ramp_foot_angle_rad), 20.0f, 0.01f);
  EXPECT_EQ(m.legs[0].max_ramp_foot_angle_frame, 0);
  ASSERT_EQ(per_frame.size(), 4u);
  EXPECT_TRUE(per_frame[1][0].on_ramp);
  EXPECT_NEAR(glm::degrees(per_frame[1][0].foot_angle_rad), 5.0f, 0.01f);
  EXPECT_FALSE(per_frame[2][0].on_ramp);
  EXPECT_FALSE(per_frame[3][0].on_ramp);
  EXPECT_NEAR(glm::degrees(per_frame[3][0].foot_angle_rad), 45.0f, 0.01f);
  const std::vector<Bar> bars = EvaluateBars(m);
  for (const Bar& bar : bars) {
    if (bar.name == "foot_angle") {
      EXPECT_FALSE(bar.pass) << bar.value;
    }
  }
}

TEST(RigMetrics, GripCountsOnlyWhereReachableAndAimWhenAiming) {
  const CollisionWorld w = Floor();
  RigShape shape = TwoJointLeg();
  shape.has_muzzle = true;
  shape.has_support_arm = true;
  shape.support_length_m = 0.5f;
  std::vector<WalkFrame> frames;
  for (int f = 0; f < 4; ++f)
    frames.push_back(Frame(f, {{0, 1, 0}, {0, 0.5f, 0.1f}, {0, 0.05f, 0}}, true));
  frames[0].support_held = true;  // reachable, 3 mm off
  frames[0].grip_reach_m = 0.4f;
  frames[0].grip_error_m = 0.003f;
  frames[1].support_held = true;  // out of reach, 40 mm off: not a grip failure
  frames[1].grip_reach_m = 0.6f;
  frames[1].grip_error_m = 0.04f;
  frames[2].support_held = false;  // not held: not counted
  frames[2].grip_reach_m = 0.1f;
  frames[2].grip_error_m = 0.5f;
  frames[0].aiming = frames[1].aiming = true;
  frames[0].aim_error_rad = glm::radians(0.05f);
  frames[3].aim_error_rad = glm::radians(3.0f);  // not aiming
  const RigMetrics m = MeasureWalk(shape, w, frames);
  EXPECT_EQ(m.held_frames, 2);
  EXPECT_EQ(m.reachable_frames, 1);
  EXPECT_NEAR(m.max_grip_reachable_m, 0.003f, 1e-7f);
  EXPECT_NEAR(m.max_grip_m, 0.04f, 1e-7f);
  EXPECT_EQ(m.aiming_frames, 2);
  EXPECT_NEAR(glm::degrees(m.max_aim_rad), 0.05f, 1e-4f);
  for (const Bar& b : EvaluateBars(m)) {
    if (b.name == "grip" || b.name == "aim") {
      EXPECT_TRUE(b.applies) << b.name;
      EXPECT_TRUE(b.pass) << b.name;
    }
  }
}

TEST(RigMetrics, NonFiniteFramesAreCountedAndSkipped) {
  const CollisionWorld w = Floor();
  std::vector<WalkFrame> frames;
  frames.push_back(Frame(0, {{0, 1, 0}, {0, 0.5f, 0.1f}, {0, 0.05f, 0}}, true));
  frames.push_back(Frame(1, {{0, 1, 0}, {0, NAN, 0.1f}, {0, -0.3f, 0}}, true));
  frames.push_back(Frame(2, {{0, 1, 0}, {0, 0.5f, 0.1f}}, true));  // a joint short
  frames.push_back(Frame(3, {{0, 1, 0}, {0, 0.5f, 0.1f}, {0, 0.05f, 0}}, true));
  frames[3].finite = false;
  const RigMetrics m = MeasureWalk(TwoJointLeg(), w, frames);
  EXPECT_EQ(m.non_finite_frames, 3);
  EXPECT_EQ(m.overall.max_penetration_m, 0.0f);
  const std::vector<Bar> bars = EvaluateBars(m);
  EXPECT_FALSE(bars.back().pass);
  EXPECT_EQ(bars.back().name, "non_finite");
}

TEST(RigMetrics, RollBarIsStrictAndTheReportSaysWhichBarsFailed) {
  RigMetrics m;
  m.legs.resize(1);
  m.legs[0].name = "leg";
  m.max_roll_rad = glm::radians(0.1f);
  std::vector<Bar> bars = EvaluateBars(m);
  ASSERT_EQ(bars[2].name, "roll");
  EXPECT_FALSE(bars[2].pass);  // < 0.1 deg, so exactly 0.1 misses
  const auto j = ReportJson({"p.rig.json", "m.gltf", "l.gltf"}, m, bars);
  EXPECT_FALSE(j["pass"].get<bool>());
  EXPECT_EQ(j["failed"].size(), 1u);
  EXPECT_EQ(j["failed"][0], "roll");
  EXPECT_TRUE(j["aim"].is_null());
  const std::string text = FormatReportText({"p.rig.json", "m.gltf", "l.gltf"}, m, bars);
  EXPECT_NE(text.find("roll        FAIL"), std::string::npos) << text;
}

// ---- Every committed rig over the arena ---------------------------------------------------

std::vector<fs::path> CommittedRigs() {
  std::vector<fs::path> rigs;
  for (const auto& e :
       fs::directory_iterator(std::string(HOWL_SOURCE_DIR) + "/assets/characters")) {
    const std::string name = e.path().filename().string();
    if (name.size() > 9 && name.ends_with(".rig.json")) rigs.push_back(e.path());
  }
  std::sort(rigs.begin(), rigs.end());
  return rigs;
}

class ArenaWalk : public ::testing::TestWithParam<std::string> {};

TEST_P(ArenaWalk, MeetsTheRigBars) {
  const fs::path profile = GetParam();
  const std::string name = profile.filename().string().substr(
      0, profile.filename().string().size() - std::string(".rig.json").size());
  const std::string source = HOWL_SOURCE_DIR;
  Level level;
  std::string error;
  ASSERT_TRUE(LoadLevel(source + "/assets/levels/arena.gltf", &level, &error)) << error;
  CollisionWorld world;
  world.Build(level.positions, level.indices);
  CharacterRig rig;
  ASSERT_TRUE(CharacterRig::Load(profile.string(), &rig, &error)) << error;

  const ScriptedWalk walk = ArenaWalkScript();
  ASSERT_EQ(walk.frames, 10000);
  std::vector<WalkFrame> frames;
  ASSERT_TRUE(RunScriptedWalk(rig, world, walk, &frames, &error)) << error;
  ASSERT_EQ(frames.size(), 10000u);
  const RigShape shape = ShapeOf(rig);
  const RigMetrics m = MeasureWalk(shape, world, frames);
  const std::vector<Bar> bars = EvaluateBars(m);
  std::printf("%s", FormatReportText({profile.string(), rig.profile().model_path,
                                      source + "/assets/levels/arena.gltf"},
                                     m, bars)
                        .c_str());

  // The walk really went over the stairs and the ramp, and every leg stepped.
  float highest_root = 0.0f;
  for (const WalkFrame& f : frames)
    highest_root = std::max(highest_root, f.root.y);
  EXPECT_GT(highest_root, 1.45f);
  for (const LegMetrics& l : m.legs)
    EXPECT_GT(l.stances, 60) << l.name;
  EXPECT_GT(m.overall.ramp_planted_frames, 100);
  // The body follows the ground up onto platform B (1.5 m).
  float highest_pelvis = 0.0f;
  for (const WalkFrame& f : frames)
    highest_pelvis = std::max(highest_pelvis, f.pelvis_y);
  EXPECT_GT(highest_pelvis, 1.5f + rig.pelvis_height() - 0.2f);

  for (const Bar& b : bars) {
    EXPECT_TRUE(b.pass) << name << ": bar '" << b.name << "' missed: " << b.value << " " << b.unit
                        << " (limit " << (b.inclusive ? "<= " : "< ") << b.limit << ")";
  }
}

std::string RigName(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = fs::path(info.param).filename().string();
  n = n.substr(0, n.find('.'));
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

std::vector<std::string> CommittedRigPaths() {
  std::vector<std::string> out;
  for (const fs::path& p : CommittedRigs())
    out.push_back(p.string());
  return out;
}

INSTANTIATE_TEST_SUITE_P(CommittedRigs, ArenaWalk, ::testing::ValuesIn(CommittedRigPaths()),
                         RigName);

}  // namespace
}  // namespace howl
