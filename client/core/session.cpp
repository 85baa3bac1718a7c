#include "client/core/session.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "common/net/enet_transport.hpp"
#include "common/sim/hitscan.hpp"
#include "common/sim/movement_step.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl {
namespace {

constexpr size_t kMaxHistory = 128;     // unacknowledged inputs kept (about 2 s at 60 Hz)
constexpr size_t kMaxSnapshots = 32;    // interpolation buffer
constexpr size_t kRedundantInputs = 6;  // inputs repeated in each packet
// Clock offset smoothing: small steps absorb jitter; a jump larger than kClockSnap_s resyncs.
constexpr double kClockSmoothing = 0.05;
constexpr double kClockSnap_s = 0.25;
// How long a leaving client waits for its disconnect to reach the server, milliseconds.
constexpr uint32_t kLeaveLinger_ms = 100;

float LerpAngle(float a, float b, float t) {
  constexpr float kPi = std::numbers::pi_v<float>;
  float d = std::fmod(b - a, 2.0f * kPi);
  if (d > kPi) d -= 2.0f * kPi;
  if (d < -kPi) d += 2.0f * kPi;
  return a + d * t;
}

glm::vec3 Dequantize(const int16_t q[3]) {
  return glm::vec3(DequantizeCoord(q[0]), DequantizeCoord(q[1]), DequantizeCoord(q[2]));
}

}  // namespace

const char* StateText(ConnectionState state) {
  switch (state) {
    case ConnectionState::kIdle:
      return "idle";
    case ConnectionState::kConnecting:
      return "connecting";
    case ConnectionState::kJoining:
      return "joining";
    case ConnectionState::kConnected:
      return "connected";
    case ConnectionState::kRefused:
      return "refused";
    case ConnectionState::kTimedOut:
      return "timed out";
    case ConnectionState::kDisconnected:
      return "disconnected";
  }
  return "unknown";
}

ClientSession::ClientSession(const CollisionWorld* world, const Level* level, MoveParams params)
    : world_(world), level_(level), params_(params) {}

ClientSession::~ClientSession() {
  if (transport_ == nullptr) return;
  if (state_ == ConnectionState::kConnected || state_ == ConnectionState::kJoining) Disconnect();
  if (state_ == ConnectionState::kDisconnected) transport_->Close(kLeaveLinger_ms);
}

bool ClientSession::Connect(const std::string& address, const std::string& name,
                            const ConnectOptions& options, double now_s, std::string* error) {
  std::unique_ptr<ClientTransport> transport = ConnectEnet(address, options.connect_data, error);
  if (transport == nullptr) return false;
  Connect(std::move(transport), name, options, now_s);
  return true;
}

void ClientSession::Connect(std::unique_ptr<ClientTransport> transport, const std::string& name,
                            const ConnectOptions& options, double now_s) {
  options_ = options;
  name_ = name;
  transport_ = std::move(transport);
  state_ = ConnectionState::kConnecting;
  connect_started_s_ = now_s;
}

template <class M>
void ClientSession::SendMessage(const M& message) {
  const std::vector<uint8_t> bytes = Encode(message);
  transport_->Send(ChannelOf(M::kType), bytes);
}

void ClientSession::Fail(ConnectionState state, DisconnectReason reason) {
  state_ = state;
  reason_ = reason;
}

void ClientSession::Poll(double now_s) {
  if (transport_ == nullptr) return;
  if (state_ == ConnectionState::kConnecting || state_ == ConnectionState::kJoining) {
    if (now_s - connect_started_s_ > options_.connect_timeout_s) {
      transport_->Reset();
      Fail(ConnectionState::kTimedOut, DisconnectReason::kNone);
    }
  }
  NetEvent event;
  while (transport_->Receive(now_s, &event)) {
    switch (event.kind) {
      case NetEvent::Kind::kConnect: {
        if (state_ != ConnectionState::kConnecting) break;
        state_ = ConnectionState::kJoining;
        Hello hello;
        hello.version = options_.hello_version;
        hello.name = name_;
        SendMessage(hello);
        transport_->Flush(now_s);
        break;
      }
      case NetEvent::Kind::kDisconnect:
        if (state_ == ConnectionState::kDisconnected) break;
        if (event.data != 0) {
          Fail(ConnectionState::kRefused, static_cast<DisconnectReason>(event.data));
        } else {
          Fail(ConnectionState::kTimedOut, DisconnectReason::kNone);
        }
        break;
      case NetEvent::Kind::kReceive:
        if (state_ == ConnectionState::kJoining || state_ == ConnectionState::kConnected) {
          HandlePacket(event.bytes, now_s);
        }
        break;
      case NetEvent::Kind::kNone:
        break;
    }
  }
  const TransportStats net = transport_->Stats();
  stats_.bytes_in = net.bytes_in;
  stats_.bytes_out = net.bytes_out;
}

