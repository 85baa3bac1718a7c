#include "server/match.hpp"

#include <algorithm>
#include <bit>

namespace howl {

Match::Match(size_t target_count, double intermission_s)
    : target_count_(target_count < kMaxTargets ? target_count : kMaxTargets),
      intermission_s_(intermission_s) {}

namespace {
bool IdBelow(const std::pair<uint8_t, PlayerScore>& entry, uint8_t id) {
  return entry.first < id;
}
}  // namespace

void Match::AddPlayer(uint8_t id) {
  if (auto* found = Find(id)) {
    found->second = PlayerScore{};
    return;
  }
  scores_.insert(std::lower_bound(scores_.begin(), scores_.end(), id, IdBelow),
                 {id, PlayerScore{}});
}

void Match::RemovePlayer(uint8_t id) {
  const auto it = std::lower_bound(scores_.begin(), scores_.end(), id, IdBelow);
  if (it != scores_.end() && it->first == id) scores_.erase(it);
}

std::pair<uint8_t, PlayerScore>* Match::Find(uint8_t id) {
  const auto it = std::lower_bound(scores_.begin(), scores_.end(), id, IdBelow);
  return it != scores_.end() && it->first == id ? &*it : nullptr;
}

PlayerScore Match::ScoreOf(uint8_t id) const {
  const auto it = std::lower_bound(scores_.begin(), scores_.end(), id, IdBelow);
  return it != scores_.end() && it->first == id ? it->second : PlayerScore{};
}

size_t Match::TargetsLeft() const {
  return target_count_ - static_cast<size_t>(std::popcount(active_mask_));
}

double Match::PhaseTimeLeft(double now_s) const {
  if (phase_ != RoundPhase::kIntermission) return 0.0;
  const double left = intermission_ends_s_ - now_s;
  return left > 0.0 ? left : 0.0;
}

void Match::OnTargetHit(uint8_t shooter, size_t target, double now_s,
                        std::vector<MatchEvent>* events) {
  if (phase_ != RoundPhase::kPlaying || target >= target_count_ || TargetActive(target)) return;
  auto* it = Find(shooter);
  if (it == nullptr) return;
  active_mask_ |= 1u << target;
  ++it->second.total;
  ++it->second.round;
  events->push_back({MatchEvent::Kind::kScored, shooter, static_cast<uint8_t>(target), round_});
  if (TargetsLeft() == 0) {
    phase_ = RoundPhase::kIntermission;
    intermission_ends_s_ = now_s + intermission_s_;
    events->push_back({MatchEvent::Kind::kRoundEnded, 0, 0, round_});
  }
}

void Match::Update(double now_s, std::vector<MatchEvent>* events) {
  if (phase_ != RoundPhase::kIntermission || now_s < intermission_ends_s_) return;
  phase_ = RoundPhase::kPlaying;
  active_mask_ = 0;
  ++round_;
  for (auto& [id, score] : scores_)
    score.round = 0;
  events->push_back({MatchEvent::Kind::kRoundStarted, 0, 0, round_});
}

}  // namespace howl
