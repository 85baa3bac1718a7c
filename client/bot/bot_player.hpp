// A bot: a client session driven by a BotBrain through the client tick loop. howl-bot runs many
// over ENet; the local match runs them over the in-memory network.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "client/bot/brain.hpp"
#include "client/core/session.hpp"
#include "client/core/tick_clock.hpp"

namespace howl {

struct BotOptions {
  // Seconds between shots, on top of the server's cooldown and the skill's own pace; also from
  // joining the match to the first shot.
  double fire_interval_s = 0.0;
  // 0 to 1: reaction time, aim error, turn rate and target choice (BotSkill::FromLevel).
  float skill = kDefaultBotSkill;
  bool idle = false;  // stands still and never fires
};

class BotPlayer {
 public:
  // Adjusts or replaces the brain's command for a tick (a caller steering this bot); may be
  // empty.
  using Steering = std::function<void(const MoveState& self, BotCommand* command)>;

  BotPlayer(const CollisionWorld* world, const Level* level, uint32_t seed,
            const BotOptions& options);

  ClientSession& session() { return *session_; }
  const ClientSession& session() const { return *session_; }

  // Polls the session, then runs the ticks due by `now_s`: sample, think, send.
  void Step(double now_s);
  // From now on the bot aims and walks but never fires (so the last shots can be answered).
  void HoldFire() { hold_fire_ = true; }
  void SetSteering(Steering steering) { steering_ = std::move(steering); }

  bool EverConnected() const { return ever_connected_; }
  bool Lost() const { return lost_; }  // refused, dropped or timed out after starting
  // The server ended the match it was started for (--rounds) while this bot played in it: the
  // bot's run is over, and it ended as it should.
  bool MatchOver() const { return match_over_; }
  const std::string& Failure() const { return failure_; }

 private:
  std::unique_ptr<ClientSession> session_;
  BotBrain brain_;
  BotOptions options_;
  TickClock clock_;
  WorldView view_;
  Steering steering_;
  bool hold_fire_ = false;
  bool ever_connected_ = false;
  bool lost_ = false;
  bool match_over_ = false;
  std::string failure_;
  double next_fire_s_ = -1.0;  // -1 until the bot is in the match
};

}  // namespace howl
