// Bot skill in the local match (the real server and bots over the in-memory network, on a
// simulated clock): the default bots' round length, the top skill against a low one, the fire
// interval and held fire, and an aim that turns rather than snaps. Every figure comes from a fixed
// seed on a simulated clock, so each run and each machine sees the same match: a bound below is
// checked against one exact number, not a sample, and cannot flake; it fails only if the bots,
// the server or the level change.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "client/local/local_match.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"
#include "tests/unit/netcode/arena_match_test.hpp"

namespace howl {
namespace {

constexpr int kRate = 60;  // server and bot ticks per second

struct Rounds {
  std::vector<double> lengths_s;        // simulated seconds from each round's start to its end
  std::vector<std::vector<int>> score;  // [round][bot] points
  uint64_t shots = 0;                   // every bot's shots the server answered
  uint64_t hits = 0;
  double mean_s() const {
    double sum = 0.0;
    for (double t : lengths_s)
      sum += t;
    return lengths_s.empty() ? 0.0 : sum / static_cast<double>(lengths_s.size());
  }
};

class BotSkillMatch : public ArenaMatchTest {
 protected:
  static LocalMatchConfig Config(const std::vector<BotOptions>& bots, uint32_t seed) {
    LocalMatchConfig config;
    config.server.level_path = level_path_;
    config.server.log_to_stdout = false;
    config.server.max_players = bots.size();
    config.server.max_per_address = 0;
    config.server.intermission_s = 0.5;
    config.bots = static_cast<int>(bots.size());
    config.per_bot_options = bots;
    config.seed = seed;
    return config;
  }

  // Plays until `rounds` rounds have ended or `max_s` simulated seconds have passed.
  static Rounds Play(const std::vector<BotOptions>& bots, uint32_t seed, size_t rounds,
                     double max_s) {
    LocalMatch match;
    std::string error;
    EXPECT_TRUE(match.Start(Config(bots, seed), &world_, &level_, 0.0, &error)) << error;
    Rounds out;
    std::vector<int> totals(bots.size(), 0);
    double round_start_s = 0.0;
    bool playing = true;
    const long steps = static_cast<long>(max_s * kRate);
    for (long k = 1; k <= steps && out.lengths_s.size() < rounds; ++k) {
      const double now = static_cast<double>(k) / kRate;
      match.Advance(now);
      if (!playing && match.server().Phase() == RoundPhase::kPlaying) {
        playing = true;
        round_start_s = now;
      }
      if (match.server().RoundsFinished() > out.lengths_s.size()) {
        playing = false;
        out.lengths_s.push_back(now - round_start_s);
        std::vector<int> points(bots.size(), 0);
        for (const ServerInfo::Player& p : match.server().QueryInfo().player_list) {
          const size_t i = std::stoul(p.name.substr(4));  // "bot-<i>"
          points[i] = p.score - totals[i];
          totals[i] = p.score;
        }
        out.score.push_back(points);
      }
    }
    for (auto& bot : match.bots()) {
      out.shots += bot->session().Stats().shots_server;
      out.hits += bot->session().Stats().hits_server;
    }
    return out;
  }

  static BotOptions Skill(float skill) {
    BotOptions o;
    o.skill = skill;
    return o;
  }

