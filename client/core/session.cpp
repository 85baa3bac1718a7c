#include "client/core/session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <thread>

#include <glm/geometric.hpp>

#include "common/net/transport.hpp"
#include "common/sim/hitscan.hpp"
#include "common/sim/player_input.hpp"

namespace howl {
namespace {

constexpr size_t kMaxHistory = 128;   // unacknowledged inputs kept (about 2 s at 60 Hz)
constexpr size_t kMaxSnapshots = 32;  // interpolation buffer
// Clock offset smoothing: small steps absorb jitter; a jump larger than kClockSnap_s resyncs.
constexpr double kClockSmoothing = 0.05;
constexpr double kClockSnap_s = 0.25;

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

ClientSession::ClientSession(const CollisionWorld* world, MoveParams params)
    : world_(world), params_(params) {}

ClientSession::~ClientSession() {
  if (host_ == nullptr) return;
  if (peer_ != nullptr &&
      (state_ == ConnectionState::kConnected || state_ == ConnectionState::kJoining)) {
    Disconnect();
  }
  // Let a pending disconnect reach the server so it logs the leave at once.
  ENetEvent event;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
  while (peer_ != nullptr && std::chrono::steady_clock::now() < deadline) {
    if (enet_host_service(host_, &event, 5) > 0) {
      if (event.type == ENET_EVENT_TYPE_DISCONNECT) break;
      if (event.type == ENET_EVENT_TYPE_RECEIVE) enet_packet_destroy(event.packet);
    }
  }
  enet_host_destroy(host_);
}

bool ClientSession::Connect(const std::string& address, const std::string& name,
                            const ConnectOptions& options, double now_s, std::string* error) {
  options_ = options;
  name_ = name;
  ENetAddress addr{};
  if (!ParseAddress(address, &addr, error)) return false;
  host_ = CreateClientHost(error);
  if (host_ == nullptr) return false;
  peer_ = enet_host_connect(host_, &addr, kChannelCount, options.connect_data);
  if (peer_ == nullptr) {
    *error = "cannot start a connection to " + address;
    return false;
  }
  enet_peer_timeout(peer_, 0, 3000, 8000);
  state_ = ConnectionState::kConnecting;
  connect_started_s_ = now_s;
  return true;
}

void ClientSession::Fail(ConnectionState state, DisconnectReason reason) {
  state_ = state;
  reason_ = reason;
  peer_ = nullptr;
}

void ClientSession::Poll(double now_s) {
  if (host_ == nullptr) return;
  if (state_ == ConnectionState::kConnecting || state_ == ConnectionState::kJoining) {
    if (now_s - connect_started_s_ > options_.connect_timeout_s) {
      if (peer_ != nullptr) enet_peer_reset(peer_);
      Fail(ConnectionState::kTimedOut, DisconnectReason::kNone);
    }
  }
  ENetEvent event;
  while (host_ != nullptr && enet_host_service(host_, &event, 0) > 0) {
    switch (event.type) {
      case ENET_EVENT_TYPE_CONNECT: {
        state_ = ConnectionState::kJoining;
        Hello hello;
        hello.version = options_.hello_version;
        hello.name = name_;
        Send(peer_, hello);
        break;
      }
      case ENET_EVENT_TYPE_DISCONNECT:
        if (state_ == ConnectionState::kDisconnected) {
          peer_ = nullptr;
        } else if (event.data != 0) {
          Fail(ConnectionState::kRefused, static_cast<DisconnectReason>(event.data));
        } else {
          Fail(ConnectionState::kTimedOut, DisconnectReason::kNone);
        }
        break;
      case ENET_EVENT_TYPE_RECEIVE:
        HandlePacket(event.packet, now_s);
        enet_packet_destroy(event.packet);
        break;
      case ENET_EVENT_TYPE_NONE:
        break;
    }
  }
  if (host_ != nullptr) {
    stats_.bytes_in = host_->totalReceivedData;
    stats_.bytes_out = host_->totalSentData;
  }
}

void ClientSession::HandlePacket(const ENetPacket* packet, double now_s) {
  Message message;
  const char* error = nullptr;
  if (!Decode(std::span<const uint8_t>(packet->data, packet->dataLength), &message, &error)) {
    // A server that sends garbage is not one we can play on.
    enet_peer_disconnect(peer_, static_cast<uint32_t>(DisconnectReason::kMalformedPacket));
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
      if (shot->hit == HitKind::kTarget || shot->hit == HitKind::kPlayer) ++stats_.hits_server;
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
  if (!snapshots_.empty() && snap.server_tick <= snapshots_.back().server_tick) return;
  ++stats_.snapshots;
  const double tick_rate = std::max<uint16_t>(welcome_.tick_rate, 1);
  const double sample = static_cast<double>(snap.server_tick) / tick_rate - now_s;
  if (!clock_synced_ || std::fabs(sample - clock_offset_s_) > kClockSnap_s) {
    clock_offset_s_ = sample;
    clock_synced_ = true;
  } else {
    clock_offset_s_ += (sample - clock_offset_s_) * kClockSmoothing;
  }
  snapshots_.push_back(snap);
  while (snapshots_.size() > kMaxSnapshots)
    snapshots_.pop_front();
  latest_ = snap;
  for (const PlayerSnap& p : snap.players) {
    if (p.id == player_id_) {
      score_ = p.score;
      round_score_ = p.round_score;
    }
  }

  // Reconcile: restart from the server's state after last_input and replay what it has not
  // simulated yet.
  MoveState server_state;
  server_state.position = snap.own_position;
  server_state.velocity = snap.own_velocity;
  server_state.ground_normal = snap.own_ground_normal;
  server_state.grounded = snap.own_grounded != 0;
  while (!history_.empty() && history_.front().cmd.sequence < snap.last_input) {
    history_.pop_front();
  }
  if (!history_.empty() && history_.front().cmd.sequence == snap.last_input) {
    const float error = glm::length(history_.front().after.position - server_state.position);
    ++stats_.reconciliations;
    stats_.prediction_error_sum += error;
    stats_.prediction_error_max = std::max<double>(stats_.prediction_error_max, error);
    history_.pop_front();
  }
  predicted_ = server_state;
  for (PendingInput& pending : history_) {
    SimulateMove(*world_, params_, ToMoveInput(pending.cmd), &predicted_);
    pending.after = predicted_;
  }
  have_baseline_ = true;
}

bool ClientSession::CanFire() const {
  return ticks_since_fire_ >= fire_cooldown_ticks_;
}

void ClientSession::SendInput(float forward, float right, float yaw, const glm::vec3& aim_point,
                              bool fire, double now_s) {
  if (state_ != ConnectionState::kConnected) return;
  InputCmd cmd;
  cmd.sequence = next_sequence_++;
  cmd.forward = QuantizeAxis(forward);
  cmd.right = QuantizeAxis(right);
  cmd.yaw = QuantizeYaw(yaw);
  cmd.aim_point = aim_point;
  cmd.view_tick = static_cast<uint32_t>(std::max(0.0, last_render_tick_));
  ++ticks_since_fire_;
  if (fire && CanFire()) {
    cmd.buttons |= kButtonFire;
    ticks_since_fire_ = 0;
    ++stats_.shots_fired;
  }
  if (have_baseline_) {
    SimulateMove(*world_, params_, ToMoveInput(cmd), &predicted_);
  }
  predicted_yaw_ = DequantizeYaw(cmd.yaw);
  history_.push_back({cmd, predicted_});
  while (history_.size() > kMaxHistory)
    history_.pop_front();

  InputPacket packet;
  const size_t count = std::min(history_.size(), kMaxInputsPerPacket);
  for (size_t i = history_.size() - count; i < history_.size(); ++i) {
    packet.inputs.push_back(history_[i].cmd);
  }
  Send(peer_, packet);
  enet_host_flush(host_);
  ++stats_.inputs_sent;
  (void)now_s;
}

void ClientSession::Disconnect() {
  if (peer_ == nullptr) return;
  enet_peer_disconnect(peer_, static_cast<uint32_t>(DisconnectReason::kClientQuit));
  enet_host_flush(host_);
  state_ = ConnectionState::kDisconnected;
}

double ClientSession::EstimatedServerTick(double now_s) const {
  return (now_s + clock_offset_s_) * std::max<uint16_t>(welcome_.tick_rate, 1);
}

uint32_t ClientSession::RttMs() const {
  return peer_ != nullptr ? peer_->roundTripTime : 0;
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
  local.aim_point = history_.empty() ? predicted_.position : history_.back().cmd.aim_point;
  local.grounded = predicted_.grounded;
  local.is_local = true;
  local.score = score_;
  local.round_score = round_score_;
  view->players.push_back(local);
  if (snapshots_.empty()) return;

  const double render_tick =
      EstimatedServerTick(now_s) - options_.interpolation_delay_s * tick_rate;
  last_render_tick_ = render_tick;
  view->render_tick = render_tick;
  view->round = latest_.round;
  view->phase = latest_.phase;
  view->phase_time_left_s = latest_.phase_ms_left / 1000.0;

  // Bracketing snapshots a <= render_tick <= b.
  const Snapshot* a = &snapshots_.front();
  const Snapshot* b = &snapshots_.front();
  double t = 0.0;
  double extrapolate_s = 0.0;
  if (render_tick >= snapshots_.back().server_tick) {
    a = b = &snapshots_.back();
    extrapolate_s =
        std::min((render_tick - a->server_tick) / tick_rate, options_.max_extrapolation_s);
    // One underrun per episode of running past the newest snapshot.
    const bool underrun = render_tick > a->server_tick + 1e-6;
    if (underrun && !in_underrun_) ++stats_.interpolation_underruns;
    in_underrun_ = underrun;
  } else if (render_tick > snapshots_.front().server_tick) {
    for (size_t i = 1; i < snapshots_.size(); ++i) {
      if (snapshots_[i].server_tick >= render_tick) {
        a = &snapshots_[i - 1];
        b = &snapshots_[i];
        break;
      }
    }
    t = (render_tick - a->server_tick) / static_cast<double>(b->server_tick - a->server_tick);
    in_underrun_ = false;
  }
  const float tf = static_cast<float>(t);

  for (const PlayerSnap& pb : b->players) {
    if (pb.id == player_id_) continue;
    const PlayerSnap* pa = &pb;
    for (const PlayerSnap& candidate : a->players) {
      if (candidate.id == pb.id) pa = &candidate;
    }
    PlayerView p;
    p.id = pb.id;
    const auto name = names_.find(pb.id);
    p.name = name != names_.end() ? name->second : "?";
    const glm::vec3 vel_a = Dequantize(pa->vel);
    const glm::vec3 vel_b = Dequantize(pb.vel);
    p.position = glm::mix(Dequantize(pa->pos), Dequantize(pb.pos), tf) +
                 vel_b * static_cast<float>(extrapolate_s);
    p.velocity = glm::mix(vel_a, vel_b, tf);
    p.yaw = LerpAngle(DequantizeYaw(pa->yaw), DequantizeYaw(pb.yaw), tf);
    p.aim_point = glm::mix(Dequantize(pa->aim), Dequantize(pb.aim), tf);
    p.grounded = (pb.flags & kSnapGrounded) != 0;
    p.score = pb.score;
    p.round_score = pb.round_score;
    view->players.push_back(p);
  }
  const size_t target_count = std::min(a->targets.size(), b->targets.size());
  for (size_t i = 0; i < target_count; ++i) {
    TargetView tv;
    tv.position = glm::mix(Dequantize(a->targets[i].pos), Dequantize(b->targets[i].pos), tf);
    tv.active = ((latest_.active_targets >> i) & 1u) != 0;
    view->targets.push_back(tv);
  }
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