void ClientSession::HandlePacket(std::span<const uint8_t> bytes, double now_s) {
  Message message;
  const char* error = nullptr;
  if (!Decode(bytes, &message, &error)) {
    // A server that sends garbage is not one we can play on.
    transport_->Disconnect(static_cast<uint32_t>(DisconnectReason::kMalformedPacket));
    Fail(ConnectionState::kRefused, DisconnectReason::kMalformedPacket);
    return;
  }
  if (auto* welcome = std::get_if<Welcome>(&message)) {
    welcome_ = *welcome;
    player_id_ = welcome->player_id;
    params_.tick_dt = 1.0f / static_cast<float>(std::max<uint16_t>(welcome->tick_rate, 1));
    fire_cooldown_ticks_ =
        static_cast<uint32_t>(std::ceil(kFireCooldown * static_cast<float>(welcome->tick_rate)));
    names_.clear();
    for (const RosterEntry& r : welcome->roster)
      names_[r.id] = r.name;
    names_[player_id_] = name_;
    state_ = ConnectionState::kConnected;
  } else if (auto* snap = std::get_if<Snapshot>(&message)) {
    HandleSnapshot(*snap, now_s);
  } else if (auto* joined = std::get_if<PlayerJoined>(&message)) {
    names_[joined->id] = joined->name;
  } else if (auto* left = std::get_if<PlayerLeft>(&message)) {
    names_.erase(left->id);
  } else if (auto* shot = std::get_if<ShotEvent>(&message)) {
    if (shot->shooter == player_id_) {
      ++stats_.shots_server;
      last_answered_fire_ = std::max(last_answered_fire_, shot->input_sequence);
      if (shot->hit == HitKind::kTarget || shot->hit == HitKind::kPlayer) ++stats_.hits_server;
      for (const ViewShot& v : view_shots_) {
        if (v.sequence == shot->input_sequence && v.hit == shot->hit &&
            v.index == shot->hit_index) {
          ++stats_.client_view_hits_confirmed;
        }
      }
    }
    shots_.push_back(*shot);
  } else if (auto* score = std::get_if<ScoreEvent>(&message)) {
    if (score->player == player_id_) {
      score_ = score->score;
      round_score_ = score->round_score;
    }
    scores_.push_back(*score);
  } else if (auto* round = std::get_if<RoundEvent>(&message)) {
    if (round->phase == RoundPhase::kPlaying) round_score_ = 0;
    rounds_.push_back(*round);
  }
  // Keep event queues bounded if the owner never takes them.
  if (shots_.size() > 256) shots_.erase(shots_.begin(), shots_.begin() + 128);
  if (scores_.size() > 256) scores_.erase(scores_.begin(), scores_.begin() + 128);
  if (rounds_.size() > 64) rounds_.erase(rounds_.begin(), rounds_.begin() + 32);
}