  static void Print(const char* label, const Rounds& r) {
    std::printf("%s: %zu rounds, mean %.1f s (", label, r.lengths_s.size(), r.mean_s());
    for (double t : r.lengths_s)
      std::printf(" %.1f", t);
    std::printf(" ); hits %llu of %llu shots\n", static_cast<unsigned long long>(r.hits),
                static_cast<unsigned long long>(r.shots));
  }
};

// Three bots at the default skill and an idle player (a human who only watches): a round lasts
// one to two minutes, so a human who joins finds targets left to hit. Rounds vary (the last
// targets take finding), so the bound is on the mean over six rounds: one exact number for this
// seed (81.2 s when written).
TEST_F(BotSkillMatch, DefaultSkillRoundsLastOneToTwoMinutes) {
  BotOptions idle;
  idle.idle = true;
  const std::vector<BotOptions> bots = {BotOptions{}, BotOptions{}, BotOptions{}, idle};
  ASSERT_EQ(BotOptions{}.skill, kDefaultBotSkill);
  const Rounds r = Play(bots, 1, 6, 1200.0);
  Print("3 bots at the default skill and an idle player", r);
  ASSERT_EQ(r.lengths_s.size(), 6u);
  EXPECT_GE(r.mean_s(), 60.0);
  EXPECT_LE(r.mean_s(), 120.0);
  // Misses are common at the default: the bots are not aimbots.
  EXPECT_LT(static_cast<double>(r.hits), 0.5 * static_cast<double>(r.shots));
}

// One bot at the top skill against one at 0.3: the top skill scores more in most rounds.
TEST_F(BotSkillMatch, TopSkillBeatsLowSkillMostRounds) {
  const Rounds r = Play({Skill(1.0f), Skill(0.3f)}, 1, 5, 600.0);
  Print("skill 1 against skill 0.3", r);
  ASSERT_EQ(r.score.size(), 5u);
  int strong_wins = 0;
  for (const std::vector<int>& points : r.score) {
    std::printf("  %d - %d\n", points[0], points[1]);
    if (points[0] > points[1]) ++strong_wins;
  }
  EXPECT_GE(strong_wins, 4);
}

// Higher skill clears rounds faster and hits more often (three bots at each level).
TEST_F(BotSkillMatch, HigherSkillIsFasterAndMoreAccurate) {
  const float skills[] = {0.3f, 0.6f, 0.8f, 1.0f};
  double last_mean_s = 1e9;
  double last_hit_rate = 0.0;
  for (float skill : skills) {
    const Rounds r = Play({Skill(skill), Skill(skill), Skill(skill)}, 2, 2, 900.0);
    char label[32];
    std::snprintf(label, sizeof label, "3 bots at skill %.1f", skill);
    Print(label, r);
    ASSERT_EQ(r.lengths_s.size(), 2u) << label;
    ASSERT_GT(r.shots, 0u) << label;
    const double hit_rate = static_cast<double>(r.hits) / static_cast<double>(r.shots);
    EXPECT_LT(r.mean_s(), last_mean_s) << label;
    EXPECT_GT(hit_rate, last_hit_rate) << label;
    last_mean_s = r.mean_s();
    last_hit_rate = hit_rate;
  }
}

// The fire interval also holds the first shot: none before it has passed since joining.
TEST_F(BotSkillMatch, FireIntervalDelaysTheFirstShot) {
  BotOptions o = Skill(1.0f);
  o.fire_interval_s = 20.0;
  LocalMatch match;
  std::string error;
  ASSERT_TRUE(match.Start(Config({o, o, o}, 3), &world_, &level_, 0.0, &error)) << error;
  long k = 1;
  for (; k <= 19 * kRate; ++k)
    match.Advance(static_cast<double>(k) / kRate);
  for (auto& bot : match.bots())
    EXPECT_EQ(bot->session().Stats().shots_fired, 0u);
  EXPECT_EQ(match.server().Stats().shots, 0u);
  for (; k <= 30 * kRate; ++k)
    match.Advance(static_cast<double>(k) / kRate);
  uint64_t fired = 0;
  for (auto& bot : match.bots())
    fired += bot->session().Stats().shots_fired;
  EXPECT_GT(fired, 0u) << "once the interval has passed they fire";
}

// A steering that holds fire (a staged scene's) is obeyed, whatever the brain wants.
TEST_F(BotSkillMatch, SteeringThatHoldsFireIsObeyed) {
  LocalMatch match;
  std::string error;
  ASSERT_TRUE(match.Start(Config({Skill(1.0f), Skill(1.0f)}, 4), &world_, &level_, 0.0, &error))
      << error;
  match.bots()[0]->SetSteering([](const MoveState&, BotCommand* cmd) { cmd->fire = false; });
  for (long k = 1; k <= 20 * kRate; ++k)
    match.Advance(static_cast<double>(k) / kRate);
  EXPECT_EQ(match.bots()[0]->session().Stats().shots_fired, 0u);
  EXPECT_GT(match.bots()[1]->session().Stats().shots_fired, 0u) << "the free bot fires";
}

// Even at the top skill the aim turns at a bounded rate: no tick turns the body (and so the
// aim's yaw) by more than the skill's turn rate allows.
TEST_F(BotSkillMatch, AimTurnsRatherThanSnaps) {
  const float turn_rate = BotSkill::FromLevel(1.0f).turn_rate;  // radians per second
  LocalMatch match;
  std::string error;
  ASSERT_TRUE(match.Start(Config({Skill(1.0f), Skill(1.0f), Skill(1.0f)}, 5), &world_, &level_, 0.0,
                          &error))
      << error;
  std::vector<float> last(match.bots().size(), 0.0f);
  std::vector<bool> seen(match.bots().size(), false);
  float worst = 0.0f;
  uint64_t shots = 0;
  for (long k = 1; k <= 30 * kRate; ++k) {
    match.Advance(static_cast<double>(k) / kRate);
    for (size_t i = 0; i < match.bots().size(); ++i) {
      const ClientSession& s = match.bots()[i]->session();
      if (!s.InMatch()) continue;
      const float yaw = s.PredictedYaw();
      if (seen[i]) worst = std::max(worst, std::fabs(std::remainder(yaw - last[i], 6.2831853f)));
      last[i] = yaw;
      seen[i] = true;
    }
  }
  for (auto& bot : match.bots())
    shots += bot->session().Stats().shots_fired;
  std::printf("largest turn in one tick: %.2f degrees (limit %.2f); %llu shots\n",
              worst * 57.29578f, turn_rate / kRate * 57.29578f,
              static_cast<unsigned long long>(shots));
  EXPECT_GT(shots, 50u) << "the bots aimed and fired, so they turned";
  // The wire's yaw step (1/65536 of a turn) on top of the limit.
  EXPECT_LE(worst, turn_rate / kRate + 1e-3f);
}

// The skill's figures move the right way from 0 to 1, and out-of-range levels are clamped.
TEST(BotSkill, FiguresImproveWithSkill) {
  BotSkill last = BotSkill::FromLevel(0.0f);
  for (int i = 1; i <= 10; ++i) {
    const BotSkill k = BotSkill::FromLevel(static_cast<float>(i) / 10.0f);
    EXPECT_LT(k.reaction_s, last.reaction_s) << i;
    EXPECT_GT(k.turn_rate, last.turn_rate) << i;
    EXPECT_LT(k.acquire_error, last.acquire_error) << i;
    EXPECT_LT(k.error_floor, last.error_floor) << i;
    EXPECT_LT(k.shot_interval_s, last.shot_interval_s) << i;
    EXPECT_GT(k.nearest_chance, last.nearest_chance) << i;
    last = k;
  }
  EXPECT_EQ(BotSkill::FromLevel(2.0f).reaction_s, BotSkill::FromLevel(1.0f).reaction_s);
  EXPECT_EQ(BotSkill::FromLevel(-1.0f).reaction_s, BotSkill::FromLevel(0.0f).reaction_s);
  EXPECT_EQ(BotSkill::FromLevel(NAN).reaction_s, BotSkill::FromLevel(kDefaultBotSkill).reaction_s);
}

}  // namespace
}  // namespace howl
