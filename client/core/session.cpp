#include "client/core/session.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "common/core/log.hpp"
#include "common/net/enet_transport.hpp"
#include "common/sim/hitscan.hpp"
#include "common/sim/movement_step.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl {
namespace {

// Interpolation's own_id when no player is left out (a demo shows the recorded player too).
constexpr uint8_t kNoPlayer = 0xFF;
// Farther than this in one tick is a respawn, not motion, metres (as TickAnimator::kTeleport_m).
constexpr float kOwnTeleport_m = 3.0f;
constexpr size_t kMaxSnapshots = 32;  // baselines and the interpolation buffer
// Players per snapshot tick for SampleTick: two seconds at 30 Hz snapshots.
constexpr size_t kMaxTickStates = 64;
constexpr size_t kRedundantInputs = 6;  // inputs repeated in each packet
// Own shots remembered for the server's answer: at the 0.25 s cooldown, 16 s of them.
constexpr size_t kMaxFiredShots = 64;
// How long a leaving client waits for its disconnect to reach the server, milliseconds.
constexpr uint32_t kLeaveLinger_ms = 100;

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
    : world_(world), level_(level), prediction_(world, params) {}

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

void ClientSession::RecordTo(std::unique_ptr<DemoRecorder> recorder) {
  recorder_ = std::move(recorder);
}

bool ClientSession::FinishRecording(std::string* error) {
  return recorder_ == nullptr || recorder_->Finish(error);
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
    if (recorder_ != nullptr) recorder_->Event(now_s, event);
    switch (event.kind) {
      case NetEvent::Kind::kConnect: {
        if (state_ != ConnectionState::kConnecting) break;
        state_ = ConnectionState::kJoining;
        Hello hello;
        hello.version = options_.hello_version;
        hello.name = name_;
        hello.flags = options_.bot ? kHelloBot : 0;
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
          last_heard_s_ = now_s;
          HandlePacket(event.bytes, now_s);
        }
        break;
      case NetEvent::Kind::kNone:
        break;
    }
  }
  // Checked after the receive loop: a client that stalled itself finds the server's packets
  // waiting, and is not fooled into calling a live server dead.
  if (state_ == ConnectionState::kConnected && options_.silence_timeout_s > 0.0 &&
      now_s - last_heard_s_ > options_.silence_timeout_s) {
    transport_->Reset();
    Fail(ConnectionState::kTimedOut, DisconnectReason::kNone);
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
    prediction_.SetTickRate(std::max<uint16_t>(welcome->tick_rate, 1));
    fire_cooldown_ticks_ =
        static_cast<uint32_t>(std::ceil(kFireCooldown * static_cast<float>(welcome->tick_rate)));
    names_.clear();
    for (const RosterEntry& r : welcome->roster)
      names_[r.id] = r.name;
    // A demo's recording client named itself in the Hello, which it sent; a server's recording
    // watches as nobody.
    if (!options_.watch_only) names_[player_id_] = name_;
    state_ = ConnectionState::kConnected;
    if (recorder_ != nullptr) {
      std::string error;
      const uint32_t checksum = level_ != nullptr ? FileChecksum(level_->path) : 0;
      if (!recorder_->Begin(welcome->level, checksum, welcome->tick_rate, welcome->snapshot_rate,
                            name_, &error)) {
        LogLine("demo", error + "; not recording", stderr);
      }
    }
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
      agreement_.OnServerShot(*shot);
      for (const FiredShot& f : fired_) {
        if (f.sequence != shot->input_sequence) continue;
        const double error = glm::length(f.origin - shot->origin);
        ++stats_.beam_origins_checked;
        if (error > 0.01) ++stats_.beam_origins_off;
        stats_.beam_origin_error_sum += error;
        stats_.beam_origin_error_max = std::max(stats_.beam_origin_error_max, error);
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
  } else if (auto* pings = std::get_if<PingTable>(&message)) {
    pings_.clear();
    for (const PingEntry& p : pings->players)
      pings_[p.id] = p.rtt_ms;
  }
  // Keep event queues bounded if the owner never takes them.
  if (shots_.size() > 256) shots_.erase(shots_.begin(), shots_.begin() + 128);
  if (scores_.size() > 256) scores_.erase(scores_.begin(), scores_.begin() + 128);
  if (rounds_.size() > 64) rounds_.erase(rounds_.begin(), rounds_.begin() + 32);
}

void ClientSession::HandleSnapshot(const Snapshot& snap, double now_s) {
  if (state_ != ConnectionState::kConnected) return;
  if (snap.server_tick > newest_snapshot_tick_) {
    if (newest_snapshot_tick_ > 0) {
      // Snapshot ticks in [a, b) number floor(b * rate / tick_rate) - floor(a * rate / tick_rate).
      const uint64_t tr = std::max<uint64_t>(welcome_.tick_rate, 1), sr = welcome_.snapshot_rate;
      stats_.snapshots_missed += snap.server_tick * sr / tr - (newest_snapshot_tick_ + 1) * sr / tr;
    }
    newest_snapshot_tick_ = snap.server_tick;
    ++stats_.snapshots_arrived;
  }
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
  std::vector<SnapshotFrame> older;
  if (!DecodeSnapshotHistory(snap.history, frame, tick_rate, &older, &error)) {
    transport_->Disconnect(static_cast<uint32_t>(DisconnectReason::kMalformedPacket));
    Fail(ConnectionState::kRefused, DisconnectReason::kMalformedPacket);
    return;
  }
  KeepTickState(frame.tick, frame.entities);
  for (SnapshotFrame& f : older)
    KeepTickState(f.tick, std::move(f.entities));
  ++stats_.snapshots;
  stats_.snapshot_payload_bytes += snap.payload.size() + snap.history.size();
  clock_.OnSnapshot(snap.server_tick, tick_rate, now_s);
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
  prediction_.Reconcile(server_state, latest_.last_input);
}

bool ClientSession::CanFire() const {
  return ticks_since_fire_ >= fire_cooldown_ticks_;
}

void ClientSession::SendInput(float forward, float right, float yaw, const glm::vec3& aim_point,
                              bool fire, double now_s) {
  if (state_ != ConnectionState::kConnected || options_.watch_only) return;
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
  prediction_.Predict(cmd);
  predicted_yaw_ = DequantizeYaw(cmd.yaw);
  if (firing) stats_.last_fire_sequence = cmd.sequence;
  fired_last_input_ = firing;
  if (firing) {
    // The server fires after this input's movement, from the dequantized yaw and aim point.
    fired_gun_ =
        ComputeGunPose(prediction_.State().position, DequantizeYaw(cmd.yaw), AimPoint(cmd));
    fired_.push_back({cmd.sequence, fired_gun_.muzzle});
    while (fired_.size() > kMaxFiredShots)
      fired_.pop_front();
  }
  if (firing && prediction_.HasStart() && options_.measure_hit_agreement) {
    // The same hit-scan the server runs, against what this client shows.
    agreement_.OnFire(*world_, prediction_.Params(), level_, last_view_, fired_gun_, cmd);
  }

  // Inputs go out every input_send_interval ticks, each packet repeating the newest few so a
  // lost packet costs nothing.
  const int interval = options_.input_send_interval > 0 ? options_.input_send_interval
                       : TickRate() <= 40               ? 1
                                                        : 2;
  if (cmd.sequence % static_cast<uint32_t>(interval) != 0) return;
  InputPacket packet;
  packet.ack_tick = frames_.empty() ? 0 : frames_.back().tick;
  std::vector<InputCmd> recent;
  prediction_.Recent(kRedundantInputs, &recent);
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
  return clock_.ServerTick(now_s, std::max<uint16_t>(welcome_.tick_rate, 1));
}

SessionStats ClientSession::Stats() const {
  SessionStats s = stats_;
  s.interpolation_underruns = interpolator_.Underruns();
  s.client_view_hits = agreement_.ViewHits();
  s.client_view_hits_confirmed = agreement_.Confirmed();
  const PredictionStats& p = prediction_.Stats();
  s.reconciliations = p.reconciliations;
  s.prediction_error_sum = p.error_sum_m;
  s.prediction_error_max = p.error_max_m;
  return s;
}

uint32_t ClientSession::RttMs() const {
  return transport_ != nullptr ? transport_->RttMs() : 0;
}

void ClientSession::Sample(double now_s, WorldView* view, double own_fraction) {
  view->players.clear();
  view->targets.clear();
  view->own_fraction = 1.0;
  const double tick_rate = std::max<uint16_t>(welcome_.tick_rate, 1);

  // A demo being watched shows its recorded player from the snapshots, with everyone else.
  const uint8_t own_id = options_.watch_only ? kNoPlayer : player_id_;
  if (!options_.watch_only) {
    PlayerView local;
    local.id = player_id_;
    local.name = name_;
    const MoveState& predicted = prediction_.State();
    const MoveState& before = prediction_.Previous();
    // A respawn is not drawn as a streak across the arena.
    const bool teleported = glm::length(predicted.position - before.position) > kOwnTeleport_m;
    const float t = teleported ? 1.0f : static_cast<float>(std::clamp(own_fraction, 0.0, 1.0));
    view->own_fraction = t;
    local.position = glm::mix(before.position, predicted.position, t);
    local.velocity = glm::mix(before.velocity, predicted.velocity, t);
    local.yaw = predicted_yaw_;
    const InputCmd* newest = prediction_.Newest();
    local.aim_point = newest == nullptr ? predicted.position : AimPoint(*newest);
    local.grounded = predicted.grounded;
    local.is_local = true;
    local.score = score_;
    local.round_score = round_score_;
    view->players.push_back(local);
  }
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

  InterpolationInput in;
  in.frames = &frames_;
  in.render_tick = render_tick;
  in.tick_rate = static_cast<int>(tick_rate);
  in.snapshot_rate = welcome_.snapshot_rate;
  in.own_id = own_id;
  in.max_extrapolation_s = options_.max_extrapolation_s;
  in.level = level_;
  in.names = &names_;
  in.active_targets = latest_.active_targets;
  interpolator_.Sample(in, view);
  last_view_ = *view;
}

void ClientSession::KeepTickState(uint32_t tick, std::vector<EntityState> entities) {
  auto at = std::lower_bound(tick_states_.begin(), tick_states_.end(), tick,
                             [](const SnapshotFrame& f, uint32_t t) { return f.tick < t; });
  if (at != tick_states_.end() && at->tick == tick) return;  // a snapshot or history had it
  // Older than everything kept: a history too late to matter.
  if (at == tick_states_.begin() && tick_states_.size() >= kMaxTickStates) return;
  SnapshotFrame f;
  f.tick = tick;
  f.entities = std::move(entities);
  tick_states_.insert(at, std::move(f));
  while (tick_states_.size() > kMaxTickStates)
    tick_states_.pop_front();
}

bool ClientSession::SampleTick(uint32_t tick, WorldView* view, TickPlayers which) const {
  view->players.clear();
  view->targets.clear();
  if (tick_states_.empty() || tick > tick_states_.back().tick || tick < tick_states_.front().tick)
    return false;
  InterpolationInput in;
  in.frames = &tick_states_;
  in.render_tick = tick;
  in.tick_rate = std::max<uint16_t>(welcome_.tick_rate, 1);
  in.snapshot_rate = welcome_.snapshot_rate;
  const bool own = which == TickPlayers::kOwn;
  if (own && options_.watch_only) return false;
  in.own_id = options_.watch_only || own ? kNoPlayer : player_id_;
  in.max_extrapolation_s = 0.0;
  in.level = level_;
  in.names = &names_;
  in.active_targets = latest_.active_targets;
  Interpolator interpolator;
  interpolator.Sample(in, view);
  if (own) {
    std::erase_if(view->players, [&](const PlayerView& p) { return p.id != player_id_; });
    for (PlayerView& p : view->players)
      p.is_local = true;
  }
  view->render_tick = tick;
  return true;
}

void ClientSession::PredictedTicks(std::vector<PlayerView>* out) const {
  out->clear();
  if (options_.watch_only || tick_states_.empty()) return;
  // The own player as the snapshots will carry it: exact on the ticks the server sends a
  // snapshot, interpolated between them as SampleTick does, from the newest snapshot's state on.
  std::deque<SnapshotFrame> grid;
  SnapshotFrame start;
  start.tick = tick_states_.back().tick;
  for (const EntityState& e : tick_states_.back().entities) {
    if (e.id == player_id_) start.entities.push_back(e);
  }
  if (start.entities.empty()) return;
  // The placement the predicted ticks continue.
  const uint8_t spawn_parity = start.entities.front().flags & kSnapSpawnParity;
  grid.push_back(std::move(start));
  std::vector<EntityState> states;
  for (const Prediction::Pending& p : prediction_.Unacknowledged()) {
    // Inputs the newest snapshot covers wait for the next Reconcile; those sent before the
    // first snapshot were never simulated.
    if (p.cmd.sequence <= latest_.last_input || !p.predicted) continue;
    EntityState e;
    e.id = player_id_;
    const glm::vec3 aim = AimPoint(p.cmd);
    for (int i = 0; i < 3; ++i) {
      e.pos[i] = QuantizeCoord(p.after.position[i]);
      e.vel[i] = QuantizeCoord(p.after.velocity[i]);
      e.aim[i] = QuantizeAim(aim[i]);
    }
    e.yaw = QuantizeYaw(DequantizeYaw(p.cmd.yaw));
    e.flags = static_cast<uint8_t>((p.after.grounded ? kSnapGrounded : 0) | spawn_parity);
    // The server simulates one input a tick: the k-th after the snapshot's lands on the k-th
    // tick after it.
    const uint32_t tick = grid.front().tick + static_cast<uint32_t>(states.size()) + 1;
    states.push_back(e);
    if (IsSnapshotTick(tick, welcome_.tick_rate, welcome_.snapshot_rate)) {
      SnapshotFrame f;
      f.tick = tick;
      f.entities.push_back(e);
      grid.push_back(std::move(f));
    }
  }
  InterpolationInput in;
  in.frames = &grid;
  in.tick_rate = std::max<uint16_t>(welcome_.tick_rate, 1);
  in.snapshot_rate = welcome_.snapshot_rate;
  in.own_id = kNoPlayer;
  in.max_extrapolation_s = 0.0;
  in.names = &names_;
  Interpolator interpolator;
  WorldView view;
  for (size_t k = 0; k < states.size(); ++k) {
    const uint32_t tick = grid.front().tick + static_cast<uint32_t>(k) + 1;
    PlayerView v;
    if (tick <= grid.back().tick) {
      in.render_tick = tick;
      view.players.clear();
      interpolator.Sample(in, &view);
      v = view.players.front();
    } else {
      // Past the last predicted snapshot tick the next one is not known yet: the tick's own
      // state, which others will see interpolated (a tick or two of small differences, until
      // the next snapshot replays them).
      const EntityState& e = states[k];
      v.id = e.id;
      for (int i = 0; i < 3; ++i) {
        v.position[i] = DequantizeCoord(e.pos[i]);
        v.velocity[i] = DequantizeCoord(e.vel[i]);
        v.aim_point[i] = DequantizeAim(e.aim[i]);
      }
      v.yaw = DequantizeYaw(e.yaw);
      v.grounded = (e.flags & kSnapGrounded) != 0;
      v.spawn_parity = (e.flags & kSnapSpawnParity) != 0;
    }
    v.name = name_;
    v.is_local = true;
    out->push_back(std::move(v));
  }
}

bool ClientSession::FiredGun(GunPose* gun) const {
  if (!fired_last_input_) return false;
  *gun = fired_gun_;
  return true;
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