void ClientSession::HandleSnapshot(const Snapshot& snap, double now_s) {
  if (state_ != ConnectionState::kConnected) return;
  if (!frames_.empty() && snap.server_tick <= frames_.back().tick) return;
  const SnapshotFrame* baseline = nullptr;
  if (snap.baseline_tick != 0) {
    for (const SnapshotFrame& f : frames_) {
      if (f.tick == snap.baseline_tick) baseline = &f;
    }
    if (baseline == nullptr) {
      // Acks race with the server; the next snapshot will use a baseline we still have.
      ++stats_.snapshots_without_baseline;
      return;
    }
  }
  const int tick_rate = std::max<int>(welcome_.tick_rate, 1);
  SnapshotFrame frame;
  const char* error = nullptr;
  std::vector<TargetSnap> rails;
  if (level_ != nullptr) PredictTargets(*level_, snap.server_tick, tick_rate, &rails);
  if (!DecodeSnapshotFrame(snap.payload, snap.server_tick, baseline, player_id_, tick_rate, &frame,
                           &error, rails)) {
    transport_->Disconnect(static_cast<uint32_t>(DisconnectReason::kMalformedPacket));
    Fail(ConnectionState::kRefused, DisconnectReason::kMalformedPacket);
    return;
  }
  ++stats_.snapshots;
  stats_.snapshot_payload_bytes += snap.payload.size();
  const double sample = static_cast<double>(snap.server_tick) / tick_rate - now_s;
  if (!clock_synced_ || std::fabs(sample - clock_offset_s_) > kClockSnap_s) {
    clock_offset_s_ = sample;
    clock_synced_ = true;
  } else {
    clock_offset_s_ += (sample - clock_offset_s_) * kClockSmoothing;
  }
  frames_.push_back(std::move(frame));
  while (frames_.size() > kMaxSnapshots)
    frames_.pop_front();
  latest_ = frames_.back();

  const EntityState* own = nullptr;
  for (const EntityState& e : latest_.entities) {
    if (e.id == player_id_) own = &e;
  }
  if (own == nullptr) return;
  score_ = own->score;
  round_score_ = own->round_score;

  // Reconcile: restart from the server's state after last_input and replay what it has not
  // simulated yet. The server's state lies on the snapshot grid, so this is exact.
  MoveState server_state;
  for (int i = 0; i < 3; ++i) {
    server_state.position[i] = DequantizeCoord(own->pos[i]);
    server_state.velocity[i] = DequantizeCoord(own->vel[i]);
    server_state.ground_normal[i] = DequantizeNormal(own->normal[i]);
  }
  server_state.grounded = (own->flags & kSnapGrounded) != 0;
  const uint32_t last_input = latest_.last_input;
  while (!history_.empty() && history_.front().cmd.sequence < last_input)
    history_.pop_front();
  if (!history_.empty() && history_.front().cmd.sequence == last_input) {
    if (history_.front().predicted) {
      const float error_m = glm::length(history_.front().after.position - server_state.position);
      ++stats_.reconciliations;
      stats_.prediction_error_sum += error_m;
      stats_.prediction_error_max = std::max<double>(stats_.prediction_error_max, error_m);
    }
    history_.pop_front();
  }
  predicted_ = server_state;
  for (PendingInput& pending : history_) {
    StepPlayer(*world_, params_, pending.cmd, &predicted_);
    pending.after = predicted_;
    pending.predicted = true;
  }
  have_baseline_ = true;
}

bool ClientSession::CanFire() const {
  return ticks_since_fire_ >= fire_cooldown_ticks_;
}

void ClientSession::CheckShotAgainstView(const InputCmd& cmd) {
  // The same hit-scan the server runs, against what this client shows: remote players and
  // targets at the interpolated view time.
  std::vector<ShotTarget> targets;
  for (size_t i = 0; i < last_view_.targets.size(); ++i) {
    const bool known = level_ != nullptr && i < level_->targets.size();
    targets.push_back({last_view_.targets[i].position,
                       known ? level_->targets[i].radius : TargetSpec::kDefaultTargetRadius});
  }
  std::vector<ShotPlayer> players;
  for (const PlayerView& p : last_view_.players) {
    if (!p.is_local) players.push_back({p.id, p.position});
  }
  ShotResult result;
  const glm::vec3 origin = MuzzlePosition(predicted_.position, DequantizeYaw(cmd.yaw));
  if (!ResolveShot(*world_, params_, origin, AimPoint(cmd), targets, players, &result)) return;
  if (result.hit != HitKind::kTarget && result.hit != HitKind::kPlayer) return;
  ++stats_.client_view_hits;
  view_shots_.push_back({cmd.sequence, result.hit, result.index});
  while (view_shots_.size() > 64)
    view_shots_.pop_front();
}

