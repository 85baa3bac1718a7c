// The scripted arena walk (stairs, ramp, ledge; forward, strafe, back, stop, pause, turn) over
// 10,000 frames, with the metrics the gait must meet computed from its per-frame record. The CSV
// lands in the test's temp dir; the metrics are printed so they can be quoted.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include <glm/geometric.hpp>

#include "common/anim/gait_walk.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl {
namespace {

namespace fs = std::filesystem;

struct Metrics {
  int frames = 0;
  int stances = 0;
  float max_slide_m = 0.0f;  // worst planted-foot drift within one stance
  float max_penetration_m = 0.0f;
  float max_roll_deg = 0.0f;
  float max_aim_deg = 0.0f;
  int non_finite_frames = 0;
  // Pelvis minus (ground under the root + rest pelvis height), metres, over the frames the
  // capsule stands on the ground (not while it falls off the ledge).
  float pelvis_mean_abs_m = 0.0f;
  float pelvis_max_abs_m = 0.0f;
  float pelvis_min_y = 1e9f, pelvis_max_y = -1e9f;
  int airborne_frames = 0;
};

Metrics Measure(const std::vector<WalkFrame>& frames, float pelvis_rest) {
  Metrics m;
  m.frames = static_cast<int>(frames.size());
  if (frames.empty()) return m;
  const size_t legs = frames[0].feet.size();
  std::vector<glm::vec3> start(legs);
  std::vector<char> planted(legs, 0);
  double pelvis_sum = 0.0;
  int grounded = 0;
  for (const WalkFrame& f : frames) {
    if (!f.finite) ++m.non_finite_frames;
    for (size_t i = 0; i < legs; ++i) {
      if (f.contact[i] && !planted[i]) {
        start[i] = f.feet[i];
        ++m.stances;
      } else if (f.contact[i]) {
        m.max_slide_m = std::max(m.max_slide_m, glm::length(f.feet[i] - start[i]));
      }
      planted[i] = f.contact[i];
      m.max_penetration_m = std::max(m.max_penetration_m, f.penetration[i]);
    }
    m.max_roll_deg = std::max(m.max_roll_deg, f.roll_error_rad * 57.29578f);
    m.max_aim_deg = std::max(m.max_aim_deg, f.aim_error_rad * 57.29578f);
    if (f.root.y - f.ground_y > 0.02f) {
      ++m.airborne_frames;
      continue;
    }
    const float dev = std::abs(f.pelvis_y - (f.ground_y + pelvis_rest));
    pelvis_sum += dev;
    ++grounded;
    m.pelvis_max_abs_m = std::max(m.pelvis_max_abs_m, dev);
    m.pelvis_min_y = std::min(m.pelvis_min_y, f.pelvis_y);
    m.pelvis_max_y = std::max(m.pelvis_max_y, f.pelvis_y);
  }
  m.pelvis_mean_abs_m = static_cast<float>(pelvis_sum / std::max(grounded, 1));
  return m;
}

TEST(GaitWalk, ArenaScriptedWalkMeetsTheGaitBars) {
  const std::string source = HOWL_SOURCE_DIR;
  Level level;
  std::string error;
  ASSERT_TRUE(LoadLevel(source + "/assets/levels/arena.gltf", &level, &error)) << error;
  CollisionWorld world;
  world.Build(level.positions, level.indices);
  CharacterRig rig;
  ASSERT_TRUE(CharacterRig::Load(source + "/assets/characters/wolf.rig.json", &rig, &error))
      << error;

  const fs::path dir = fs::temp_directory_path() / ("howl-gait-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string csv = (dir / "arena_walk.csv").string();
  const ScriptedWalk walk = ArenaWalkScript();
  ASSERT_EQ(walk.frames, 10000);
  std::vector<WalkFrame> frames;
  ASSERT_TRUE(RunScriptedWalk(rig, world, walk, csv, &frames, &error)) << error;
  ASSERT_EQ(frames.size(), 10000u);
  EXPECT_GT(fs::file_size(csv), 100000u);

  const Metrics m = Measure(frames, rig.pelvis_height());
  std::printf(
      "gait walk (%d frames, csv %s):\n"
      "  stances %d, max slide per stance %.3f mm, max penetration %.2f mm\n"
      "  pelvis vs ground+rest (grounded frames; %d airborne): mean |dev| %.3f m, max |dev| "
      "%.3f m, pelvis y %.2f..%.2f m\n"
      "  max roll error %.5f deg, max aim error %.4f deg, non-finite frames %d\n",
      m.frames, csv.c_str(), m.stances, m.max_slide_m * 1e3f, m.max_penetration_m * 1e3f,
      m.airborne_frames, m.pelvis_mean_abs_m, m.pelvis_max_abs_m, m.pelvis_min_y, m.pelvis_max_y,
      m.max_roll_deg, m.max_aim_deg, m.non_finite_frames);

  EXPECT_EQ(m.non_finite_frames, 0);
  EXPECT_GT(m.stances, 300);
  EXPECT_LE(m.max_slide_m, 1e-3f);
  EXPECT_LE(m.max_penetration_m, 1e-2f);
  EXPECT_LT(m.max_roll_deg, 0.1f);
  // The gun arm points at the aim point within a tenth of a degree on every frame.
  EXPECT_LT(m.max_aim_deg, 0.1f);
  // The body follows the ground: up onto both platforms (1.2 m and 1.5 m) and back down, never
  // further from ground + rest height than the gait's body range.
  EXPECT_GT(m.pelvis_max_y, 1.5f + rig.pelvis_height() - 0.2f);
  EXPECT_LT(m.pelvis_min_y, rig.pelvis_height() + 0.05f);
  EXPECT_LT(m.pelvis_mean_abs_m, 0.08f);
  EXPECT_LT(m.pelvis_max_abs_m, rig.profile().gait.max_drop + 0.3f);
  // The walk really went over the stairs and the ramp.
  float highest_root = 0.0f;
  for (const WalkFrame& f : frames)
    highest_root = std::max(highest_root, f.root.y);
  EXPECT_GT(highest_root, 1.45f);
}

}  // namespace
}  // namespace howl
