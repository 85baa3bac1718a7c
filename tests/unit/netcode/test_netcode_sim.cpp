// The netcode, in-process and deterministic: the real server, 16 bots and their sessions over the
// in-memory network with the network simulator's link model (150 ms +-30 ms round trip, 5% loss,
// 1% duplication, 1% reordering in each direction), on a simulated clock. Thousands of shots in
// seconds of CPU, with the same figures on every run and every machine.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "client/local/local_match.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"
#include "tests/unit/netcode/arena_match_test.hpp"

namespace howl {
namespace {

struct Figures {
  uint64_t view_hits = 0;  // shots that hit on the shooter's own view
  uint64_t confirmed = 0;  // of those, resolved as the same hit by the server
  uint64_t shots_fired = 0;
  uint64_t shots_answered = 0;
  uint64_t reconciliations = 0;
  double error_sum_m = 0.0;
  double error_max_m = 0.0;
  uint64_t underruns = 0;
  uint64_t snapshots = 0;
  uint64_t server_shots = 0;
  uint64_t server_snapshot_bytes = 0;
  uint64_t rejected = 0;
  uint64_t upload_bytes = 0;  // every client's inputs and hello, transport payload bytes
  uint32_t rounds = 0;
  uint64_t beams_checked = 0;  // own lasers compared with the server's ray origin
  uint64_t beams_off = 0;      // of those, more than 1 cm off
  double beam_error_max_m = 0.0;
  bool all_connected = true;
  bool pings_complete = true;  // every bot holds a round trip for every player
  bool operator==(const Figures&) const = default;
};

class NetcodeSim : public ArenaMatchTest {
 protected:
  // One match of `seconds` simulated seconds.
  static Figures Play(uint32_t seed, double seconds, int bots, double latency_ms, double jitter_ms,
                      double loss_pct, int tick_rate = 60, int snapshot_rate = 30) {
    LocalMatchConfig config;
    config.server.tick_rate = tick_rate;
    config.server.snapshot_rate = snapshot_rate;
    config.server.level_path = level_path_;
    config.server.log_to_stdout = false;
    config.server.max_players = static_cast<size_t>(bots);
    config.server.max_per_address = 0;
    config.server.intermission_s = 0.5;
    config.bots = bots;
    config.seed = seed;
    // The top skill: thousands of shots that mostly hit, so hit agreement is judged over many
    // hits, on moving targets and players, at the full rate the server allows.
    config.bot_options.skill = 1.0f;
    config.bot_connect.measure_hit_agreement = true;
    Impairment link;
    link.latency_ms = latency_ms;
    link.jitter_ms = jitter_ms;
    link.loss_pct = loss_pct;
    link.dup_pct = loss_pct > 0.0 ? 1.0 : 0.0;
    link.reorder_pct = loss_pct > 0.0 ? 1.0 : 0.0;
    config.up = link;
    config.down = link;
    LocalMatch match;
    std::string error;
    EXPECT_TRUE(match.Start(config, &world_, &level_, 0.0, &error)) << error;
    const int rate = config.server.tick_rate;
    const long steps = static_cast<long>(seconds * rate);
    for (long k = 1; k <= steps; ++k)
      match.Advance(static_cast<double>(k) / rate);
    // Hold fire and play on for two seconds so every shot fired is answered before counting.
    for (auto& bot : match.bots())
      bot->HoldFire();
    for (long k = steps + 1; k <= steps + 2 * rate; ++k)
      match.Advance(static_cast<double>(k) / rate);

    Figures f;
    for (auto& bot : match.bots()) {
      const ClientSession& s = bot->session();
      const SessionStats& st = s.Stats();
      f.all_connected = f.all_connected && s.InMatch() && !bot->Lost();
      f.view_hits += st.client_view_hits;
      f.confirmed += st.client_view_hits_confirmed;
      f.shots_fired += st.shots_fired;
      f.shots_answered += st.shots_server;
      f.reconciliations += st.reconciliations;
      f.error_sum_m += st.prediction_error_sum;
      f.error_max_m = std::max(f.error_max_m, st.prediction_error_max);
      f.underruns += st.interpolation_underruns;
      f.snapshots += st.snapshots;
      f.upload_bytes += st.bytes_out;
      f.pings_complete = f.pings_complete && s.Pings().size() == match.bots().size();
      f.beams_checked += st.beam_origins_checked;
      f.beams_off += st.beam_origins_off;
      f.beam_error_max_m = std::max(f.beam_error_max_m, st.beam_origin_error_max);
    }
    const ServerStats& ss = match.server().Stats();
    f.server_shots = ss.shots;
    f.server_snapshot_bytes = ss.snapshot_bytes;
    for (uint64_t v : ss.violations)
      f.rejected += v;
    f.rounds = match.bots().empty() ? 0 : match.bots().front()->session().LatestFrame().round;
    return f;
  }

