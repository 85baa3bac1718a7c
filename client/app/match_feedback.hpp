// What the HUD shows of the match's events after they happened: the hit marker, the "+1" where
// a target was activated, the event feed and the round-end banner. GameView's events last one
// Update; this keeps them, with their ages, for as long as the HUD shows them. Plain data fed
// with each Update's events and the seconds it advanced, so it runs (and is tested) without a
// window.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "client/app/game_view.hpp"

namespace howl {

// One line of the event feed.
struct FeedLine {
  enum class Kind {
    kScore,       // another player activated a target
    kLocalScore,  // the local player did
    kRound,       // a round started or ended
  };
  Kind kind = Kind::kScore;
  std::string text;    // "wolf activated target 3", "Round 2 over: wolf wins"
  float age_s = 0.0f;  // seconds since the event
};

// A "+1" over a target the local player activated.
struct ScorePopup {
  glm::vec3 world{0.0f};  // the target's centre when it was activated, world metres
  float age_s = 0.0f;     // seconds since
};

// The result of the round that ended last, shown during the intermission.
struct RoundBanner {
  int round = 0;
  std::vector<GameEvent::RoundScore> scores;  // points in that round, best first
  // "wolf wins", "You win", "wolf and fox tie", "No points this round"; empty without scores.
  std::string headline;
};

class MatchFeedback {
 public:
  static constexpr float kHitMarker_s = 0.25f;  // seconds the hit marker shows
  static constexpr float kPopupLife_s = 1.0f;   // seconds a "+1" rises and fades
  static constexpr float kFeedLife_s = 6.0f;    // seconds a feed line shows
  static constexpr float kFeedFade_s = 1.0f;    // the last seconds of a line, while it fades
  static constexpr size_t kFeedLines = 5;       // newest kept; older lines drop off
  static constexpr size_t kMaxPopups = 8;

  // Ages everything by `dt_s` seconds and drops what has expired, then takes `events` (one
  // Update's, oldest first) at age 0.
  void Update(const std::vector<GameEvent>& events, float dt_s);

  // True while the hit marker shows: the server confirmed one of the local player's shots hit
  // within the last kHitMarker_s.
  bool HitMarkerShown() const { return hit_marker_left_s_ > 0.0f; }
  // 1 right after the hit, falling to 0 as the marker goes.
  float HitMarkerStrength() const { return hit_marker_left_s_ / kHitMarker_s; }
  const std::deque<FeedLine>& feed() const { return feed_; }  // oldest first
  const std::vector<ScorePopup>& popups() const { return popups_; }
  // The last round's result, from its end until the next round starts; null otherwise.
  const RoundBanner* banner() const { return banner_ ? &*banner_ : nullptr; }

 private:
  void Take(const GameEvent& event);

  float hit_marker_left_s_ = 0.0f;  // seconds
  std::deque<FeedLine> feed_;
  std::vector<ScorePopup> popups_;
  std::optional<RoundBanner> banner_;
};

// A feed line's opacity, 1 until its last kFeedFade_s, then down to 0.
float FeedLineAlpha(const FeedLine& line);

}  // namespace howl
