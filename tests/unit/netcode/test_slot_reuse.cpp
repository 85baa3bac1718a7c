// A slot taken over by a new player: ids are server slots, and a freed slot goes to the next
// player that connects, who spawns at the slot's spawn point. When the player before it left
// near that point (under TickAnimator::kTeleport_m from it), nothing but the snapshot's spawn
// parity (kSnapSpawnParity) tells the two apart. Every client must then show the new player on
// its own feet, with no blend from the old one: neither interpolated between the two places nor
// animated on with the old player's planted feet. Deterministic: the states are computed.
#include <deque>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "client/anim/tick_animator.hpp"
#include "client/core/interpolation.hpp"
#include "common/anim/character.hpp"
#include "common/net/protocol.hpp"
#include "common/net/snapshot_codec.hpp"
#include "tests/unit/netcode/arena_match_test.hpp"

namespace howl {
namespace {

class SlotReuse : public ArenaWolfTest {};

constexpr int kTickRate = 60;

PlayerView Standing(const std::string& name, const glm::vec3& feet, float yaw, bool parity) {
  PlayerView p;
  p.id = 3;
  p.name = name;
  p.position = feet;
  p.yaw = yaw;
  p.aim_point = feet + glm::vec3(0.0f, 1.0f, 0.0f) + YawForward(yaw) * 10.0f;
  p.spawn_parity = parity;
  return p;
}

TEST_F(SlotReuse, TheNewPlayerStandsOnItsOwnFeet) {
  TickAnimator animator(&rig_, &world_);
  const SpawnPoint& spawn = level_.spawns.at(0);
  // The player before walks 2 m from the spawn point and stops, its feet planted there.
  const glm::vec3 velocity = YawForward(spawn.yaw) * 2.0f;
  uint32_t tick = TickAnimator::kSyncTicks;  // a sync boundary: synced at once
  const uint32_t walk_ticks = kTickRate;
  glm::vec3 feet = spawn.position;
  for (uint32_t k = 0; k < walk_ticks + kTickRate; ++k, ++tick) {
    const bool walking = k < walk_ticks;
    if (walking) feet += velocity / static_cast<float>(kTickRate);
    PlayerView p = Standing("before", feet, spawn.yaw, false);
    p.velocity = walking ? velocity : glm::vec3(0.0f);
    WorldView view;
    view.render_tick = tick;
    view.players.push_back(p);
    animator.Step(view, kTickRate);
  }
  ASSERT_LT(glm::length(feet - spawn.position), TickAnimator::kTeleport_m);

  // The next tick the slot holds a new player, at the spawn point.
  WorldView view;
  view.render_tick = tick;
  view.players.push_back(Standing("after", spawn.position, spawn.yaw, true));
  animator.Step(view, kTickRate);
  const AnimatedPlayer* a = animator.Find(3);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->name, "after");
  EXPECT_FALSE(a->fading.has_value()) << "no fade from the player before";
  // Each foot under the new body: within the rig's reach of it, not back where the old player
  // stood 2 m away.
  for (const FootState& f : a->animator.Feet()) {
    const glm::vec3 d = f.position - spawn.position;
    EXPECT_LT(glm::length(glm::vec2(d.x, d.z)), 0.6f)
        << "a foot at " << f.position.x << " " << f.position.z;
  }
  // The player before keeps its own figures; the new one starts its own.
  bool before_kept = false;
  for (const PlayerFidelity& p : animator.Fidelity())
    before_kept = before_kept || p.name == "before";
  EXPECT_TRUE(before_kept);
}

TEST(SlotReuseInterpolation, NoBlendBetweenTwoPlayersOfOneSlot) {
  // Snapshot a: the old player at x = 2 m; snapshot b, two ticks later: the new one at x = 0.
  std::deque<SnapshotFrame> frames(2);
  frames[0].tick = 100;
  frames[1].tick = 102;
  EntityState old_player;
  old_player.id = 3;
  old_player.pos[0] = QuantizeCoord(2.0f);
  EntityState new_player;
  new_player.id = 3;
  new_player.flags = kSnapSpawnParity;
  frames[0].entities.push_back(old_player);
  frames[1].entities.push_back(new_player);
  InterpolationInput in;
  in.frames = &frames;
  in.render_tick = 101.0;
  in.tick_rate = kTickRate;
  in.own_id = kMaxEntityId;
  Interpolator interpolator;
  WorldView view;
  interpolator.Sample(in, &view);
  ASSERT_EQ(view.players.size(), 1u);
  EXPECT_FLOAT_EQ(view.players[0].position.x, 0.0f) << "shown where neither player was";
  EXPECT_TRUE(view.players[0].spawn_parity);

  // The same player in both (the bit unchanged) is blended as ever.
  frames[1].entities[0].flags = 0;
  view.players.clear();
  interpolator.Sample(in, &view);
  ASSERT_EQ(view.players.size(), 1u);
  EXPECT_NEAR(view.players[0].position.x, 1.0f, 0.01f);
}

}  // namespace
}  // namespace howl
