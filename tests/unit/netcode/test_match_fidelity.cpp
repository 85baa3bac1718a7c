// The animation of a whole match, in-process on simulated time: eight bots at the default skill
// play two minutes on the arena (they run into walls, stop dead and turn on the spot) while an
// idle ninth animates every player as a client does (TickAnimator at its view tick). Every player
// meets the gait bars `howl-rig check` holds a rig to: planted-foot slide <= 1 mm, leg
// penetration <= 10 mm, bone roll < 0.1 degrees, no non-finite tick. The match is deterministic
// (same seed, same Advance() times), so each figure is the same on every run; the real-process
// path (server --record, howl-bot --animate, howl-demo) is integration.demo_match.
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "client/anim/fidelity_report.hpp"
#include "client/anim/tick_animator.hpp"
#include "client/local/local_match.hpp"
#include "tests/unit/netcode/arena_match_test.hpp"

namespace howl {
namespace {

class MatchFidelity : public ArenaWolfTest {};

TEST_F(MatchFidelity, EightBotsForTwoMinutesMeetTheGaitBars) {
  constexpr int kPlayers = 8;
  constexpr double kSeconds = 120.0;
  LocalMatchConfig config;
  config.server.level_path = level_path_;
  config.server.log_to_stdout = false;
  config.server.max_players = kPlayers + 1;
  config.server.max_per_address = 0;
  config.server.intermission_s = 2.0;
  config.bots = kPlayers + 1;
  config.seed = 21;
  config.per_bot_options.resize(kPlayers + 1);
  config.per_bot_options[kPlayers].idle = true;  // the watcher
  LocalMatch match;
  std::string error;
  ASSERT_TRUE(match.Start(config, &world_, &level_, 0.0, &error)) << error;

  TickAnimator watcher(&rig_, &world_);
  watcher.MeasureFidelity(true);
  const double fps = 60.0;
  for (long k = 1; k <= static_cast<long>(kSeconds * fps); ++k) {
    const double now = static_cast<double>(k) / fps;
    match.Advance(now);
    const ClientSession& s = match.bots()[kPlayers]->session();
    if (!s.InMatch()) continue;
    const double view_tick = s.EstimatedServerTick(now) - s.InterpolationDelay() * s.TickRate();
    if (view_tick > 0.0) watcher.Advance(s, static_cast<uint32_t>(view_tick));
  }

  // Without a finished round the match would not have played out what a match holds.
  EXPECT_GE(match.server().RoundsFinished(), 1u);
  const std::vector<PlayerFidelity> players = watcher.Fidelity();
  const nlohmann::json report = FidelityReport(players);
  std::printf("%s\n", FidelitySummary(report["worst"]).c_str());
  EXPECT_EQ(players.size(), static_cast<size_t>(kPlayers));  // every bot but the watcher itself
  for (const PlayerFidelity& p : players) {
    const nlohmann::json f = FidelityJson(p);
    SCOPED_TRACE(p.name + ": " + f.dump());
    EXPECT_GT(p.ticks, 60u * 100u);  // synced for most of the two minutes
    EXPECT_LE(f["slide_max_mm"].get<double>(), 1.0);
    EXPECT_LE(f["penetration_max_mm"].get<double>(), 10.0);
    EXPECT_LT(f["roll_max_deg"].get<double>(), 0.1);
    EXPECT_EQ(f["non_finite_ticks"].get<int>(), 0);
  }
}

}  // namespace
}  // namespace howl
