// A remote player walking across a resync boundary, animated on ticks as every client animates
// it (TickAnimator::Step from the replicated states) on the committed arena with the wolf rig:
// the animation starts over there, planting the feet under the body, and what is shown must
// glide there rather than jump. Deterministic: the states are computed, not sampled.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "client/anim/tick_animator.hpp"
#include "common/anim/character.hpp"
#include "tests/unit/netcode/arena_match_test.hpp"

namespace howl {
namespace {

class ResyncFade : public ArenaWolfTest {};

// Per tick, the farthest any joint of the shown mesh moved beyond the body's own motion, metres:
// each joint where the shown skinning matrices put its bind position.
struct Motion {
  float steady_m = 0.0f;  // walking, before the boundary
  float resync_m = 0.0f;  // from the boundary to the end of the fade
  bool fading_seen = false;
  bool fade_ended = false;
};

Motion WalkAcrossResync(const CharacterRig& rig, const CollisionWorld& world, const Level& level,
                        int tick_rate) {
  TickAnimator animator(&rig, &world);
  const uint32_t resync = TickAnimator::ResyncTicks(tick_rate);
  const uint32_t fade = TickAnimator::FadeTicks(tick_rate);
  // Starts one second before the boundary, on a sync boundary, so the player is synced at once.
  const uint32_t first = (resync - static_cast<uint32_t>(tick_rate)) / TickAnimator::kSyncTicks *
                         TickAnimator::kSyncTicks;
  const SpawnPoint& spawn = level.spawns.at(0);
  const glm::vec3 velocity = YawForward(spawn.yaw) * 2.0f;  // a walk, m/s
  Motion m;
  // Bind-space joint positions: the joint's origin mapped back through its inverse bind.
  std::vector<glm::vec4> joints;
  for (const glm::mat4& inverse_bind : rig.skeleton().inverse_bind)
    joints.push_back(glm::inverse(inverse_bind)[3]);
  std::vector<glm::vec3> last;
  glm::vec3 last_root(0.0f);
  for (uint32_t tick = first; tick <= resync + fade + 4; ++tick) {
    WorldView view;
    view.render_tick = tick;
    PlayerView p;
    p.id = 1;
    p.name = "walker";
    p.position = spawn.position + velocity * (static_cast<float>(tick - first) / tick_rate);
    p.velocity = velocity;
    p.yaw = spawn.yaw;
    p.aim_point = p.position + glm::vec3(0.0f, 1.0f, 0.0f) + YawForward(spawn.yaw) * 10.0f;
    p.grounded = true;
    view.players.push_back(p);
    animator.Step(view, tick_rate);
    const AnimatedPlayer* a = animator.Find(1);
    EXPECT_NE(a, nullptr);
    if (a == nullptr) return m;
    if (tick == resync) m.fading_seen = a->fading.has_value();
    if (tick == resync + fade) m.fade_ended = !a->fading.has_value();
    std::vector<glm::vec3> shown;
    for (size_t j = 0; j < a->current_skin.size() && j < joints.size(); ++j)
      shown.push_back(glm::vec3(a->current_skin[j] * joints[j]));
    if (!last.empty()) {
      const float root_step = glm::length(p.position - last_root);
      float worst = 0.0f;
      for (size_t j = 0; j < shown.size(); ++j)
        worst = std::max(worst, glm::length(shown[j] - last[j]) - root_step);
      // The first half second settles the gait from its planted start.
      if (tick >= first + tick_rate / 2 && tick < resync) m.steady_m = std::max(m.steady_m, worst);
      if (tick >= resync && tick <= resync + fade) m.resync_m = std::max(m.resync_m, worst);
    }
    last = std::move(shown);
    last_root = p.position;
  }
  return m;
}

TEST_F(ResyncFade, StartingOverAtAResyncGlidesInsteadOfJumping) {
  for (const int rate : {60, 128}) {
    const Motion m = WalkAcrossResync(rig_, world_, level_, rate);
    std::printf(
        "%d Hz: largest move beyond the body's in one tick: walking %.1f mm, across the "
        "resync %.1f mm\n",
        rate, 1000.0f * m.steady_m, 1000.0f * m.resync_m);
    EXPECT_TRUE(m.fading_seen);
    EXPECT_TRUE(m.fade_ended);
    ASSERT_GT(m.steady_m, 0.0f);
    // Here: 60 Hz, walking 106 mm and across the resync 82 mm; 128 Hz, 50 mm and 32 mm. Without
    // the fade the feet jump to their new places in one tick: 214 mm at 60 Hz, 197 mm at 128 Hz.
    // Deterministic, so the bound only needs room for changes to the gait.
    EXPECT_LE(m.resync_m, m.steady_m) << rate << " Hz";
  }
}

}  // namespace
}  // namespace howl
