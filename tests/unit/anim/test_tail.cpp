// The tail: it keeps its modelled curve at rest, sways and settles after turns and starts, stays
// out of the arena's ground, and gives the same motion at any frame rate. Real rigs from
// assets/characters, the real arena level.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "client/rig/scripted_walk.hpp"
#include "common/anim/character.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"
#include "tests/unit/anim/committed_assets.hpp"
#include "tests/unit/box_mesh.hpp"

namespace howl {
namespace {

const std::string& kSource = anim_test::kSourceDir;
constexpr float kClearanceSlack = 1e-3f;  // metres below the profile's clearance a test allows
constexpr float kSampleSpacing = 0.02f;   // metres between probes along a tail bone

AnimateInput Pose(const glm::vec3& root, float yaw, const glm::vec3& velocity, float dt,
                  const CollisionWorld* world) {
  AnimateInput in;
  in.root_position = root;
  in.yaw = yaw;
  in.velocity = velocity;
  in.aim_point =
      root + glm::vec3(std::sin(yaw), 0.0f, std::cos(yaw)) * 10.0f + glm::vec3(0.0f, 1.4f, 0.0f);
  in.dt = dt;
  in.world = world;
  return in;
}

std::vector<glm::vec3> TailCharacter(const CharacterAnimator& anim) {
  std::vector<glm::vec3> out;
  for (int j : anim.rig().tail()->joints)
    out.push_back(glm::vec3(anim.JointCharacterMatrices()[j][3]));
  return out;
}

std::vector<glm::vec3> TailWorld(const CharacterAnimator& anim) {
  std::vector<glm::vec3> out;
  for (int j : anim.rig().tail()->joints)
    out.push_back(glm::vec3(anim.JointWorldMatrices()[j][3]));
  return out;
}

// Farthest any tail joint is from its bind-pose place, character space metres.
float FromRest(const CharacterAnimator& anim) {
  const CharacterRig& rig = anim.rig();
  const std::vector<glm::vec3> now = TailCharacter(anim);
  float worst = 0.0f;
  for (size_t i = 0; i < now.size(); ++i) {
    const glm::vec3 rest(rig.rest_character()[rig.tail()->joints[i]][3]);
    worst = std::max(worst, glm::length(now[i] - rest));
  }
  return worst;
}

// How far the tail breaks the ground: the deepest any joint or point along a bone (probes at
// most kSampleSpacing apart) lies inside the level, and the least height above the ground
// directly under it. Metres.
struct GroundCheck {
  float depth = 0.0f;
  float lowest = 1e9f;
  glm::vec3 where{0.0f};    // the lowest point, world metres
  glm::vec3 deepest{0.0f};  // the deepest point, world metres
};

void Probe(const CollisionWorld& world, const std::vector<glm::vec3>& joints, GroundCheck* c) {
  auto probe = [&](const glm::vec3& p) {
    const float d = world.PointDepth(p, 0.5f);
    if (d > c->depth) {
      c->depth = d;
      c->deepest = p;
    }
    RayHit hit;
    if (world.Raycast(p, glm::vec3(0, -1, 0), 5.0f, &hit) && hit.distance < c->lowest) {
      c->lowest = hit.distance;
      c->where = p;
    }
  };
  for (size_t i = 0; i < joints.size(); ++i) {
    probe(joints[i]);
    if (i + 1 == joints.size()) break;
    const int n =
        static_cast<int>(std::ceil(glm::length(joints[i + 1] - joints[i]) / kSampleSpacing));
    for (int k = 1; k < n; ++k)
      probe(joints[i] + (joints[i + 1] - joints[i]) * (static_cast<float>(k) / n));
  }
}

class EveryTail : public ::testing::TestWithParam<std::string> {};

// Standing still for five seconds, on the flat floor and with no world: after the first two
// seconds every tail joint stays within 2 cm of its bind pose (gravity's sag is gravity /
// stiffness per joint, under 2 mm).
TEST_P(EveryTail, KeepsItsModelledCurveAtRest) {
  const CharacterRig& rig = anim_test::CommittedRig(GetParam());
  ASSERT_NE(rig.tail(), nullptr);
  CollisionWorld floor;
  floor.Build({{-50, 0, -50}, {50, 0, -50}, {50, 0, 50}, {-50, 0, 50}}, {0, 2, 1, 0, 3, 2});
  const CollisionWorld* worlds[] = {nullptr, &floor};
  for (const CollisionWorld* world : worlds) {
    CharacterAnimator anim(&rig);
    float worst = 0.0f;
    for (int f = 0; f < 300; ++f) {
      ASSERT_TRUE(anim.Update(Pose({0, 0, 0}, 0.0f, {0, 0, 0}, 1.0f / 60.0f, world)));
      if (f >= 120) worst = std::max(worst, FromRest(anim));
    }
    std::printf("%s %s: worst tail joint from its bind pose at rest %.1f mm\n", GetParam().c_str(),
                world ? "floor" : "no world", worst * 1e3f);
    EXPECT_LE(worst, 0.02f);
    EXPECT_LT(MaxRollError(rig, anim.JointCharacterMatrices()), glm::radians(0.1f));
  }
}

// How the tail carries itself in the body's frame (character space, facing +Z): how far the tip
// is behind the tail's root and how far below it, metres.
struct Carriage {
  float behind = 0.0f;
  float drop = 0.0f;
};

Carriage Carried(const std::vector<glm::vec3>& tail) {
  return {tail.front().z - tail.back().z, tail.front().y - tail.back().y};
}

float ChainLength(const std::vector<glm::vec3>& tail) {
  float length = 0.0f;
  for (size_t i = 1; i < tail.size(); ++i)
    length += glm::length(tail[i] - tail[i - 1]);
  return length;
}

// Standing for 2 s, then walking at 1.5 m/s and running at 5 m/s for 3 s each on a flat floor:
// from 2 s into each, the tip stays behind the root by at least half the tail's length and
// below it by at most the bind pose's drop plus 5 cm. A tail is carried out behind, not hung.
TEST_P(EveryTail, IsCarriedOutBehindStandingWalkingAndRunning) {
  const CharacterRig& rig = anim_test::CommittedRig(GetParam());
  ASSERT_NE(rig.tail(), nullptr);
  std::vector<glm::vec3> bind;
  for (int j : rig.tail()->joints)
    bind.push_back(glm::vec3(rig.rest_character()[j][3]));
  const float length = ChainLength(bind);
  const Carriage rest = Carried(bind);
  CollisionWorld floor;
  floor.Build({{-50, 0, -50}, {50, 0, -50}, {50, 0, 50}, {-50, 0, 50}}, {0, 2, 1, 0, 3, 2});
  const float dt = 1.0f / 60.0f;
  for (float speed : {0.0f, 1.5f, 5.0f}) {
    CharacterAnimator anim(&rig);
    glm::vec3 root(0.0f, 0.0f, -40.0f);
    Carriage worst{1e9f, -1e9f};
    for (int f = 0; f < 240; ++f) {
      const glm::vec3 v(0.0f, 0.0f, speed);
      root += v * dt;
      ASSERT_TRUE(anim.Update(Pose(root, 0.0f, v, dt, &floor)));
      if (f < 120) continue;
      const Carriage c = Carried(TailCharacter(anim));
      worst.behind = std::min(worst.behind, c.behind);
      worst.drop = std::max(worst.drop, c.drop);
    }
    std::printf(
        "%s at %.1f m/s: tail %.2f m, tip behind the root %.2f m (bind %.2f), below it "
        "%.2f m (bind %.2f)\n",
        GetParam().c_str(), speed, length, worst.behind, rest.behind, worst.drop, rest.drop);
    EXPECT_GE(worst.behind, 0.5f * length) << speed << " m/s";
    EXPECT_LE(worst.drop, rest.drop + 0.05f) << speed << " m/s";
  }
}

INSTANTIATE_TEST_SUITE_P(Rigs, EveryTail,
                         ::testing::Values("wolf", "quadruped", "badger", "hexapod"));

// The default character's tail is modelled as a wolf carries it: it leaves the rump rising and
// its tip hangs less than a third of its length below its root, so from the camera behind and
// above it reads as a tail held out, not a stick hanging toward the floor.
TEST(Tail, TheWolfsBindPoseRisesFromTheRumpAndCurvesOutBehind) {
  const CharacterRig& rig = anim_test::CommittedRig("wolf");
  ASSERT_NE(rig.tail(), nullptr);
  std::vector<glm::vec3> bind;
  for (int j : rig.tail()->joints)
    bind.push_back(glm::vec3(rig.rest_character()[j][3]));
  ASSERT_GE(bind.size(), 3u);
  const float length = ChainLength(bind);
  const Carriage c = Carried(bind);
  EXPECT_GT(bind[1].y, bind[0].y) << "the first segment rises from the rump";
  EXPECT_LT(c.drop, length / 3.0f);
  EXPECT_GT(c.behind, 0.8f * length);
}

// A quarter turn on the spot in 0.25 s, then standing: the tip is left behind by more than
// 5 cm, then settles back to within 2 cm of its bind pose.
TEST(Tail, SwaysAfterAQuarterTurnAndSettles) {
  CharacterAnimator anim(&anim_test::CommittedRig("wolf"));
  const float dt = 1.0f / 60.0f;
  float swing = 0.0f, after = 0.0f;
  for (int f = 0; f < 420; ++f) {
    const float t = static_cast<float>(f) * dt;
    const float u = std::clamp((t - 1.0f) / 0.25f, 0.0f, 1.0f);
    const float yaw = 1.5707963f * u;
    ASSERT_TRUE(anim.Update(Pose({0, 0, 0}, yaw, {0, 0, 0}, dt, nullptr)));
    if (t >= 1.0f && t < 2.5f) swing = std::max(swing, FromRest(anim));
    if (t >= 5.5f) after = std::max(after, FromRest(anim));
  }
  std::printf("quarter turn: tail swing %.1f cm, after settling %.1f mm\n", swing * 1e2f,
              after * 1e3f);
  EXPECT_GT(swing, 0.05f);
  EXPECT_LE(after, 0.02f);
}

// From standing to a 5 m/s run in 0.2 s, then a stop as sharp: the tail lags each time; while
// running it only bobs a little with the gait, and after stopping it settles.
TEST(Tail, LagsAfterASharpStartAndStop) {
  CharacterAnimator anim(&anim_test::CommittedRig("wolf"));
  const float dt = 1.0f / 60.0f;
  glm::vec3 root(0.0f);
  float start = 0.0f, steady = 0.0f, stop = 0.0f, after = 0.0f;
  for (int f = 0; f < 600; ++f) {
    const float t = static_cast<float>(f) * dt;
    const float speed = 5.0f * std::clamp((t - 1.0f) / 0.2f, 0.0f, 1.0f) *
                        std::clamp((5.2f - t) / 0.2f, 0.0f, 1.0f);
    const glm::vec3 v(0.0f, 0.0f, speed);
    root += v * dt;
    ASSERT_TRUE(anim.Update(Pose(root, 0.0f, v, dt, nullptr)));
    if (t >= 1.0f && t < 2.0f) start = std::max(start, FromRest(anim));
    if (t >= 4.0f && t < 5.0f) steady = std::max(steady, FromRest(anim));
    if (t >= 5.0f && t < 6.0f) stop = std::max(stop, FromRest(anim));
    if (t >= 9.0f) after = std::max(after, FromRest(anim));
  }
  std::printf("start %.1f cm, steady run %.1f mm, stop %.1f cm, after %.1f mm\n", start * 1e2f,
              steady * 1e3f, stop * 1e2f, after * 1e3f);
  EXPECT_GT(start, 0.05f);
  EXPECT_GT(stop, 0.05f);
  EXPECT_LE(steady, 0.05f);
  EXPECT_LE(after, 0.02f);
}

class TailInTheArena : public ::testing::TestWithParam<std::string> {};

// The scripted arena walk (stairs, the ledge, the ramps, turns): no tail joint or point along a
// tail bone is ever inside the level or closer to the ground under it than the clearance.
TEST_P(TailInTheArena, NeverEntersTheGround) {
  const CharacterRig& rig = anim_test::CommittedRig(GetParam());
  std::vector<WalkFrame> frames;
  std::string error;
  ASSERT_TRUE(RunScriptedWalk(rig, anim_test::ArenaWorld(), ArenaWalkScript(), &frames, &error))
      << error;
  ASSERT_EQ(frames.size(), 10000u);
  GroundCheck all;
  int lowest_frame = -1, deepest_frame = -1;
  for (const WalkFrame& f : frames) {
    ASSERT_EQ(f.tail.size(), rig.tail()->joints.size());
    const float lowest = all.lowest, depth = all.depth;
    Probe(anim_test::ArenaWorld(), f.tail, &all);
    if (all.lowest < lowest) lowest_frame = f.frame;
    if (all.depth > depth) deepest_frame = f.frame;
  }
  const float clearance = rig.profile().tail.clearance;
  std::printf(
      "%s: deepest tail point %.2f mm (frame %d at %.2f %.2f %.2f); lowest %.1f mm above "
      "the ground (frame %d)\n",
      GetParam().c_str(), all.depth * 1e3f, deepest_frame, all.deepest.x, all.deepest.y,
      all.deepest.z, all.lowest * 1e3f, lowest_frame);
  if (deepest_frame >= 0) {
    const WalkFrame& f = frames[deepest_frame];
    std::printf("  root (%.2f %.2f %.2f), ground %.2f\n", f.root.x, f.root.y, f.root.z, f.ground_y);
  }
  EXPECT_LE(all.depth, 0.0f);
  EXPECT_GE(all.lowest, clearance - kClearanceSlack)
      << "at (" << all.where.x << ", " << all.where.y << ", " << all.where.z << ")";
}

INSTANTIATE_TEST_SUITE_P(Rigs, TailInTheArena, ::testing::Values("wolf", "quadruped"));

// Backed up against a 0.7 m step whose top is higher than the tail's rest tip, standing at the
// foot of stairs that climb behind it (0.25 m rises, 0.3 m runs), and backed up against a wall
// taller than the body, while the hips wag: the tail lies over the step and the treads and
// along the wall, never in them.
TEST(Tail, RestsOverAStepAndStairsBehind) {
  const CharacterRig& rig = anim_test::CommittedRig("wolf");
  struct Box {
    glm::vec3 lo, hi;
  };
  std::vector<Box> stairs;
  for (int k = 1; k <= 4; ++k) {
    const float front = -0.4f - 0.3f * static_cast<float>(k - 1);
    stairs.push_back({{-2, 0, k == 4 ? -3.0f : front - 0.3f}, {2, 0.25f * k, front}});
  }
  const std::pair<const char*, std::vector<Box>> cases[] = {
      {"step behind", {{{-2, 0, -3}, {2, 0.7f, -0.45f}}}},
      {"stairs behind", stairs},
      {"wall behind", {{{-2, 0, -3}, {2, 2.5f, -0.45f}}}},
  };
  for (const auto& [name, boxes] : cases) {
    std::vector<glm::vec3> pos;
    std::vector<uint32_t> idx;
    AddBox({-10, -2, -10}, {10, 0, 10}, &pos, &idx);
    for (const Box& b : boxes)
      AddBox(b.lo, b.hi, &pos, &idx);
    CollisionWorld world;
    world.Build(pos, idx);
    CharacterAnimator anim(&rig);
    GroundCheck check;
    float lifted = 0.0f;
    for (int f = 0; f < 300; ++f) {
      const float yaw = 0.5f * std::sin(static_cast<float>(f) * 0.06f);
      ASSERT_TRUE(anim.Update(Pose({0, 0, 0}, yaw, {0, 0, 0}, 1.0f / 60.0f, &world)));
      Probe(world, TailWorld(anim), &check);
      lifted = std::max(lifted, FromRest(anim));
    }
    std::printf("%s: deepest %.2f mm, lowest %.1f mm above the ground, lifted up to %.1f cm\n",
                name, check.depth * 1e3f, check.lowest * 1e3f, lifted * 1e2f);
    EXPECT_LE(check.depth, 0.0f) << name;
    EXPECT_GE(check.lowest, rig.profile().tail.clearance - kClearanceSlack) << name;
    EXPECT_GT(lifted, 0.03f) << name;  // the ground really was in the rest tail's way
  }
}

// The tail job alone under a scripted body (a walk that speeds up, turns and stops over flat
// ground), animated at 30, 60, 144 and 1000 fps: the joints agree within 1 mm at the times every
// rate reaches.
struct Scripted {
  glm::vec3 position;
  float yaw;
};

Scripted BodyAt(double t) {
  // Smooth in time (its second derivative is continuous), so each frame rate samples the same
  // path.
  const double s = t < 1.0 ? 0.0 : (t < 2.0 ? 0.5 * (t - 1.0) * (t - 1.0) : (t - 1.5));
  const double yaw = 0.8 * std::sin(1.3 * t) + 0.3 * std::sin(3.1 * t);
  return {glm::vec3(static_cast<float>(2.0 * std::sin(0.5 * s)), 0.0f, static_cast<float>(2.5 * s)),
          static_cast<float>(yaw)};
}

std::vector<glm::vec3> RestOf(const CharacterRig& rig) {
  std::vector<glm::vec3> rest;
  for (int j : rig.tail()->joints)
    rest.push_back(glm::vec3(rig.rest_character()[j][3]));
  return rest;
}

glm::mat4 BodyMatrix(const Scripted& b) {
  return glm::rotate(glm::translate(glm::mat4(1.0f), b.position), b.yaw, glm::vec3(0, 1, 0));
}

TEST(Tail, SameMotionAtEveryFrameRate) {
  const CharacterRig& rig = anim_test::CommittedRig("wolf");
  const std::vector<glm::vec3> rest = RestOf(rig);
  const int rates[] = {30, 60, 144, 1000};
  const int seconds = 6;
  std::vector<std::vector<glm::vec3>> at[4];  // per rate, per whole second, the joints
  for (int r = 0; r < 4; ++r) {
    TailState state;
    std::vector<glm::vec3> out(rest.size());
    for (int f = 0; f <= rates[r] * seconds; ++f) {
      const double t = static_cast<double>(f) / rates[r];
      TailJob job;
      job.profile = &rig.profile().tail;
      job.state = &state;
      job.rest = rest;
      job.body = BodyMatrix(BodyAt(t));
      job.floor_height = 0.0f;
      job.dt = f == 0 ? 0.0f : 1.0f / static_cast<float>(rates[r]);
      job.out = out;
      ASSERT_TRUE(job.Run());
      if (f % rates[r] == 0) at[r].push_back(out);
    }
  }
  float worst = 0.0f, motion = 0.0f;
  for (int r = 0; r < 3; ++r) {
    for (size_t s = 1; s < at[r].size(); ++s) {
      for (size_t i = 0; i < rest.size(); ++i) {
        worst = std::max(worst, glm::length(at[r][s][i] - at[3][s][i]));
        const glm::vec3 rest_world = glm::vec3(BodyMatrix(BodyAt(s)) * glm::vec4(rest[i], 1));
        motion = std::max(motion, glm::length(at[3][s][i] - rest_world));
      }
    }
  }
  std::printf("frame rates: worst disagreement %.3f mm; the tail is up to %.1f cm off its rest\n",
              worst * 1e3f, motion * 1e2f);
  EXPECT_LE(worst, 1e-3f);
  EXPECT_GT(motion, 0.02f);  // the motion really bent the tail
}

// Frame times from none to one-second hitches, at random, while the body runs in circles:
// every joint stays finite, within its bone length of its parent, and near its rest place;
// after the body stops the tail settles to rest.
TEST(Tail, StaysWholeUnderFrameTimeJitter) {
  const CharacterRig& rig = anim_test::CommittedRig("wolf");
  const std::vector<glm::vec3> rest = RestOf(rig);
  const TailProfile& tp = rig.profile().tail;
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> log_dt(std::log(0.001f), std::log(1.0f));
  std::uniform_int_distribution<int> zero(0, 9);
  TailState state;
  std::vector<glm::vec3> out(rest.size());
  double t = 0.0;
  float worst_length = 0.0f, worst_off = 0.0f;
  for (int i = 0; i < 4000; ++i) {
    const float dt = zero(rng) == 0 ? 0.0f : std::exp(log_dt(rng));
    t += dt;
    const float a = static_cast<float>(t) * 2.0f;
    const glm::mat4 body = glm::rotate(
        glm::translate(glm::mat4(1.0f), glm::vec3(std::cos(a) * 3.0f, 0.0f, std::sin(a) * 3.0f)),
        -a, glm::vec3(0, 1, 0));
    TailJob job;
    job.profile = &tp;
    job.state = &state;
    job.rest = rest;
    job.body = body;
    job.floor_height = 0.0f;
    job.dt = dt;
    job.out = out;
    ASSERT_TRUE(job.Run());
    for (size_t j = 0; j < out.size(); ++j) {
      ASSERT_TRUE(std::isfinite(out[j].x + out[j].y + out[j].z)) << "run " << i;
      worst_off =
          std::max(worst_off, glm::length(out[j] - glm::vec3(body * glm::vec4(rest[j], 1.0f))));
      if (j == 0) continue;
      const float want = glm::length(rest[j] - rest[j - 1]);
      worst_length = std::max(worst_length, std::abs(glm::length(out[j] - out[j - 1]) - want));
    }
  }
  std::printf("jitter: worst bone length error %.3f mm, worst joint off its rest %.1f cm\n",
              worst_length * 1e3f, worst_off * 1e2f);
  EXPECT_LE(worst_length, 1e-4f);
  // Each joint is at most max_deflection from its place beside its parent, so the tip at most
  // that many times over.
  EXPECT_LE(worst_off, tp.max_deflection * static_cast<float>(rest.size() - 1) + 1e-3f);
  const glm::mat4 still = glm::translate(glm::mat4(1.0f), glm::vec3(1, 0, 1));
  for (int i = 0; i < 300; ++i) {
    TailJob job;
    job.profile = &tp;
    job.state = &state;
    job.rest = rest;
    job.body = still;
    job.dt = 1.0f / 60.0f;
    job.out = out;
    ASSERT_TRUE(job.Run());
  }
  for (size_t j = 0; j < out.size(); ++j)
    EXPECT_LE(glm::length(out[j] - glm::vec3(still * glm::vec4(rest[j], 1.0f))), 0.02f);
}

TEST(Tail, RefusesBadInput) {
  const CharacterRig& rig = anim_test::CommittedRig("wolf");
  const std::vector<glm::vec3> rest = RestOf(rig);
  TailState state;
  std::vector<glm::vec3> out(rest.size()), short_out(1);
  TailJob job;
  job.profile = &rig.profile().tail;
  job.state = &state;
  job.rest = rest;
  job.out = out;
  EXPECT_TRUE(job.Validate());
  job.dt = -1.0f;
  EXPECT_FALSE(job.Run());
  job.dt = NAN;
  EXPECT_FALSE(job.Run());
  job.dt = 0.0f;
  job.body[3].x = INFINITY;
  EXPECT_FALSE(job.Run());
  job.body = glm::mat4(1.0f);
  job.out = short_out;
  EXPECT_FALSE(job.Run());
  EXPECT_FALSE(state.initialized);
}

// The profile's tail block: an unstable sub-step, an out-of-range key and the old key each get
// an error that names the file and the problem.
std::string TailProfileError(const std::string& from, const std::string& to) {
  std::ifstream f(kSource + "/assets/characters/wolf.rig.json");
  std::stringstream ss;
  ss << f.rdbuf();
  std::string text = ss.str();
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  SkinnedModel model;
  std::string error;
  EXPECT_TRUE(LoadSkinnedModel(kSource + "/assets/characters/wolf.gltf", &model, &error));
  CharacterRig rig;
  EXPECT_FALSE(CharacterRig::Build(model, text, "wolf.rig.json", &rig, &error));
  return error;
}

TEST(Tail, ProfileErrorsNameTheProblem) {
  std::string e = TailProfileError("\"clearance\": 0.02", "\"clearance\": 0.02, \"substep\": 0.1");
  EXPECT_NE(e.find("unstable"), std::string::npos) << e;
  EXPECT_NE(e.find("wolf.rig.json"), std::string::npos) << e;
  e = TailProfileError("\"clearance\": 0.02", "\"clearance\": 2.0");
  EXPECT_NE(e.find("'clearance'"), std::string::npos) << e;
  e = TailProfileError("\"clearance\": 0.02", "\"clearance\": 0.02, \"max_stretch\": 0.3");
  EXPECT_NE(e.find("max_deflection"), std::string::npos) << e;
  e = TailProfileError("\"vertical_inertia\": 0.3", "\"vertical_inertia\": -1");
  EXPECT_NE(e.find("'vertical_inertia'"), std::string::npos) << e;
}

}  // namespace
}  // namespace howl
