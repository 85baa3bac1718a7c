#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "client/app/match_feedback.hpp"

namespace howl {
namespace {

constexpr float kStep_s = 1.0f / 60.0f;

GameEvent HitMarker(bool local) {
  GameEvent e;
  e.kind = GameEvent::Kind::kHitMarker;
  e.local = local;
  e.hit = true;
  return e;
}

GameEvent Score(const std::string& name, bool local, int target, glm::vec3 at) {
  GameEvent e;
  e.kind = GameEvent::Kind::kScore;
  e.name = name;
  e.local = local;
  e.target = target;
  e.to = at;
  e.score = 1;
  return e;
}

GameEvent RoundEnd(int round, std::vector<GameEvent::RoundScore> scores) {
  GameEvent e;
  e.kind = GameEvent::Kind::kRoundEnd;
  e.round = round;
  e.scores = std::move(scores);
  return e;
}

GameEvent RoundStart(int round) {
  GameEvent e;
  e.kind = GameEvent::Kind::kRoundStart;
  e.round = round;
  return e;
}

// Advances `f` by `steps` fixed steps with no events.
void Advance(MatchFeedback* f, int steps) {
  for (int i = 0; i < steps; ++i)
    f->Update({}, kStep_s);
}

TEST(MatchFeedback, LocalHitShowsTheMarkerForAQuarterSecond) {
  MatchFeedback f;
  EXPECT_FALSE(f.HitMarkerShown());
  f.Update({HitMarker(true)}, kStep_s);
  ASSERT_TRUE(f.HitMarkerShown());
  EXPECT_FLOAT_EQ(f.HitMarkerStrength(), 1.0f);
  Advance(&f, 14);  // 14/60 s later, under 0.25 s
  EXPECT_TRUE(f.HitMarkerShown());
  EXPECT_LT(f.HitMarkerStrength(), 0.1f);
  Advance(&f, 1);  // 15/60 s = 0.25 s
  EXPECT_FALSE(f.HitMarkerShown());
}

TEST(MatchFeedback, AnotherPlayersHitShowsNoMarker) {
  MatchFeedback f;
  f.Update({HitMarker(false)}, kStep_s);
  EXPECT_FALSE(f.HitMarkerShown());
}

TEST(MatchFeedback, ANewHitRestartsTheMarker) {
  MatchFeedback f;
  f.Update({HitMarker(true)}, kStep_s);
  Advance(&f, 10);
  f.Update({HitMarker(true)}, kStep_s);
  EXPECT_FLOAT_EQ(f.HitMarkerStrength(), 1.0f);
}

TEST(MatchFeedback, ShotsAloneChangeNothing) {
  MatchFeedback f;
  GameEvent shot;
  shot.kind = GameEvent::Kind::kShot;
  shot.local = true;
  shot.hit = true;
  f.Update({shot}, kStep_s);
  EXPECT_FALSE(f.HitMarkerShown());
  EXPECT_TRUE(f.feed().empty());
  EXPECT_TRUE(f.popups().empty());
}

TEST(MatchFeedback, LocalScoreGivesAPopupWhereTheTargetWasAndAFeedLine) {
  MatchFeedback f;
  f.Update({Score("wolf", true, 3, {1.0f, 2.0f, 3.0f})}, kStep_s);
  ASSERT_EQ(f.popups().size(), 1u);
  EXPECT_EQ(f.popups()[0].world, glm::vec3(1.0f, 2.0f, 3.0f));
  EXPECT_FLOAT_EQ(f.popups()[0].age_s, 0.0f);
  ASSERT_EQ(f.feed().size(), 1u);
  EXPECT_EQ(f.feed()[0].text, "wolf activated target 3");
  EXPECT_EQ(f.feed()[0].kind, FeedLine::Kind::kLocalScore);
  Advance(&f, 30);
  ASSERT_EQ(f.popups().size(), 1u);
  EXPECT_NEAR(f.popups()[0].age_s, 0.5f, 1e-4f);
  Advance(&f, 30);  // 1 s: gone
  EXPECT_TRUE(f.popups().empty());
  EXPECT_EQ(f.feed().size(), 1u);  // the feed line stays longer
}

TEST(MatchFeedback, AnotherPlayersScoreIsInTheFeedWithoutAPopup) {
  MatchFeedback f;
  f.Update({Score("fox", false, 7, {0.0f, 1.0f, 0.0f})}, kStep_s);
  EXPECT_TRUE(f.popups().empty());
  ASSERT_EQ(f.feed().size(), 1u);
  EXPECT_EQ(f.feed()[0].text, "fox activated target 7");
  EXPECT_EQ(f.feed()[0].kind, FeedLine::Kind::kScore);
}

TEST(MatchFeedback, FeedLinesFadeThenExpire) {
  MatchFeedback f;
  f.Update({Score("fox", false, 1, {})}, 0.0f);
  f.Update({}, 4.0f);
  ASSERT_EQ(f.feed().size(), 1u);
  EXPECT_FLOAT_EQ(FeedLineAlpha(f.feed()[0]), 1.0f);
  f.Update({}, 1.5f);  // 5.5 s: half way through the last second
  ASSERT_EQ(f.feed().size(), 1u);
  EXPECT_NEAR(FeedLineAlpha(f.feed()[0]), 0.5f, 1e-5f);
  f.Update({}, 0.5f);  // 6 s
  EXPECT_TRUE(f.feed().empty());
}

TEST(MatchFeedback, FeedKeepsTheNewestLines) {
  MatchFeedback f;
  std::vector<GameEvent> events;
  for (int i = 0; i < 8; ++i)
    events.push_back(Score("fox", false, i, {}));
  f.Update(events, kStep_s);
  ASSERT_EQ(f.feed().size(), MatchFeedback::kFeedLines);
  EXPECT_EQ(f.feed().front().text, "fox activated target 3");
  EXPECT_EQ(f.feed().back().text, "fox activated target 7");
}

TEST(MatchFeedback, EventsArriveAfterAgeing) {
  // A step's own events are new: age 0 whatever the step.
  MatchFeedback f;
  f.Update({Score("wolf", true, 0, {})}, 0.5f);
  EXPECT_FLOAT_EQ(f.feed()[0].age_s, 0.0f);
  EXPECT_FLOAT_EQ(f.popups()[0].age_s, 0.0f);
}

TEST(MatchFeedback, RoundEndBannerNamesTheWinnerUntilTheNextRound) {
  MatchFeedback f;
  EXPECT_EQ(f.banner(), nullptr);
  f.Update({RoundEnd(2, {{"fox", 6, false}, {"wolf", 4, true}})}, kStep_s);
  ASSERT_NE(f.banner(), nullptr);
  EXPECT_EQ(f.banner()->round, 2);
  EXPECT_EQ(f.banner()->headline, "fox wins");
  ASSERT_EQ(f.banner()->scores.size(), 2u);
  EXPECT_EQ(f.banner()->scores[1].name, "wolf");
  ASSERT_EQ(f.feed().size(), 1u);
  EXPECT_EQ(f.feed()[0].text, "Round 2 over: fox wins");
  EXPECT_EQ(f.feed()[0].kind, FeedLine::Kind::kRound);
  f.Update({}, 10.0f);  // the intermission: the banner stays, the feed line goes
  EXPECT_NE(f.banner(), nullptr);
  EXPECT_TRUE(f.feed().empty());
  f.Update({RoundStart(3)}, kStep_s);
  EXPECT_EQ(f.banner(), nullptr);
  ASSERT_EQ(f.feed().size(), 1u);
  EXPECT_EQ(f.feed()[0].text, "Round 3 started");
}

TEST(MatchFeedback, RoundEndHeadlines) {
  auto headline = [](std::vector<GameEvent::RoundScore> scores) {
    MatchFeedback f;
    f.Update({RoundEnd(1, std::move(scores))}, kStep_s);
    return f.banner()->headline;
  };
  EXPECT_EQ(headline({{"wolf", 5, true}, {"fox", 3, false}}), "You win");
  EXPECT_EQ(headline({{"fox", 5, false}, {"owl", 5, false}, {"wolf", 2, true}}), "fox and owl tie");
  EXPECT_EQ(headline({{"wolf", 4, true}, {"fox", 4, false}, {"owl", 4, false}}),
            "You, fox and owl tie");
  EXPECT_EQ(headline({{"wolf", 0, true}, {"fox", 0, false}}), "No points this round");
  EXPECT_EQ(headline({}), "");
}

TEST(MatchFeedback, PopupsAreBounded) {
  MatchFeedback f;
  std::vector<GameEvent> events;
  for (int i = 0; i < 12; ++i)
    events.push_back(Score("wolf", true, i % 10, {static_cast<float>(i), 0.0f, 0.0f}));
  f.Update(events, kStep_s);
  ASSERT_EQ(f.popups().size(), MatchFeedback::kMaxPopups);
  EXPECT_FLOAT_EQ(f.popups().back().world.x, 11.0f);
}

}  // namespace
}  // namespace howl
