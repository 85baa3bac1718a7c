#include "client/bot/bot_player.hpp"

namespace howl {

BotPlayer::BotPlayer(const CollisionWorld* world, const Level* level, uint32_t seed,
                     const BotOptions& options)
    : session_(std::make_unique<ClientSession>(world, level)),
      brain_(world, level, seed, options.skill),
      options_(options) {}

void BotPlayer::Step(double now_s) {
  ClientSession& s = *session_;
  s.Poll(now_s);
  if (s.InMatch()) ever_connected_ = true;
  if (!lost_ && !match_over_ && ever_connected_ && s.State() == ConnectionState::kRefused &&
      s.Reason() == DisconnectReason::kMatchOver) {
    match_over_ = true;
    return;
  }
  if (!lost_ && !match_over_ &&
      (s.State() == ConnectionState::kRefused || s.State() == ConnectionState::kTimedOut)) {
    lost_ = true;
    failure_ = s.State() == ConnectionState::kRefused
                   ? std::string(ReasonText(s.Reason()))
                   : (ever_connected_ ? "connection lost" : "no answer from the server");
  }
  if (!s.InMatch()) return;
  if (next_fire_s_ < 0.0) next_fire_s_ = now_s + options_.fire_interval_s;
  const int ticks = clock_.Advance(now_s, s.TickRate());
  const float dt = 1.0f / static_cast<float>(s.TickRate());
  for (int i = 0; i < ticks; ++i) {
    s.Sample(now_s, &view_);
    // The brain is told whether a shot would go out, so it paces its shots by the ones sent.
    const bool may_fire = s.CanFire() && !hold_fire_ && !options_.idle && now_s >= next_fire_s_;
    BotCommand cmd = brain_.Think(view_, s.Predicted(), may_fire, dt);
    if (steering_) steering_(s.Predicted(), &cmd);
    if (options_.idle) cmd = BotCommand{};
    if (!may_fire) cmd.fire = false;
    if (cmd.fire && s.CanFire()) next_fire_s_ = now_s + options_.fire_interval_s;
    s.SendInput(cmd.forward, cmd.right, cmd.yaw, cmd.aim_point, cmd.fire, now_s);
  }
}

}  // namespace howl
