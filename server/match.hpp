// Match rules: targets, points and rounds. Pure logic with time passed in, so tests drive it
// without a network or a clock.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "common/net/protocol.hpp"

namespace howl {

struct PlayerScore {
  uint16_t total = 0;  // points this match
  uint16_t round = 0;  // points this round
};

// What a rule change produced, for the server to log and broadcast.
struct MatchEvent {
  enum class Kind { kScored, kRoundEnded, kRoundStarted } kind = Kind::kScored;
  uint8_t player = 0;
  uint8_t target = 0;
  uint16_t round = 0;
  float distance_m = 0.0f;  // kScored: muzzle to the hit on the target, metres (for the log)
};

class Match {
 public:
  Match(size_t target_count, double intermission_s);

  void AddPlayer(uint8_t id);
  void RemovePlayer(uint8_t id);

  // A shot by `shooter` hit target `target` at time `now_s`. An inactive target becomes active
  // and scores a point; the tenth active target ends the round. Hits during the intermission
  // and on active targets change nothing.
  void OnTargetHit(uint8_t shooter, size_t target, double now_s, std::vector<MatchEvent>* events);

  // Starts the next round once the intermission is over.
  void Update(double now_s, std::vector<MatchEvent>* events);

  RoundPhase Phase() const { return phase_; }
  uint16_t Round() const { return round_; }
  // Rounds whose last target fell, the current one included once it is in its intermission.
  uint32_t RoundsFinished() const {
    return static_cast<uint32_t>(round_ - 1) + (phase_ == RoundPhase::kIntermission ? 1u : 0u);
  }
  uint32_t ActiveMask() const { return active_mask_; }
  bool TargetActive(size_t i) const { return (active_mask_ >> i) & 1u; }
  size_t TargetCount() const { return target_count_; }
  size_t TargetsLeft() const;
  // Seconds left in the intermission (0 while playing).
  double PhaseTimeLeft(double now_s) const;
  double IntermissionLength() const { return intermission_s_; }
  // By player id, ascending.
  std::span<const std::pair<uint8_t, PlayerScore>> Scores() const { return scores_; }
  PlayerScore ScoreOf(uint8_t id) const;

 private:
  size_t target_count_;
  double intermission_s_;
  uint32_t active_mask_ = 0;
  uint16_t round_ = 1;
  RoundPhase phase_ = RoundPhase::kPlaying;
  double intermission_ends_s_ = 0.0;
  // Sorted by id; flat, since every snapshot reads every player's score and a tree's nodes are
  // a cache miss each when the tick starts cold.
  std::vector<std::pair<uint8_t, PlayerScore>> scores_;
  std::pair<uint8_t, PlayerScore>* Find(uint8_t id);
};

}  // namespace howl
