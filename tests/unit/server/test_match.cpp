#include <gtest/gtest.h>

#include "server/match.hpp"

namespace howl {
namespace {

using Kind = MatchEvent::Kind;

TEST(Match, InactiveTargetScoresOnce) {
  Match m(10, 5.0);
  m.AddPlayer(1);
  m.AddPlayer(2);
  std::vector<MatchEvent> events;
  m.OnTargetHit(1, 3, 0.0, &events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, Kind::kScored);
  EXPECT_TRUE(m.TargetActive(3));
  EXPECT_EQ(m.ScoreOf(1).total, 1);
  events.clear();
  m.OnTargetHit(2, 3, 0.1, &events);  // already active
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(m.ScoreOf(2).total, 0);
  EXPECT_EQ(m.TargetsLeft(), 9u);
}

TEST(Match, TenthTargetEndsRoundThenResetsAfterIntermission) {
  Match m(10, 5.0);
  m.AddPlayer(1);
  std::vector<MatchEvent> events;
  for (size_t t = 0; t < 10; ++t)
    m.OnTargetHit(1, t, 1.0, &events);
  ASSERT_EQ(events.size(), 11u);
  EXPECT_EQ(events.back().kind, Kind::kRoundEnded);
  EXPECT_EQ(m.Phase(), RoundPhase::kIntermission);
  EXPECT_DOUBLE_EQ(m.PhaseTimeLeft(3.0), 3.0);

  events.clear();
  m.OnTargetHit(1, 0, 2.0, &events);  // no scoring during the intermission
  EXPECT_TRUE(events.empty());
  m.Update(5.9, &events);
  EXPECT_TRUE(events.empty());
  m.Update(6.0, &events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, Kind::kRoundStarted);
  EXPECT_EQ(m.Round(), 2);
  EXPECT_EQ(m.ActiveMask(), 0u);
  EXPECT_EQ(m.ScoreOf(1).total, 10);
  EXPECT_EQ(m.ScoreOf(1).round, 0);
}

TEST(Match, RoundsFinishedCountsFromTheLastTargetOfARound) {
  Match m(2, 1.0);
  m.AddPlayer(1);
  std::vector<MatchEvent> events;
  EXPECT_EQ(m.RoundsFinished(), 0u);
  m.OnTargetHit(1, 0, 0.0, &events);
  EXPECT_EQ(m.RoundsFinished(), 0u);
  m.OnTargetHit(1, 1, 0.0, &events);
  EXPECT_EQ(m.RoundsFinished(), 1u);  // in the intermission
  m.Update(1.0, &events);
  EXPECT_EQ(m.RoundsFinished(), 1u);  // round 2 playing
  m.OnTargetHit(1, 0, 2.0, &events);
  m.OnTargetHit(1, 1, 2.0, &events);
  EXPECT_EQ(m.RoundsFinished(), 2u);
}

TEST(Match, IgnoresUnknownShooterAndBadTarget) {
  Match m(10, 5.0);
  m.AddPlayer(1);
  std::vector<MatchEvent> events;
  m.OnTargetHit(9, 0, 0.0, &events);
  m.OnTargetHit(1, 10, 0.0, &events);
  m.OnTargetHit(1, 1000, 0.0, &events);
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(m.ActiveMask(), 0u);
}

TEST(Match, LeavingPlayerLosesScore) {
  Match m(10, 5.0);
  m.AddPlayer(1);
  std::vector<MatchEvent> events;
  m.OnTargetHit(1, 0, 0.0, &events);
  m.RemovePlayer(1);
  EXPECT_EQ(m.ScoreOf(1).total, 0);
  EXPECT_TRUE(m.TargetActive(0));
}

}  // namespace
}  // namespace howl
