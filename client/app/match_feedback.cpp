#include "client/app/match_feedback.hpp"

#include <algorithm>

namespace howl {

namespace {

// Seconds of slack on the expiry times, so a life of whole steps (15 steps of 1/60 s for the hit
// marker) ends on its last step despite the float sum.
constexpr float kSlack_s = 1e-4f;

// "wolf wins", "wolf and fox tie", "wolf, fox and owl tie" from the best-first scores.
std::string Headline(const std::vector<GameEvent::RoundScore>& scores) {
  if (scores.empty()) return "";
  const int best = scores.front().score;
  if (best <= 0) return "No points this round";
  std::vector<std::string> winners;
  bool local_won = false;
  for (const GameEvent::RoundScore& s : scores) {
    if (s.score != best) continue;
    winners.push_back(s.local ? "you" : s.name);
    local_won = local_won || s.local;
  }
  if (winners.size() == 1) return local_won ? "You win" : winners[0] + " wins";
  std::string text;
  for (size_t i = 0; i < winners.size(); ++i) {
    if (i > 0) text += i + 1 == winners.size() ? " and " : ", ";
    text += winners[i];
  }
  if (text.starts_with("you")) text[0] = 'Y';
  return text + " tie";
}

}  // namespace

float FeedLineAlpha(const FeedLine& line) {
  const float left = MatchFeedback::kFeedLife_s - line.age_s;
  return std::clamp(left / MatchFeedback::kFeedFade_s, 0.0f, 1.0f);
}

void MatchFeedback::Update(const std::vector<GameEvent>& events, float dt_s) {
  dt_s = std::max(dt_s, 0.0f);
  hit_marker_left_s_ -= dt_s;
  if (hit_marker_left_s_ <= kSlack_s) hit_marker_left_s_ = 0.0f;
  for (FeedLine& line : feed_)
    line.age_s += dt_s;
  std::erase_if(feed_, [](const FeedLine& l) { return l.age_s >= kFeedLife_s - kSlack_s; });
  for (ScorePopup& p : popups_)
    p.age_s += dt_s;
  std::erase_if(popups_, [](const ScorePopup& p) { return p.age_s >= kPopupLife_s - kSlack_s; });
  for (const GameEvent& e : events)
    Take(e);
}

void MatchFeedback::Take(const GameEvent& e) {
  FeedLine line;
  switch (e.kind) {
    case GameEvent::Kind::kShot:
      return;
    case GameEvent::Kind::kHitMarker:
      // Only the local player's own confirmed hits: someone else's hit is no feedback on ours.
      if (e.local) hit_marker_left_s_ = kHitMarker_s;
      return;
    case GameEvent::Kind::kScore:
      // Target indices as the level names them (target.03 is "target 3").
      line.kind = e.local ? FeedLine::Kind::kLocalScore : FeedLine::Kind::kScore;
      line.text = e.name + " activated target " + std::to_string(e.target);
      if (e.local) {
        popups_.push_back({e.to, 0.0f});
        if (popups_.size() > kMaxPopups) popups_.erase(popups_.begin());
      }
      break;
    case GameEvent::Kind::kRoundStart:
      line.kind = FeedLine::Kind::kRound;
      line.text = "Round " + std::to_string(e.round) + " started";
      banner_.reset();
      break;
    case GameEvent::Kind::kRoundEnd: {
      RoundBanner banner;
      banner.round = e.round;
      banner.scores = e.scores;
      banner.headline = Headline(e.scores);
      line.kind = FeedLine::Kind::kRound;
      line.text = "Round " + std::to_string(e.round) + " over";
      if (!banner.headline.empty()) line.text += ": " + banner.headline;
      banner_ = std::move(banner);
      break;
    }
  }
  feed_.push_back(std::move(line));
  while (feed_.size() > kFeedLines)
    feed_.pop_front();
}

}  // namespace howl
