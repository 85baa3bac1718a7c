// Legs of a character pressed against the arena's walls as a bot presses them: running into a
// platform's side, a cover wall, a pillar's corner, the diagonal cover wall's end and a platform's
// face beside the stairs, then sliding along, stopping dead, turning sharply and running in again,
// at 60 Hz through the real movement (so the capsule stops at the wall and the velocity drops in a
// tick or two). No point of a leg chain (its joints, and points along each bone at most 2 cm apart)
// lies more than 10 mm inside the level's solids, measured deep (a foot put inside a platform
// counts); planted feet do not slide; bones do not roll.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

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

// A wall face of the arena (assets/generators/arena.cpp): a point on it and its outward normal,
// world metres, horizontal.
struct Wall {
  const char* name;
  glm::vec3 point;
  glm::vec3 normal;
};

const Wall kWalls[] = {
    {"platform B's +x side", {-8.0f, 0.0f, 14.5f}, {1.0f, 0.0f, 0.0f}},
    {"cover.02's +x face", {14.15f, 0.0f, -3.0f}, {1.0f, 0.0f, 0.0f}},
    {"pillar.01's +x face, near its -z corner", {6.4f, 0.0f, -5.2f}, {1.0f, 0.0f, 0.0f}},
    {"cover.03's face, near its end", {-3.2f, 0.0f, 10.6f}, {0.70710678f, 0.0f, -0.70710678f}},
    {"platform A's -z face beside the stairs' side", {15.0f, 0.0f, 8.0f}, {0.0f, 0.0f, -1.0f}},
};

// One stretch of a bot's movement relative to the wall: the wished velocity (fractions of full
// speed) into the wall and along it, and the facing (radians from facing away from the wall,
// reached within 0.1 s).
struct Move {
  float duration_s;
  float into, along;
  float facing;
};

const Move kMoves[] = {
    {0.6f, 1.0f, 0.0f, 0.0f},           // backs into the wall at full speed
    {0.7f, 0.3f, 0.9f, 0.0f},           // slides along it
    {0.15f, 0.0f, 0.0f, 0.0f},          // stops dead
    {0.7f, 0.3f, -0.9f, 0.0f},          // slides back
    {0.2f, 0.0f, 0.0f, 0.5f * kPi},     // stops and turns to face along it
    {0.6f, 0.45f, 0.45f, 0.5f * kPi},   // walks in at an angle
    {0.1f, 0.0f, 0.0f, 0.5f * kPi},     // stops
    {0.6f, 0.5f, -0.3f, kPi},           // faces the wall, walks in and along
    {0.3f, -0.8f, 0.0f, kPi},           // steps back from it
    {0.5f, 1.0f, 0.2f, -0.5f * kPi},    // runs in again, turned the other way
    {0.4f, 0.0f, 1.0f, -0.5f * kPi},    // along it
    {0.3f, 0.7f, -0.7f, 0.25f * kPi},   // in and back along
    {0.2f, 0.0f, 0.0f, 0.25f * kPi},    // stops
    {0.5f, 0.44f, 0.0f, 0.75f * kPi},   // creeps in at 2.2 m/s
    {0.5f, 0.0f, -0.44f, 0.75f * kPi},  // and along at 2.2 m/s
};

struct Metrics {
  int frames = 0;
  int stances = 0;
  float penetration_m = 0.0f;
  int pen_frame = -1;
  std::string pen_where;
  float slide_m = 0.0f;
  int slide_frame = -1;
  std::string slide_where;
  float roll_deg = 0.0f;
  int non_finite_frames = 0;
  int pressed_frames = 0;  // the capsule (0.3 m radius) touching its wall
};

float YawOf(const glm::vec3& dir) {
  return std::atan2(dir.x, dir.z);
}

// Deeper than any leg could go: a foot put inside a platform is measured, not missed.
constexpr float kDepthSearch_m = 2.0f;