void ClientSession::SendInput(float forward, float right, float yaw, const glm::vec3& aim_point,
                              bool fire, double now_s) {
  if (state_ != ConnectionState::kConnected) return;
  InputCmd cmd;
  cmd.sequence = next_sequence_++;
  cmd.forward = QuantizeAxis(forward);
  cmd.right = QuantizeAxis(right);
  cmd.yaw = QuantizeYaw(yaw);
  for (int i = 0; i < 3; ++i)
    cmd.aim[i] = QuantizeCoord(aim_point[i]);
  cmd.view_time = static_cast<uint32_t>(last_render_tick_ * kViewTimeScale);
  ++ticks_since_fire_;
  const bool firing = fire && CanFire();
  if (firing) {
    cmd.buttons |= kButtonFire;
    ticks_since_fire_ = 0;
    ++stats_.shots_fired;
  }
  if (have_baseline_) StepPlayer(*world_, params_, cmd, &predicted_);
  predicted_yaw_ = DequantizeYaw(cmd.yaw);
  if (firing) stats_.last_fire_sequence = cmd.sequence;
  if (firing && have_baseline_ && options_.measure_hit_agreement) CheckShotAgainstView(cmd);
  history_.push_back({cmd, predicted_, have_baseline_});
  while (history_.size() > kMaxHistory)
    history_.pop_front();

  // Inputs go out every input_send_interval ticks, each packet repeating the newest few so a
  // lost packet costs nothing.
  const int interval = options_.input_send_interval > 0 ? options_.input_send_interval
                       : TickRate() <= 40               ? 1
                                                        : 2;
  if (cmd.sequence % static_cast<uint32_t>(interval) != 0) return;
  InputPacket packet;
  packet.ack_tick = frames_.empty() ? 0 : frames_.back().tick;
  const size_t count = std::min(history_.size(), kRedundantInputs);
  std::vector<InputCmd> recent;
  for (size_t i = history_.size() - count; i < history_.size(); ++i) {
    recent.push_back(history_[i].cmd);
  }
  EncodeInputs(recent, &packet.payload);
  SendMessage(packet);
  transport_->Flush(now_s);
  ++stats_.inputs_sent;
}

void ClientSession::Disconnect() {
  if (transport_ == nullptr || state_ == ConnectionState::kRefused ||
      state_ == ConnectionState::kTimedOut || state_ == ConnectionState::kDisconnected) {
    return;
  }
  transport_->Disconnect(static_cast<uint32_t>(DisconnectReason::kClientQuit));
  state_ = ConnectionState::kDisconnected;
}

double ClientSession::InterpolationDelay() const {
  return ViewDelay(options_.interpolation_delay_s, welcome_.snapshot_rate);
}

double ClientSession::EstimatedServerTick(double now_s) const {
  return (now_s + clock_offset_s_) * std::max<uint16_t>(welcome_.tick_rate, 1);
}

uint32_t ClientSession::RttMs() const {
  return transport_ != nullptr ? transport_->RttMs() : 0;
}

