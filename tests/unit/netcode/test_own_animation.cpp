// The local player's own animation against what another client sees of it, in-process and
// deterministic: the real server and two bots over the in-memory network on a simulated clock.
// Bot A animates itself as the graphical client does (OwnAnimator: confirmed ticks, then its
// predicted ones); bot B animates A as a remote player (TickAnimator, at its view time). A's
// confirmed footfalls must be B's; the footfalls A was shown ahead of the server must be them
// too wherever its prediction held.
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "client/anim/own_animator.hpp"
#include "client/local/local_match.hpp"
#include "common/anim/character.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"
#include "tests/unit/netcode/arena_match_test.hpp"

namespace howl {
namespace {

using Falls = std::map<std::pair<uint32_t, uint8_t>, glm::vec3>;  // (tick, leg) -> position

struct Agreement {
  size_t compared = 0;    // footfalls of `reference` inside the ticks both covered
  size_t matched = 0;     // of those, the other has at the same tick and leg within 1 mm
  size_t extra = 0;       // the other's footfalls in that range paired with none of the reference
  size_t within_1cm = 0;  // of those compared, paired with one of the other's (see Compare)
  float worst_m = 0.0f;   // farthest apart of those at the same tick and leg, metres
};

// `reference` against `other`, over the ticks both recorded from the first resync boundary
// on at which both were animating (before it, each started the player on its own boundary).
// Each reference footfall pairs with one of the other's of the same leg within 1 cm, at the same
// tick or up to `tick_slack` ticks from it; a footfall of the other's that pairs with none is
// extra, so one landing reported twice counts.
Agreement Compare(const Falls& reference, const Falls& other, int tick_rate, uint32_t tick_slack) {
  Agreement a;
  if (reference.empty() || other.empty()) return a;
  const uint32_t resync = TickAnimator::ResyncTicks(tick_rate);
  const uint32_t began = std::max(reference.begin()->first.first, other.begin()->first.first);
  const uint32_t first = (began / resync + 1) * resync;
  const uint32_t last = std::min(reference.rbegin()->first.first, other.rbegin()->first.first);
  std::set<Falls::key_type> paired;
  for (const Falls::value_type& fall : reference) {
    const Falls::key_type& key = fall.first;
    const glm::vec3& pos = fall.second;
    if (key.first < first || key.first > last) continue;
    ++a.compared;
    auto it = other.find(key);
    if (it != other.end()) {
      const float d = glm::length(it->second - pos);
      if (d <= 0.001f) ++a.matched;
      a.worst_m = std::max(a.worst_m, d);
    }
    // Pairs this footfall with the other's of the same leg at `tick`, if that one is free and
    // within 1 cm.
    const auto pair_at = [&](uint32_t tick) {
      const Falls::key_type k{tick, key.second};
      const auto o = other.find(k);
      if (o == other.end() || paired.count(k) || glm::length(o->second - pos) > 0.01f) {
        return false;
      }
      paired.insert(k);
      return true;
    };
    for (uint32_t off = 0; off <= tick_slack; ++off) {
      if (pair_at(key.first + off) || (off > 0 && key.first >= off && pair_at(key.first - off))) {
        ++a.within_1cm;
        break;
      }
    }
  }
  for (const auto& [key, pos] : other) {
    if (key.first >= first && key.first <= last && paired.count(key) == 0) ++a.extra;
  }
  return a;
}

struct Result {
  Agreement confirmed;  // A's confirmed footfalls against B's of A
  Agreement shown;      // A's shown footfalls against B's of A
  double prediction_error_max_m = 0.0;
};

class OwnAnimation : public ArenaWolfTest {
 protected:
  static Result Play(double seconds, double latency_ms, double jitter_ms, double loss_pct) {
    LocalMatchConfig config;
    config.server.level_path = level_path_;
    config.server.log_to_stdout = false;
    config.server.max_players = 2;
    config.server.max_per_address = 0;
    config.bots = 2;
    config.seed = 7;
    Impairment link;
    link.latency_ms = latency_ms;
    link.jitter_ms = jitter_ms;
    link.loss_pct = loss_pct;
    config.up = link;
    config.down = link;
    LocalMatch match;
    std::string error;
    EXPECT_TRUE(match.Start(config, &world_, &level_, 0.0, &error)) << error;

    OwnAnimator own(&rig_, &world_);
    own.RecordFootfalls(true);
    TickAnimator watcher(&rig_, &world_);
    watcher.RecordFootfalls(true);
    Falls confirmed, shown, seen;
    const int rate = config.server.tick_rate;
    // A frame rate that is not the tick rate: the result must not depend on it.
    const double fps = 144.0;
    const long frames = static_cast<long>(seconds * fps);
    for (long k = 1; k <= frames; ++k) {
      const double now = static_cast<double>(k) / fps;
      match.Advance(now);
      const ClientSession& a = match.bots()[0]->session();
      const ClientSession& b = match.bots()[1]->session();
      if (!a.InMatch() || !b.InMatch()) continue;
      own.Advance(a);
      const double view_tick = b.EstimatedServerTick(now) - b.InterpolationDelay() * rate;
      if (view_tick > 0.0) watcher.Advance(b, static_cast<uint32_t>(view_tick));
      for (const Footfall& f : own.TakeConfirmedFootfalls())
        confirmed[{f.tick, f.leg}] = f.position;
      for (const Footfall& f : own.TakeShownFootfalls())
        shown[{f.tick, f.leg}] = f.position;
      for (const Footfall& f : watcher.TakeFootfalls()) {
        if (f.player == a.PlayerId()) seen[{f.tick, f.leg}] = f.position;
      }
    }
    Result r;
    r.confirmed = Compare(seen, confirmed, rate, 0);
    // A shown landing may come a tick early: see
    // ShownFootfallsAreWhatOthersSeeWhenThePredictionHolds.
    r.shown = Compare(seen, shown, rate, 1);
    r.prediction_error_max_m = match.bots()[0]->session().Stats().prediction_error_max;
    std::printf(
        "%.0f ms, %.0f%% loss: B saw %zu footfalls of A; A's confirmed match %zu/%zu (%zu extra), "
        "A's shown match %zu/%zu (%zu within 1 cm, %zu extra, worst %.1f mm); worst prediction "
        "error %.1f mm\n",
        2.0 * latency_ms, loss_pct, seen.size(), r.confirmed.matched, r.confirmed.compared,
        r.confirmed.extra, r.shown.matched, r.shown.compared, r.shown.within_1cm, r.shown.extra,
        1000.0 * r.shown.worst_m, 1000.0 * r.prediction_error_max_m);
    return r;
  }
};

// What A animated from its own confirmed states is what B animated of A, footfall for footfall.
TEST_F(OwnAnimation, ConfirmedFootfallsAreWhatOthersSee) {
  const Result r = Play(40.0, 75.0, 15.0, 5.0);
  ASSERT_GT(r.confirmed.compared, 100u);
  EXPECT_EQ(r.confirmed.matched, r.confirmed.compared);
  EXPECT_EQ(r.confirmed.extra, 0u);
}

// With no loss the prediction never errs: every footfall A was shown ahead of the server is one
// B saw, at the tick B saw it land or, for those on a tick past A's last predicted snapshot
// tick, a tick before: A showed that tick from its own state, which B sees interpolated between
// snapshots, so the feet may differ by millimetres and a landing come a tick sooner.
TEST_F(OwnAnimation, ShownFootfallsAreWhatOthersSeeWhenThePredictionHolds) {
  const Result r = Play(40.0, 75.0, 0.0, 0.0);
  ASSERT_GT(r.shown.compared, 100u);
  EXPECT_EQ(r.prediction_error_max_m, 0.0);
  EXPECT_EQ(r.shown.within_1cm, r.shown.compared);
  EXPECT_EQ(r.shown.extra, 0u);
  // Deterministic: 129 of 132 at the same tick here.
  EXPECT_GE(static_cast<double>(r.shown.matched), 0.9 * static_cast<double>(r.shown.compared));
}

// At 150 ms and 5% loss an input now and then reaches the server late, so the server simulates
// it on a later tick than A's prediction numbered it, and A's shown feet are corrected by the
// next snapshot's replay. The simulation is deterministic: 157 of 169 within 1 cm here.
TEST_F(OwnAnimation, ShownFootfallsMostlyHoldUnderLoss) {
  const Result r = Play(40.0, 75.0, 15.0, 5.0);
  ASSERT_GT(r.shown.compared, 100u);
  EXPECT_GE(static_cast<double>(r.shown.within_1cm), 0.85 * static_cast<double>(r.shown.compared));
}

}  // namespace
}  // namespace howl
