// The local player's animation on ticks, as animation is predicted like movement. The confirmed
// part is the own player exactly as every other client animates it (a TickAnimator over the
// snapshots' own states, up to the newest snapshot); the shown part starts from a copy of that
// at the newest snapshot and steps through the predicted states of the inputs the server has
// not simulated yet. Once the prediction is reconciled, what the player saw of itself is what
// everyone else saw; a misprediction is corrected by the next snapshot's replay, as movement is.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "client/anim/tick_animator.hpp"

namespace howl {

class OwnAnimator {
 public:
  // `rig` and `world` must outlive the animator.
  OwnAnimator(const CharacterRig* rig, const CollisionWorld* world);

  // Animates the confirmed ticks up to the newest snapshot, then the predicted ones after it.
  void Advance(const ClientSession& session);
  // The player as shown: at the newest predicted tick; null before the first confirmed tick.
  const AnimatedPlayer* Shown() const { return shown_ ? &*shown_ : nullptr; }
  // The player as every other client animates it (its fidelity figures included).
  const TickAnimator& Confirmed() const { return confirmed_; }
  // Landings as the player saw them: each tick's the first time it was shown, in tick order;
  // only while RecordFootfalls is on. The confirmed ticks' are Confirmed()'s, via TakeFootfalls.
  std::vector<Footfall> TakeShownFootfalls();
  void RecordFootfalls(bool on);
  void MeasureFidelity(bool on) { confirmed_.MeasureFidelity(on); }
  std::vector<Footfall> TakeConfirmedFootfalls() { return confirmed_.TakeFootfalls(); }

 private:
  const CharacterRig* rig_;
  const CollisionWorld* world_;
  TickAnimator confirmed_;
  std::optional<AnimatedPlayer> shown_;
  uint32_t branch_tick_ = 0;  // the confirmed tick `shown_` was copied from
  size_t applied_ = 0;        // predicted ticks stepped since the copy
  uint32_t newest_shown_tick_ = 0;
  std::vector<PlayerView> predicted_;
  std::vector<Footfall> landed_, shown_footfalls_;
  // Per leg, the newest landing shown; one on the same spot a tick or two later is the same
  // landing seen again from the next branch.
  static constexpr uint32_t kSameLandingTicks = 2;
  static constexpr float kSameLanding_m = 0.01f;
  std::vector<std::optional<Footfall>> last_shown_;
  bool record_ = false;
};

}  // namespace howl