  static void Print(const char* label, const Figures& f, double seconds, int bots) {
    std::printf(
        "%s: hit agreement %llu/%llu = %.4f; shots %llu fired, %llu answered, server %llu; "
        "reconciliation error mean %.3f mm max %.1f mm over %llu; underruns %.2f/min per "
        "client; snapshots %llu, %llu payload bytes; %llu bytes up; rejected %llu; round %u; "
        "beam origins %llu (%llu over 1 cm), worst %.2f mm from the server's\n",
        label, static_cast<unsigned long long>(f.confirmed),
        static_cast<unsigned long long>(f.view_hits),
        f.view_hits > 0 ? static_cast<double>(f.confirmed) / static_cast<double>(f.view_hits) : 0.0,
        static_cast<unsigned long long>(f.shots_fired),
        static_cast<unsigned long long>(f.shots_answered),
        static_cast<unsigned long long>(f.server_shots),
        f.reconciliations > 0 ? 1000.0 * f.error_sum_m / static_cast<double>(f.reconciliations)
                              : 0.0,
        1000.0 * f.error_max_m, static_cast<unsigned long long>(f.reconciliations),
        static_cast<double>(f.underruns) / bots / (seconds / 60.0),
        static_cast<unsigned long long>(f.snapshots),
        static_cast<unsigned long long>(f.server_snapshot_bytes),
        static_cast<unsigned long long>(f.upload_bytes),
        static_cast<unsigned long long>(f.rejected), f.rounds,
        static_cast<unsigned long long>(f.beams_checked),
        static_cast<unsigned long long>(f.beams_off), 1000.0 * f.beam_error_max_m);
  }
};

TEST_F(NetcodeSim, SixteenPlayersAtOneFiftyMillisecondsAndFivePercentLoss) {
  // Long enough for 5,000 hits on the shooters' views from bots that react, turn and miss as
  // players do.
  constexpr double kSeconds = 330.0;
  constexpr int kBots = 16;
  const Figures f = Play(5, kSeconds, kBots, 75.0, 15.0, 5.0);
  Print("150 ms +-30 ms, 5% loss, 1% dup, 1% reorder, 16 players", f, kSeconds, kBots);
  EXPECT_TRUE(f.all_connected);
  EXPECT_GE(f.view_hits, 5000u);
  // The figure is deterministic (same seed, same count on every machine), so this bound is
  // checked against one exact number, not a sample: it fails only if the netcode changes.
  EXPECT_GE(static_cast<double>(f.confirmed), 0.995 * static_cast<double>(f.view_hits));
  EXPECT_EQ(f.rejected, 0u) << "honest clients make no violations";
  ASSERT_GT(f.reconciliations, 0u);
  EXPECT_LT(f.error_sum_m / static_cast<double>(f.reconciliations), 0.001);
  // A shooter's laser starts at the gun it predicted: within 1 cm of where the server fired
  // from, unless the shot came while the prediction was off because one of the shooter's inputs
  // was lost in all three packets that carry it (0.05^3 per input at 5% loss; 6 of 5721 shots
  // here). The match is deterministic, so the bound is checked against that one exact number.
  // Others' lasers start at the server's origin itself.
  EXPECT_EQ(f.beams_checked, f.shots_answered);
  EXPECT_LE(static_cast<double>(f.beams_off), 0.002 * static_cast<double>(f.beams_checked));
}

TEST_F(NetcodeSim, SameSeedSameFigures) {
  const Figures a = Play(9, 20.0, 8, 75.0, 15.0, 5.0);
  const Figures b = Play(9, 20.0, 8, 75.0, 15.0, 5.0);
  Print("run 1", a, 20.0, 8);
  Print("run 2", b, 20.0, 8);
  EXPECT_GT(a.view_hits, 0u);
  EXPECT_TRUE(a == b);
  // A different seed is a different match: the figures are not a constant.
  const Figures c = Play(10, 20.0, 8, 75.0, 15.0, 5.0);
  EXPECT_FALSE(a == c);
}

// Every tick rate the server allows (10-240) and snapshot rates from 1 to the tick rate: clients
// tick at the Welcome's rate, so no input is refused, and shots and prediction agree.
TEST_F(NetcodeSim, EveryTickAndSnapshotRatePlays) {
  const int rates[][2] = {{10, 10}, {10, 1}, {30, 30}, {60, 60}, {128, 64}, {240, 240}, {240, 20}};
  for (const auto& [tick_rate, snapshot_rate] : rates) {
    constexpr double kSeconds = 20.0;
    const Figures f = Play(3, kSeconds, 8, 20.0, 5.0, 0.0, tick_rate, snapshot_rate);
    const std::string label =
        std::to_string(tick_rate) + " Hz ticks, " + std::to_string(snapshot_rate) + " Hz snapshots";
    Print(label.c_str(), f, kSeconds, 8);
    EXPECT_TRUE(f.all_connected) << label;
    EXPECT_EQ(f.rejected, 0u) << label;
    EXPECT_GE(f.view_hits, 50u) << label;
    EXPECT_GE(static_cast<double>(f.confirmed), 0.99 * static_cast<double>(f.view_hits)) << label;
    EXPECT_EQ(f.shots_answered, f.shots_fired) << label;
    EXPECT_TRUE(f.pings_complete) << label << ": the scoreboard shows every player's ping";
    // On a clean link every own laser starts within 1 cm of the server's ray origin.
    EXPECT_EQ(f.beams_checked, f.shots_answered) << label;
    EXPECT_LE(f.beam_error_max_m, 0.01) << label;
    ASSERT_GT(f.reconciliations, 0u) << label;
    EXPECT_LT(f.error_sum_m / static_cast<double>(f.reconciliations), 0.001) << label;
    // Remote players run out of snapshots rarely: at most one episode per client every 10 s.
    EXPECT_LE(static_cast<double>(f.underruns), 8.0 * kSeconds / 10.0) << label;
  }
}

}  // namespace
}  // namespace howl
