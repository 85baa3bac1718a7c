// Packet loss as the net graph shows it: snapshots missed, from the gaps in the server ticks
// they carry (SessionStats::snapshots_missed), against what arrived. In-process over the
// in-memory network, whose loss is seeded, so each figure is the same on every run.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "client/local/local_match.hpp"
#include "tests/unit/netcode/arena_match_test.hpp"

namespace howl {
namespace {

class SnapshotLoss : public ArenaMatchTest {
 protected:
  // The fraction of snapshots missed by the first of two bots over `seconds`, with `loss_pct`
  // of the server-to-client datagrams dropped.
  static double Measure(double loss_pct, int tick_rate, int snapshot_rate, double seconds,
                        uint64_t* arrived) {
    LocalMatchConfig config;
    config.server.level_path = level_path_;
    config.server.log_to_stdout = false;
    config.server.max_per_address = 0;
    config.server.tick_rate = tick_rate;
    config.server.snapshot_rate = snapshot_rate;
    config.bots = 2;
    config.seed = 3;
    config.down.loss_pct = loss_pct;
    LocalMatch match;
    std::string error;
    EXPECT_TRUE(match.Start(config, &world_, &level_, 0.0, &error)) << error;
    const double fps = 120.0;
    for (long k = 1; k <= static_cast<long>(seconds * fps); ++k)
      match.Advance(static_cast<double>(k) / fps);
    const SessionStats st = match.bots()[0]->session().Stats();
    *arrived = st.snapshots_arrived;
    const double total = static_cast<double>(st.snapshots_arrived + st.snapshots_missed);
    const double measured = total > 0 ? static_cast<double>(st.snapshots_missed) / total : -1.0;
    std::printf("%.0f%% loss at %d/%d Hz: %llu arrived, %llu missed, %.2f%%\n", loss_pct, tick_rate,
                snapshot_rate, static_cast<unsigned long long>(st.snapshots_arrived),
                static_cast<unsigned long long>(st.snapshots_missed), 100.0 * measured);
    return measured;
  }
};

TEST_F(SnapshotLoss, APerfectLinkLosesNothing) {
  uint64_t arrived = 0;
  EXPECT_EQ(Measure(0.0, 60, 30, 20.0, &arrived), 0.0);
  EXPECT_GT(arrived, 550u);                               // about 30 Hz for the 20 s, less the join
  EXPECT_EQ(Measure(0.0, 128, 20, 10.0, &arrived), 0.0);  // rates that do not divide
  EXPECT_GT(arrived, 180u);
}

// 10% of the datagrams down dropped: the measure reads about 10%. Over about 1,800 snapshots,
// a binomial count's standard deviation is 0.7% (sqrt(0.09 / 1800)); the seeded link gives one
// fixed figure, and the bound of 3 points is four of those deviations either side.
TEST_F(SnapshotLoss, TenPercentLossReadsAsTenPercent) {
  uint64_t arrived = 0;
  const double loss = Measure(10.0, 60, 30, 60.0, &arrived);
  EXPECT_GT(arrived, 1500u);
  EXPECT_NEAR(loss, 0.10, 0.03);
}

}  // namespace
}  // namespace howl
