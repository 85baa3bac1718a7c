#include "client/anim/own_animator.hpp"

#include <algorithm>

#include <glm/geometric.hpp>

namespace howl {

OwnAnimator::OwnAnimator(const CharacterRig* rig, const CollisionWorld* world)
    : rig_(rig), world_(world), confirmed_(rig, world, TickPlayers::kOwn) {}

void OwnAnimator::RecordFootfalls(bool on) {
  record_ = on;
  confirmed_.RecordFootfalls(on);
}

void OwnAnimator::Advance(const ClientSession& session) {
  const uint32_t newest = session.NewestSnapshotTick();
  if (newest == 0) return;
  confirmed_.Advance(session, newest);
  const AnimatedPlayer* base = confirmed_.Find(session.PlayerId());
  // The predicted inputs follow the newest snapshot; a branch from an older tick would skip.
  if (base == nullptr || base->tick != newest) return;
  session.PredictedTicks(&predicted_);
  if (!shown_ || branch_tick_ != newest || predicted_.size() < applied_) {
    shown_.emplace(*base);
    branch_tick_ = newest;
    applied_ = 0;
  }
  for (; applied_ < predicted_.size(); ++applied_) {
    // As ClientSession::PredictedTicks numbers them.
    const uint32_t tick = branch_tick_ + static_cast<uint32_t>(applied_) + 1;
    landed_.clear();
    AnimateTick(*rig_, *world_, predicted_[applied_], tick, session.TickRate(), false, &*shown_,
                &landed_);
    if (tick <= newest_shown_tick_) continue;
    newest_shown_tick_ = tick;
    if (!record_) continue;
    for (const Footfall& f : landed_) {
      if (f.leg >= last_shown_.size()) last_shown_.resize(f.leg + 1u);
      std::optional<Footfall>& last = last_shown_[f.leg];
      // A foot shown landing from a predicted tick's own state, which others see interpolated
      // between snapshots, can land a tick before the confirmed animation does; the branch
      // from the next snapshot then lands it again, a tick later, on the same spot. The player
      // saw one landing.
      const bool again = last && f.tick - last->tick <= kSameLandingTicks &&
                         glm::length(f.position - last->position) <= kSameLanding_m;
      last = f;
      if (!again) shown_footfalls_.push_back(f);
    }
  }
  // The confirmed tick itself was shown (as a prediction) before; it is the start of the branch.
  newest_shown_tick_ = std::max(newest_shown_tick_, newest);
}

std::vector<Footfall> OwnAnimator::TakeShownFootfalls() {
  std::vector<Footfall> out;
  out.swap(shown_footfalls_);
  return out;
}

}  // namespace howl