void ClientSession::Sample(double now_s, WorldView* view) {
  view->players.clear();
  view->targets.clear();
  const double tick_rate = std::max<uint16_t>(welcome_.tick_rate, 1);

  PlayerView local;
  local.id = player_id_;
  local.name = name_;
  local.position = predicted_.position;
  local.velocity = predicted_.velocity;
  local.yaw = predicted_yaw_;
  local.aim_point = history_.empty() ? predicted_.position : AimPoint(history_.back().cmd);
  local.grounded = predicted_.grounded;
  local.is_local = true;
  local.score = score_;
  local.round_score = round_score_;
  view->players.push_back(local);
  if (frames_.empty()) {
    last_view_ = *view;
    return;
  }

  // Nothing happened before the server's first tick: early in a match the view starts there, as
  // the server's rewind does.
  const double render_tick =
      std::max(0.0, EstimatedServerTick(now_s) - InterpolationDelay() * tick_rate);
  last_render_tick_ = render_tick;
  view->render_tick = render_tick;
  view->round = latest_.round;
  view->phase = latest_.phase;
  view->phase_time_left_s = latest_.phase_ms_left / 1000.0;

  // Bracketing snapshots a <= render_tick <= b.
  const SnapshotFrame* a = &frames_.front();
  const SnapshotFrame* b = &frames_.front();
  double t = 0.0;
  double extrapolate_s = 0.0;
  if (render_tick >= frames_.back().tick) {
    a = b = &frames_.back();
    extrapolate_s = std::min((render_tick - a->tick) / tick_rate, options_.max_extrapolation_s);
    // One underrun per episode of running past the newest snapshot while a remote player is
    // moving in it. When nobody moves the server sends only heartbeats and there is nothing to
    // show between them.
    bool moving = false;
    for (const EntityState& e : a->entities) {
      if (e.id != player_id_ && (e.vel[0] != 0 || e.vel[1] != 0 || e.vel[2] != 0)) moving = true;
    }
    const bool underrun = moving && render_tick > a->tick + 1e-6;
    if (underrun && !in_underrun_) ++stats_.interpolation_underruns;
    in_underrun_ = underrun;
  } else if (render_tick > frames_.front().tick) {
    for (size_t i = 1; i < frames_.size(); ++i) {
      if (frames_[i].tick >= render_tick) {
        a = &frames_[i - 1];
        b = &frames_[i];
        break;
      }
    }
    // After a quiet gap (the server skips snapshots when nothing moves) the change happened
    // within the last snapshot interval, so interpolate over that interval only.
    const double interval =
        tick_rate / std::max<double>(welcome_.snapshot_rate > 0 ? welcome_.snapshot_rate : 30, 1);
    const double start = std::max<double>(a->tick, static_cast<double>(b->tick) - interval);
    t = std::clamp((render_tick - start) / std::max(1e-9, b->tick - start), 0.0, 1.0);
    in_underrun_ = false;
  }
  const float tf = static_cast<float>(t);

  for (const EntityState& eb : b->entities) {
    if (eb.id == player_id_) continue;
    const EntityState* ea = &eb;
    for (const EntityState& candidate : a->entities) {
      if (candidate.id == eb.id) ea = &candidate;
    }
    PlayerView p;
    p.id = eb.id;
    const auto name = names_.find(eb.id);
    p.name = name != names_.end() ? name->second : "?";
    const glm::vec3 vel_b = Dequantize(eb.vel);
    p.position = glm::mix(Dequantize(ea->pos), Dequantize(eb.pos), tf) +
                 vel_b * static_cast<float>(extrapolate_s);
    p.velocity = glm::mix(Dequantize(ea->vel), vel_b, tf);
    p.yaw = LerpAngle(DequantizeYaw(ea->yaw), DequantizeYaw(eb.yaw), tf);
    const glm::vec3 aim_a(DequantizeAim(ea->aim[0]), DequantizeAim(ea->aim[1]),
                          DequantizeAim(ea->aim[2]));
    const glm::vec3 aim_b(DequantizeAim(eb.aim[0]), DequantizeAim(eb.aim[1]),
                          DequantizeAim(eb.aim[2]));
    p.aim_point = glm::mix(aim_a, aim_b, tf);
    p.grounded = (eb.flags & kSnapGrounded) != 0;
    p.score = eb.score;
    p.round_score = eb.round_score;
    view->players.push_back(p);
  }
  const size_t target_count = std::min(a->targets.size(), b->targets.size());
  for (size_t i = 0; i < target_count; ++i) {
    TargetView tv;
    // With the level, rail targets are placed exactly for the view time (snapshots may be a
    // heartbeat apart); without it, interpolated between snapshots.
    if (level_ != nullptr && i < level_->targets.size()) {
      tv.position = TargetPositionAt(level_->targets[i], render_tick / tick_rate);
    } else {
      tv.position = glm::mix(Dequantize(a->targets[i].pos), Dequantize(b->targets[i].pos), tf);
    }
    tv.active = ((latest_.active_targets >> i) & 1u) != 0;
    view->targets.push_back(tv);
  }
  last_view_ = *view;
}

std::vector<ShotEvent> ClientSession::TakeShots() {
  return std::exchange(shots_, {});
}
std::vector<ScoreEvent> ClientSession::TakeScores() {
  return std::exchange(scores_, {});
}
std::vector<RoundEvent> ClientSession::TakeRounds() {
  return std::exchange(rounds_, {});
}

}  // namespace howl