Metrics AgainstWalls(const CharacterRig& rig) {
  const CollisionWorld& world = anim_test::ArenaWorld();
  const Skeleton& sk = rig.skeleton();
  const size_t legs = rig.legs().size();
  MoveParams params;
  Metrics m;
  int frame = 0;
  for (const Wall& wall : kWalls) {
    const glm::vec3 along(-wall.normal.z, 0.0f, wall.normal.x);
    const float away = YawOf(wall.normal);
    MoveState state;
    state.position = wall.point + wall.normal * 1.2f;
    CharacterAnimator anim(&rig);
    std::vector<glm::vec3> stance_start(legs);
    std::vector<char> was_planted(legs, 0);
    float yaw = away;
    // Twice through, the second time mirrored along the wall.
    for (int pass = 0; pass < 2; ++pass) {
      const float mirror = pass == 0 ? 1.0f : -1.0f;
      for (const Move& mv : kMoves) {
        const float goal = away + mv.facing * mirror;
        const int ticks = static_cast<int>(std::lround(mv.duration_s / params.tick_dt));
        for (int t = 0; t < ticks; ++t, ++frame) {
          float turn = std::remainder(goal - yaw, 2.0f * kPi);
          const float max_turn = kPi * params.tick_dt / 0.1f;
          yaw += std::clamp(turn, -max_turn, max_turn);
          const glm::vec3 wish = -wall.normal * mv.into + along * (mv.along * mirror);
          MoveInput input;
          input.yaw = yaw;
          input.forward = glm::dot(wish, YawForward(yaw));
          input.right = glm::dot(wish, YawRight(yaw));
          SimulateMove(world, params, input, &state);

          AnimateInput in;
          in.root_position = state.position;
          in.yaw = yaw;
          in.velocity = state.velocity;
          in.aim_point = state.position + YawForward(yaw) * 10.0f + glm::vec3(0.0f, 1.4f, 0.0f);
          in.dt = params.tick_dt;
          in.world = &world;
          EXPECT_TRUE(anim.Update(in));
          ++m.frames;
          const float off = glm::dot(state.position - wall.point, wall.normal);
          if (off > 0.0f && off < 0.32f) ++m.pressed_frames;

          const std::span<const glm::mat4> pose = anim.JointWorldMatrices();
          bool finite = true;
          for (const glm::mat4& j : pose)
            finite = finite && Finite(j);
          if (!finite) ++m.non_finite_frames;
          m.roll_deg =
              std::max(m.roll_deg, MaxRollError(rig, anim.JointCharacterMatrices()) * kDeg);
          for (size_t i = 0; i < legs; ++i) {
            const std::vector<int>& joints = rig.legs()[i].joints;
            auto deepest = [&](const glm::vec3& p, const std::string& where) {
              const float d = world.PointDepth(p, kDepthSearch_m);
              if (d > m.penetration_m) {
                m.penetration_m = d;
                m.pen_frame = frame;
                m.pen_where = std::string(wall.name) + ": " + where;
              }
            };
            anim_test::ForEachPointAlongChain(pose, joints, sk.joint_names, 0.02f, deepest);
            const bool planted = anim.Feet()[i].phase == FootPhase::kPlanted;
            const glm::vec3 foot = anim.Debug().feet[i];
            if (planted && (!was_planted[i] || anim.Feet()[i].stance_time == 0.0f)) {
              stance_start[i] = foot;
              ++m.stances;
            } else if (planted) {
              const float slide = glm::length(foot - stance_start[i]);
              if (slide > m.slide_m) {
                m.slide_m = slide;
                m.slide_frame = frame;
                m.slide_where = std::string(wall.name) + ": " + rig.legs()[i].name;
              }
            }
            was_planted[i] = planted;
          }
        }
      }
    }
  }
  return m;
}

void ReportAndCheck(const char* label, const Metrics& m) {
  std::printf(
      "%s against the arena's walls: %d frames (%d pressed against a wall), %d stances\n"
      "  worst penetration %.2f mm (frame %d, %s)\n"
      "  max slide per stance %.3f mm (frame %d, %s), max roll error %.5f deg, non-finite "
      "frames %d\n",
      label, m.frames, m.pressed_frames, m.stances, m.penetration_m * 1e3f, m.pen_frame,
      m.pen_where.c_str(), m.slide_m * 1e3f, m.slide_frame, m.slide_where.c_str(), m.roll_deg,
      m.non_finite_frames);
  // The capsule really pressed against the walls.
  EXPECT_GT(m.pressed_frames, m.frames / 10);
  EXPECT_GT(m.stances, 100);
  EXPECT_LE(m.penetration_m, 0.010f);
  EXPECT_LE(m.slide_m, 0.001f);
  EXPECT_LT(m.roll_deg, 0.1f);
  EXPECT_EQ(m.non_finite_frames, 0);
}

TEST(LegWalls, WolfPressedAgainstTheArenasWalls) {
  const CharacterRig& rig = anim_test::CommittedRig("wolf");
  ReportAndCheck("wolf", AgainstWalls(rig));
}

TEST(LegWalls, QuadrupedPressedAgainstTheArenasWalls) {
  const CharacterRig& rig = anim_test::CommittedRig("quadruped");
  ReportAndCheck("quadruped", AgainstWalls(rig));
}

TEST(LegWalls, BadgerPressedAgainstTheArenasWalls) {
  const CharacterRig& rig = anim_test::CommittedRig("badger");
  ReportAndCheck("badger", AgainstWalls(rig));
}

TEST(LegWalls, HexapodPressedAgainstTheArenasWalls) {
  const CharacterRig& rig = anim_test::CommittedRig("hexapod");
  ReportAndCheck("hexapod", AgainstWalls(rig));
}

}  // namespace
}  // namespace howl
