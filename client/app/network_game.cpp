#include "client/app/network_game.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "client/bot/bot_player.hpp"
#include "client/core/demo_replay.hpp"
#include "client/core/session.hpp"
#include "client/local/local_match.hpp"
#include "common/sim/hitscan.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl {

namespace {

constexpr float kLaserLife_s = 0.3f;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

NetworkGame::NetworkGame(const Level& level, const CollisionWorld& world)
    : level_(level), world_(world) {
  wall_start_s_ = WallNow();
}

NetworkGame::~NetworkGame() {
  Disconnect();
  std::string error;
  if (session_ != nullptr && !session_->FinishRecording(&error)) {
    std::fprintf(stderr, "howl: %s\n", error.c_str());
  } else if (session_ != nullptr && session_->Recorder() != nullptr &&
             session_->Recorder()->Begun()) {
    std::printf("howl: demo written to %s\n", session_->Recorder()->Path().c_str());
  }
  session_ = nullptr;
  owned_session_.reset();
  replay_.reset();
  local_.reset();
}

double NetworkGame::WallNow() const {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count() - wall_start_s_;
}

bool NetworkGame::Start(const NetworkGameConfig& config, std::string* error) {
  address_ = config.connect;
  // As ParseAddress reads it: a missing port is the default one, and the screens say which.
  if (!address_.empty() && address_.find(':') == std::string::npos) {
    address_ += ":" + std::to_string(kDefaultPort);
  }
  if (config.demo != nullptr) {
    replay_ = std::make_unique<DemoReplay>(config.demo, &world_, &level_);
    session_ = &replay_->session();
    view_.net.online = true;
    view_.net.status = "demo";
    return true;
  }
  owned_session_ = std::make_unique<ClientSession>(&world_, &level_);
  session_ = owned_session_.get();
  if (!config.record_path.empty()) {
    session_->RecordTo(std::make_unique<DemoRecorder>(config.record_path, config.record_rigs));
  }
  if (!address_.empty()) {
    ConnectOptions options;
    options.connect_timeout_s = kConnectTimeout_s;
    options.silence_timeout_s = kSilenceTimeout_s;
    if (!session_->Connect(address_, config.name, options, WallNow(), error)) {
      return false;
    }
    session_->Poll(WallNow());  // sends the connection request now, not on the first frame
    view_.net.status = "connecting to " + address_;
  } else {
    LocalMatchConfig lc;
    lc.server.level_path = config.level_path;
    lc.server.name = "local";
    lc.server.log_to_stdout = false;
    lc.server.max_players = static_cast<size_t>(std::clamp(config.bots + 1, 1, 64));
    lc.server.max_per_address = 0;  // every player of a local match is in this process
    lc.bots = config.bots;
    lc.bot_options.fire_interval_s = config.bot_fire_interval_s;
    lc.bot_options.skill = static_cast<float>(config.bot_skill);
    local_ = std::make_unique<LocalMatch>();
    if (!local_->Start(lc, &world_, &level_, local_clock_s_, error)) {
      *error = "local match: " + *error;
      return false;
    }
    for (size_t i = 0; config.bot_steering && i < local_->bots().size(); ++i) {
      local_->bots()[i]->SetSteering(config.bot_steering(static_cast<int>(i) + 1));
    }
    local_->Join(session_, config.name, ConnectOptions{}, local_clock_s_);
    view_.net.status = "starting the local match";
  }
  view_.net.online = true;
  rate_window_start_s_ = 0.0;
  return true;
}

void NetworkGame::SetPlayback(double speed, bool paused) {
  demo_speed_ = std::clamp(speed, 0.25, 4.0);
  demo_paused_ = paused;
}

void NetworkGame::SeekDemo(double time_s) {
  if (replay_ == nullptr) return;
  demo_clock_s_ = std::clamp(time_s, 0.0, DemoDuration());
  // Lasers, the pending ones and the events played through on the way belong to the time left
  // behind.
  view_.lasers.clear();
  pending_lasers_.clear();
  pending_scores_.clear();
  drop_events_ = true;
}

double NetworkGame::DemoDuration() const {
  if (replay_ == nullptr) return 0.0;
  // Up to the last packet: the recorded disconnect after it would empty the view.
  const auto& records = replay_->demo().records;
  for (auto it = records.rbegin(); it != records.rend(); ++it) {
    if (it->event.kind == NetEvent::Kind::kReceive) return static_cast<double>(it->time_us) * 1e-6;
  }
  return 0.0;
}

std::string NetworkGame::DemoStatus() const {
  char text[96];
  std::snprintf(text, sizeof(text), "demo %.1f / %.1f s, %gx%s", demo_clock_s_, DemoDuration(),
                demo_speed_, demo_paused_ ? ", paused" : "");
  return text;
}

void NetworkGame::Disconnect() {
  if (session_) session_->Disconnect();
}

void NetworkGame::AddLaser(uint32_t shooter, const glm::vec3& from, const glm::vec3& to,
                           HitKind hit) {
  view_.lasers.push_back({shooter, from, to, 0.0f, hit != HitKind::kNothing});
  GameEvent e = PlayerEvent(GameEvent::Kind::kShot, shooter);
  e.from = from;
  e.to = to;
  e.hit = hit != HitKind::kNothing;
  e.on_target = hit == HitKind::kTarget;
  view_.events.push_back(std::move(e));
}

GameEvent NetworkGame::PlayerEvent(GameEvent::Kind kind, uint32_t player) const {
  GameEvent e;
  e.kind = kind;
  e.player = player;
  e.local = player == session_->PlayerId();
  const auto& names = session_->Names();
  auto it = names.find(static_cast<uint8_t>(player));
  e.name = it != names.end() ? it->second : "player " + std::to_string(player);
  return e;
}

void NetworkGame::Tick(const PlayerCommand& command, double now) {
  ClientSession& s = *session_;
  if (!s.InMatch()) return;
  const bool fire = pending_fire_ && s.CanFire();
  s.SendInput(command.forward, command.right, command.yaw, command.aim_point, fire, now);
  GunPose gun;
  if (s.FiredGun(&gun)) {
    // Our own laser shows at once, from the gun the server will fire from once it has this
    // input (the prediction after it); the server's echo of it is skipped.
    std::vector<ShotTarget> targets;
    for (const GameTarget& t : view_.targets)
      targets.push_back({t.position, t.radius});
    ShotResult result;
    if (ResolveShot(world_, MoveParams{}, gun, targets, {}, &result)) {
      AddLaser(s.PlayerId(), gun.muzzle, result.end, result.hit);
    }
  }
  if (fire) pending_fire_ = false;
}

bool NetworkGame::InMatch() const {
  return session_ && session_->InMatch();
}

GameEnd NetworkGame::End() const {
  if (replay_ != nullptr) return GameEnd::kPlaying;  // a demo's end is where it stops
  if (!session_) return GameEnd::kNoAnswer;
  switch (session_->State()) {
    case ConnectionState::kDisconnected:
      return GameEnd::kLeft;
    case ConnectionState::kTimedOut:
      return reached_match_ ? GameEnd::kLost : GameEnd::kNoAnswer;
    case ConnectionState::kRefused:
      if (session_->Reason() == DisconnectReason::kServerShutdown) return GameEnd::kShutDown;
      if (session_->Reason() == DisconnectReason::kMatchOver) return GameEnd::kMatchOver;
      // A link that died under us is a lost connection, whoever noticed first.
      if (session_->Reason() == DisconnectReason::kTimedOut && reached_match_) {
        return GameEnd::kLost;
      }
      return GameEnd::kRefused;
    default:
      return GameEnd::kPlaying;
  }
}

std::string NetworkGame::RefusalText() const {
  return session_ ? ReasonText(session_->Reason()) : "";
}

bool NetworkGame::ServerShutDown() const {
  const GameEnd end = End();
  return end == GameEnd::kShutDown || end == GameEnd::kMatchOver;
}

bool NetworkGame::Failed() const {
  const GameEnd end = End();
  return end == GameEnd::kLeft || end == GameEnd::kNoAnswer || end == GameEnd::kLost ||
         end == GameEnd::kRefused;
}

double NetworkGame::EmbeddedServerCpuMs() const {
  return local_ != nullptr ? local_->ServerCpuMs() : 0.0;
}

void NetworkGame::Update(const PlayerCommand& command, double dt_s) {
  // Net: the sessions' receive side (ENet service, decoding, reconciliation). Everything else
  // (input ticks with their prediction, the bots' brains, interpolation, this translation) is
  // simulation, which the caller takes as the rest of Update.
  if (command.fire) pending_fire_ = true;
  if (local_ != nullptr) local_clock_s_ += dt_s;
  if (replay_ != nullptr && !demo_paused_) {
    demo_clock_s_ = std::min(demo_clock_s_ + dt_s * demo_speed_, DemoDuration());
  }
  const double now = replay_ != nullptr  ? demo_clock_s_
                     : local_ != nullptr ? local_clock_s_
                                         : WallNow();
  Clock::time_point t0 = Clock::now();
  if (replay_ != nullptr) {
    replay_->SeekTo(now);
    session_ = &replay_->session();
  } else {
    session_->Poll(now);
  }
  ClientSession& s = *session_;
  if (s.InMatch()) reached_match_ = true;
  view_.events.clear();
  for (const ShotEvent& e : s.TakeShots()) {
    if (e.shooter != s.PlayerId()) {
      pending_lasers_.push_back(e);
    } else if (e.hit == HitKind::kTarget || e.hit == HitKind::kPlayer) {
      GameEvent hit = PlayerEvent(GameEvent::Kind::kHitMarker, e.shooter);
      hit.from = e.origin;
      hit.to = e.end;
      hit.hit = true;
      view_.events.push_back(std::move(hit));
    }
  }
  // A view that stopped advancing (a stalled link) must not hoard them.
  constexpr size_t kMaxPendingLasers = 256;
  if (pending_lasers_.size() > kMaxPendingLasers) {
    pending_lasers_.erase(pending_lasers_.begin(),
                          pending_lasers_.end() - static_cast<std::ptrdiff_t>(kMaxPendingLasers));
  }
  for (const ScoreEvent& e : s.TakeScores())
    pending_scores_.push_back(e);
  if (pending_scores_.size() > kMaxPendingLasers) {
    pending_scores_.erase(pending_scores_.begin(),
                          pending_scores_.end() - static_cast<std::ptrdiff_t>(kMaxPendingLasers));
  }
  // A score comes on the reliable channel after the shot that made it; another player's shot
  // shows only when the view reaches its tick, so the point waits for it (its chime never comes
  // before the shot's sound).
  const auto shot_pending = [&](const ScoreEvent& e) {
    return std::any_of(pending_lasers_.begin(), pending_lasers_.end(), [&](const ShotEvent& shot) {
      return shot.shooter == e.player && shot.hit == HitKind::kTarget && shot.hit_index == e.target;
    });
  };
  std::vector<ScoreEvent> due;
  std::erase_if(pending_scores_, [&](const ScoreEvent& e) {
    if (shot_pending(e)) return false;
    due.push_back(e);
    return true;
  });
  for (const ScoreEvent& e : due) {
    GameEvent score = PlayerEvent(GameEvent::Kind::kScore, e.player);
    score.target = e.target;
    // Where the target shows now (targets on rails move).
    if (e.target < view_.targets.size()) score.to = view_.targets[e.target].position;
    score.score = e.score;
    view_.events.push_back(std::move(score));
  }
  for (const RoundEvent& e : s.TakeRounds()) {
    GameEvent round;
    round.round = e.round;
    if (e.phase == RoundPhase::kPlaying) {
      round.kind = GameEvent::Kind::kRoundStart;
    } else {
      round.kind = GameEvent::Kind::kRoundEnd;
      for (const RosterEntry& r : e.scores)
        round.scores.push_back({r.name, r.score, r.id == s.PlayerId()});
      std::stable_sort(round.scores.begin(), round.scores.end(),
                       [](const auto& a, const auto& b) { return a.score > b.score; });
    }
    view_.events.push_back(std::move(round));
  }
  net_ms_ = MsSince(t0);

  // The local match's server and bots run in this thread; their cost counts as simulation.
  if (local_ != nullptr) local_->Advance(now);
  if (s.InMatch()) {
    const int ticks = ticks_.Advance(now, s.TickRate());
    for (int i = 0; i < ticks; ++i)
      Tick(command, now);
  }

  // The session's view, translated.
  WorldView w;
  s.Sample(now, &w, ticks_.SinceLastTick(now));
  view_.time_s = w.render_tick / s.TickRate();
  view_.render_tick = w.render_tick;
  view_.own_fraction = w.own_fraction;
  // Another player's laser shows when the view of that player reaches the tick it fired on, so
  // the beam leaves the gun as it is drawn; it starts where the server's ray did.
  std::erase_if(pending_lasers_, [&](const ShotEvent& e) {
    if (static_cast<double>(e.server_tick) > w.render_tick) return false;
    AddLaser(e.shooter, e.origin, e.end, e.hit);
    return true;
  });
  view_.players.clear();
  for (const PlayerView& p : w.players) {
    GamePlayer g;
    g.id = p.id;
    g.name = p.name;
    if (g.name.empty()) {
      auto it = s.Names().find(p.id);
      g.name = it != s.Names().end() ? it->second : "player " + std::to_string(p.id);
    }
    g.feet = p.position;
    g.yaw = p.is_local ? command.yaw : p.yaw;
    g.velocity = p.velocity;
    g.aim_point = p.is_local ? command.aim_point : p.aim_point;
    g.score = p.score;
    g.is_local = p.is_local;
    // Our own round trip from our side; everyone else's from the server's ping table.
    auto ping = s.Pings().find(p.id);
    g.ping_ms = p.is_local                ? static_cast<int>(s.RttMs())
                : ping != s.Pings().end() ? static_cast<int>(ping->second)
                                          : -1;
    view_.players.push_back(g);
  }
  view_.targets.resize(w.targets.size());
  int left = 0;
  for (size_t i = 0; i < w.targets.size(); ++i) {
    view_.targets[i].position = w.targets[i].position;
    view_.targets[i].radius =
        i < level_.targets.size() ? level_.targets[i].radius : TargetSpec::kDefaultTargetRadius;
    view_.targets[i].active = w.targets[i].active;
    if (!w.targets[i].active) ++left;
  }
  view_.round.number = std::max<int>(w.round, 1);
  view_.round.targets_left = left;
  view_.round.phase =
      w.phase == RoundPhase::kIntermission ? GameRound::Phase::kEnded : GameRound::Phase::kPlaying;
  view_.round.countdown_s = static_cast<float>(w.phase_time_left_s);

  GameNet& n = view_.net;
  n.in_match = s.InMatch();
  n.ping_ms = static_cast<float>(s.RttMs());
  const SessionStats& st = s.Stats();
  if (now - rate_window_start_s_ >= 1.0) {
    n.snapshot_hz = static_cast<float>(static_cast<double>(st.snapshots - last_snapshots_) /
                                       (now - rate_window_start_s_));
    last_snapshots_ = st.snapshots;
    rate_window_start_s_ = now;
    // Packet loss over the last second: snapshots missed of those the server sent.
    const uint64_t arrived = st.snapshots_arrived - last_arrived_;
    const uint64_t missed = st.snapshots_missed - last_missed_;
    n.loss = arrived + missed > 0
                 ? static_cast<float>(missed) / static_cast<float>(arrived + missed)
                 : 0.0f;
    last_arrived_ = st.snapshots_arrived;
    last_missed_ = st.snapshots_missed;
  }
  n.prediction_error_m =
      st.reconciliations > 0
          ? static_cast<float>(st.prediction_error_sum / static_cast<double>(st.reconciliations))
          : 0.0f;
  switch (s.State()) {
    case ConnectionState::kConnected:
      n.status = replay_ != nullptr  ? DemoStatus()
                 : local_ != nullptr ? "local match"
                                     : "connected to " + address_;
      break;
    case ConnectionState::kRefused:
      n.status = ServerShutDown() ? std::string("server shut down")
                                  : std::string("refused: ") + ReasonText(s.Reason());
      break;
    default:
      n.status = std::string(StateText(s.State())) + " (" + address_ + ")";
      break;
  }
  if (drop_events_) {
    view_.events.clear();
    view_.lasers.clear();
    pending_lasers_.clear();
    pending_scores_.clear();
    drop_events_ = false;
  }
  for (GameLaser& l : view_.lasers)
    l.age_s += static_cast<float>(dt_s);
  std::erase_if(view_.lasers, [](const GameLaser& l) { return l.age_s > kLaserLife_s; });
}

}  // namespace howl
