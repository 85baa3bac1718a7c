#include "server/server.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "common/core/log.hpp"
#include "common/net/transport.hpp"
#include "common/sim/hitscan.hpp"
#include "common/sim/player_input.hpp"

namespace howl {
namespace {

// Peer slots beyond max_players, so a connection to a full server is answered with a reason
// instead of being ignored by ENet.
constexpr size_t kExtraPeerSlots = 8;
// Inputs a client may bank while its packets are late; bounds catch-up bursts so no client
// simulates faster than the tick rate over any window longer than this.
constexpr int kMaxInputCredit = 4;
constexpr size_t kMaxQueuedInputs = 16;
// Snapshots kept per client as possible delta baselines (as Quake 3's PACKET_BACKUP).
constexpr size_t kSnapshotHistory = 32;

std::string SanitizeName(const std::string& raw, uint8_t id) {
  std::string name;
  for (char c : raw) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    if (ok && name.size() < kMaxNameBytes) name.push_back(c);
  }
  if (name.empty()) name = "player-" + std::to_string(id);
  return name;
}

double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
}

}  // namespace

bool ValidateServerConfig(const ServerConfig& c, std::string* error) {
  if (c.max_players < 1 || c.max_players > kMaxPlayers) {
    *error = "--max-players must be between 1 and " + std::to_string(kMaxPlayers);
    return false;
  }
  if (c.tick_rate < 10 || c.tick_rate > 240) {
    *error = "--tick-rate must be between 10 and 240";
    return false;
  }
  if (c.snapshot_rate < 1 || c.snapshot_rate > c.tick_rate) {
    *error = "--snapshot-rate must be between 1 and the tick rate";
    return false;
  }
  if (c.name.empty() || c.name.size() > kMaxServerNameBytes) {
    *error = "--name must be 1 to " + std::to_string(kMaxServerNameBytes) + " characters";
    return false;
  }
  if (c.level_path.empty()) {
    *error = "--level must name a level file";
    return false;
  }
  return true;
}

Server::Server() = default;

Server::~Server() {
  if (host_ != nullptr) enet_host_destroy(host_);
}

bool Server::Start(const ServerConfig& config, std::string* error) {
  if (!ValidateServerConfig(config, error)) return false;
  config_ = config;
  if (!LoadLevel(config.level_path, &level_, error)) return false;
  if (level_.spawns.empty()) {
    *error = config.level_path + ": level has no spawn points";
    return false;
  }
  for (int i = 0; i < 3; ++i) {
    // Snapshots quantize coordinates to int16 steps of 1/256 m.
    if (std::fabs(level_.bounds_min[i]) > 127.0f || std::fabs(level_.bounds_max[i]) > 127.0f) {
      *error = config.level_path + ": level extends past +-127 m, the snapshot grid";
      return false;
    }
  }
  world_.Build(level_.positions, level_.indices);
  move_params_.tick_dt = 1.0f / static_cast<float>(config.tick_rate);
  fire_cooldown_ticks_ =
      static_cast<uint64_t>(std::ceil(kFireCooldown * static_cast<float>(config.tick_rate)));
  match_ = std::make_unique<Match>(level_.targets.size(), config.intermission_s);
  host_ =
      CreateServerHost(config.bind_host, config.port, config.max_players + kExtraPeerSlots, error);
  if (host_ == nullptr) return false;
  clients_.assign(host_->peerCount, Client{});
  Log("start name=\"" + config.name + "\" port=" + std::to_string(Port()) +
      " level=" + config.level_path + " max_players=" + std::to_string(config.max_players) +
      " tick_rate=" + std::to_string(config.tick_rate) + " snapshot_rate=" +
      std::to_string(config.snapshot_rate) + " targets=" + std::to_string(level_.targets.size()));
  return true;
}

uint16_t Server::Port() const {
  return host_ != nullptr ? host_->address.port : 0;
}

double Server::Now() const {
  return static_cast<double>(tick_) / config_.tick_rate;
}

size_t Server::PlayerCount() const {
  return static_cast<size_t>(
      std::count_if(clients_.begin(), clients_.end(), [](const Client& c) { return c.joined; }));
}

void Server::Log(const std::string& text) const {
  if (config_.log_to_stdout) LogLine("server", text);
}

Server::Client* Server::FindClient(ENetPeer* peer) {
  const size_t index = static_cast<size_t>(peer - host_->peers);
  if (index >= clients_.size() || clients_[index].peer != peer) return nullptr;
  return &clients_[index];
}

void Server::Run(const std::atomic<bool>& stop) {
  using Clock = std::chrono::steady_clock;
  const auto tick_length = std::chrono::nanoseconds(1'000'000'000LL / config_.tick_rate);
  auto next_tick = Clock::now();
  const double cpu_start = CpuSeconds();
  const auto wall_start = Clock::now();
  while (!stop.load(std::memory_order_relaxed)) {
    const auto now = Clock::now();
    if (now < next_tick) {
      const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next_tick - now);
      // Short waits keep the stop flag responsive; ENet wakes early on traffic.
      Service(static_cast<uint32_t>(std::clamp<int64_t>(wait.count(), 0, 5)));
      continue;
    }
    Tick();
    next_tick += tick_length;
    // After a stall, resume from now rather than simulating a burst of catch-up ticks.
    if (Clock::now() - next_tick > std::chrono::milliseconds(250)) next_tick = Clock::now();
  }
  const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
  const double cpu = CpuSeconds() - cpu_start;
  char stats[256];
  std::snprintf(stats, sizeof(stats),
                "stats ticks=%llu snapshots=%llu full_snapshots=%llu snapshot_payload_bytes=%llu "
                "shots=%llu malformed=%llu refused=%llu wall_s=%.2f cpu_s=%.3f cpu_pct=%.2f",
                static_cast<unsigned long long>(stats_.ticks),
                static_cast<unsigned long long>(stats_.snapshots_sent),
                static_cast<unsigned long long>(stats_.full_snapshots),
                static_cast<unsigned long long>(stats_.snapshot_bytes),
                static_cast<unsigned long long>(stats_.shots),
                static_cast<unsigned long long>(stats_.malformed_packets),
                static_cast<unsigned long long>(stats_.refused), wall, cpu,
                wall > 0 ? 100.0 * cpu / wall : 0.0);
  Log(stats);
  Shutdown(DisconnectReason::kServerShutdown);
}

void Server::Service(uint32_t timeout_ms) {
  ENetEvent event;
  int result = enet_host_service(host_, &event, timeout_ms);
  while (result > 0) {
    switch (event.type) {
      case ENET_EVENT_TYPE_CONNECT:
        HandleConnect(event.peer, event.data);
        break;
      case ENET_EVENT_TYPE_DISCONNECT:
        HandleDisconnect(event.peer);
        break;
      case ENET_EVENT_TYPE_RECEIVE:
        HandleReceive(event.peer, event.packet);
        enet_packet_destroy(event.packet);
        break;
      case ENET_EVENT_TYPE_NONE:
        break;
    }
    result = enet_host_check_events(host_, &event);
  }
}

void Server::HandleConnect(ENetPeer* peer, uint32_t data) {
  const std::string address = AddressToString(peer->address);
  if (data != ConnectData()) {
    ++stats_.refused;
    Log("refuse addr=" + address + " reason=\"" + ReasonText(DisconnectReason::kVersionMismatch) +
        "\"");
    enet_peer_disconnect(peer, static_cast<uint32_t>(DisconnectReason::kVersionMismatch));
    return;
  }
  const size_t connected = static_cast<size_t>(std::count_if(
      clients_.begin(), clients_.end(), [](const Client& c) { return c.peer != nullptr; }));
  const size_t index = static_cast<size_t>(peer - host_->peers);
  if (connected >= config_.max_players || index >= clients_.size()) {
    ++stats_.refused;
    Log("refuse addr=" + address + " reason=\"" + ReasonText(DisconnectReason::kServerFull) + "\"");
    enet_peer_disconnect(peer, static_cast<uint32_t>(DisconnectReason::kServerFull));
    return;
  }
  // Dead peers are noticed within seconds rather than ENet's 30 s default.
  enet_peer_timeout(peer, 0, 3000, 8000);
  Client& client = clients_[index];
  client = Client{};
  client.peer = peer;
  client.id = static_cast<uint8_t>(index);
  client.connected_at_s = Now();
  client.address = address;
}

void Server::HandleDisconnect(ENetPeer* peer) {
  Client* client = FindClient(peer);
  if (client == nullptr) return;
  if (client->joined) {
    const PlayerScore score = match_->ScoreOf(client->id);
    Log("leave id=" + std::to_string(client->id) + " name=" + client->name +
        " score=" + std::to_string(score.total));
    match_->RemovePlayer(client->id);
    PlayerLeft left;
    left.id = client->id;
    left.reason = static_cast<uint32_t>(DisconnectReason::kClientQuit);
    client->joined = false;
    Broadcast(Encode(left), kChannelReliable);
  }
  *client = Client{};
}

void Server::Drop(Client& client, DisconnectReason reason, const std::string& why) {
  Log("drop id=" + std::to_string(client.id) + " addr=" + client.address + " reason=\"" +
      ReasonText(reason) + "\" detail=\"" + why + "\"");
  if (client.joined) {
    const PlayerScore score = match_->ScoreOf(client.id);
    Log("leave id=" + std::to_string(client.id) + " name=" + client.name +
        " score=" + std::to_string(score.total));
    match_->RemovePlayer(client.id);
    client.joined = false;
    PlayerLeft left;
    left.id = client.id;
    left.reason = static_cast<uint32_t>(reason);
    Broadcast(Encode(left), kChannelReliable);
  }
  enet_peer_disconnect(client.peer, static_cast<uint32_t>(reason));
  // The slot stays reserved until ENet reports the disconnect; nothing more is read from it.
  client.name.clear();
  client.queue.clear();
  client.connected_at_s = -1.0;
}

void Server::HandleReceive(ENetPeer* peer, const ENetPacket* packet) {
  Client* client = FindClient(peer);
  if (client == nullptr || client->connected_at_s < 0.0) return;
  Message message;
  const char* error = nullptr;
  if (!Decode(std::span<const uint8_t>(packet->data, packet->dataLength), &message, &error)) {
    ++stats_.malformed_packets;
    Drop(*client, DisconnectReason::kMalformedPacket, error);
    return;
  }
  if (!client->joined) {
    if (const auto* hello = std::get_if<Hello>(&message)) {
      HandleHello(*client, *hello);
    } else {
      ++stats_.malformed_packets;
      Drop(*client, DisconnectReason::kMalformedPacket, "message before hello");
    }
    return;
  }
  if (const auto* input = std::get_if<InputPacket>(&message)) {
    HandleInput(*client, *input);
  } else {
    ++stats_.malformed_packets;
    Drop(*client, DisconnectReason::kMalformedPacket, "unexpected message type");
  }
}

void Server::HandleHello(Client& client, const Hello& hello) {
  if (hello.magic != kProtocolMagic || hello.version != kProtocolVersion) {
    ++stats_.refused;
    Drop(client, DisconnectReason::kVersionMismatch,
         "hello version " + std::to_string(hello.version));
    return;
  }
  std::string name = SanitizeName(hello.name, client.id);
  for (const Client& other : clients_) {
    if (other.joined && other.name == name) {
      name = name.substr(0, kMaxNameBytes - 3) + "-" + std::to_string(client.id);
      break;
    }
  }
  client.name = name;
  client.joined = true;
  const SpawnPoint& spawn = level_.spawns[client.id % level_.spawns.size()];
  client.move = MoveState{};
  client.move.position = spawn.position;
  client.yaw = spawn.yaw;
  client.aim_point = MuzzlePosition(spawn.position, spawn.yaw) + YawForward(spawn.yaw) * 10.0f;
  match_->AddPlayer(client.id);

  Welcome welcome;
  welcome.player_id = client.id;
  welcome.tick_rate = static_cast<uint16_t>(config_.tick_rate);
  welcome.snapshot_rate = static_cast<uint16_t>(config_.snapshot_rate);
  welcome.server_tick = static_cast<uint32_t>(tick_);
  welcome.server_name = config_.name;
  const size_t slash = config_.level_path.find_last_of('/');
  welcome.level =
      slash == std::string::npos ? config_.level_path : config_.level_path.substr(slash + 1);
  for (const Client& other : clients_) {
    if (!other.joined) continue;
    welcome.roster.push_back({other.id, other.name, match_->ScoreOf(other.id).total});
  }
  Send(client.peer, welcome);

  PlayerJoined joined;
  joined.id = client.id;
  joined.name = client.name;
  const std::vector<uint8_t> bytes = Encode(joined);
  for (Client& other : clients_) {
    if (other.joined && other.id != client.id) SendBytes(other.peer, kChannelReliable, bytes);
  }
  Log("join id=" + std::to_string(client.id) + " name=" + client.name + " addr=" + client.address);
}

void Server::HandleInput(Client& client, const InputPacket& packet) {
  std::vector<InputCmd> inputs;
  const char* error = nullptr;
  if (!DecodeInputs(packet.payload, &inputs, &error)) {
    ++stats_.malformed_packets;
    Drop(client, DisconnectReason::kMalformedPacket, error);
    return;
  }
  // An ack can only name a snapshot that was sent.
  if (packet.ack_tick <= tick_ && packet.ack_tick > client.acked_tick) {
    client.acked_tick = packet.ack_tick;
  }
  uint32_t newest = client.queue.empty() ? client.last_input : client.queue.back().sequence;
  for (const InputCmd& cmd : inputs) {
    if (cmd.sequence <= newest) continue;  // redundant copy of one we already have
    client.queue.push_back(cmd);
    newest = cmd.sequence;
  }
  // A client sending faster than the tick rate only fills its queue; the oldest are discarded.
  while (client.queue.size() > kMaxQueuedInputs)
    client.queue.pop_front();
}

void Server::SimulateInput(Client& client, const InputCmd& cmd) {
  StepPlayer(world_, move_params_, cmd, &client.move);
  client.yaw = DequantizeYaw(cmd.yaw);
  client.aim_point = AimPoint(cmd);
  client.last_input = cmd.sequence;
  ++client.input_ticks;
  if ((cmd.buttons & kButtonFire) != 0) Fire(client, cmd);
}

void Server::Fire(Client& client, const InputCmd& cmd) {
  // The cooldown counts the shooter's simulated inputs, not server ticks, so jitter that makes the
  // server simulate two inputs in one tick does not eat a legitimate shot; input credit bounds
  // how fast those inputs can come.
  if (client.has_fired && client.input_ticks - client.last_fire_input < fire_cooldown_ticks_) {
    return;
  }
  const glm::vec3 origin = MuzzlePosition(client.move.position, client.yaw);
  // Lag compensation: moving targets and other players as the shooter saw them, at the view
  // time it reported, never further back than max_rewind_s. Static geometry is not rewound.
  double view_tick = static_cast<double>(tick_);
  if (config_.lag_compensation) {
    const double reported = static_cast<double>(cmd.view_time) / kViewTimeScale;
    const double earliest = static_cast<double>(tick_) - config_.max_rewind_s * config_.tick_rate;
    view_tick = std::clamp(reported, std::max(earliest, 0.0), static_cast<double>(tick_));
  }
  std::vector<ShotTarget> targets;
  targets.reserve(level_.targets.size());
  for (const TargetSpec& t : level_.targets) {
    targets.push_back({TargetPositionAt(t, view_tick / config_.tick_rate), t.radius});
  }
  std::vector<ShotPlayer> players;
  RewoundPlayers(view_tick, client.id, &players);
  ShotResult result;
  if (!ResolveShot(world_, move_params_, origin, AimPoint(cmd), targets, players, &result)) return;
  client.has_fired = true;
  client.last_fire_input = client.input_ticks;
  ++stats_.shots;

  ShotEvent shot;
  shot.shooter = client.id;
  shot.server_tick = static_cast<uint32_t>(tick_);
  shot.input_sequence = cmd.sequence;
  shot.origin = origin;
  shot.end = result.end;
  shot.hit = result.hit;
  shot.hit_index = result.index;
  Broadcast(Encode(shot), kChannelReliable);
  if (result.hit == HitKind::kTarget) match_->OnTargetHit(client.id, result.index, Now(), &events_);
}

void Server::ApplyMatchEvents() {
  for (const MatchEvent& e : events_) {
    switch (e.kind) {
      case MatchEvent::Kind::kScored: {
        const PlayerScore score = match_->ScoreOf(e.player);
        const Client& c = clients_[e.player];
        Log("score id=" + std::to_string(e.player) + " name=" + c.name +
            " target=" + level_.targets[e.target].name + " total=" + std::to_string(score.total) +
            " round=" + std::to_string(score.round));
        ScoreEvent msg;
        msg.player = e.player;
        msg.target = e.target;
        msg.score = score.total;
        msg.round_score = score.round;
        Broadcast(Encode(msg), kChannelReliable);
        break;
      }
      case MatchEvent::Kind::kRoundEnded: {
        RoundEvent msg;
        msg.round = e.round;
        msg.phase = RoundPhase::kIntermission;
        msg.phase_ms = static_cast<uint16_t>(config_.intermission_s * 1000.0);
        std::string line = "round " + std::to_string(e.round) + " ended scores=";
        bool first = true;
        for (const auto& [id, score] : match_->Scores()) {
          msg.scores.push_back({id, clients_[id].name, score.round});
          line += (first ? "" : ",") + clients_[id].name + ":" + std::to_string(score.round);
          first = false;
        }
        Log(line);
        Broadcast(Encode(msg), kChannelReliable);
        break;
      }
      case MatchEvent::Kind::kRoundStarted: {
        RoundEvent msg;
        msg.round = e.round;
        msg.phase = RoundPhase::kPlaying;
        Log("round " + std::to_string(e.round) + " started");
        Broadcast(Encode(msg), kChannelReliable);
        break;
      }
    }
  }
  events_.clear();
}

void Server::Tick() {
  Service(0);
  for (Client& client : clients_) {
    if (client.peer != nullptr && !client.joined && client.connected_at_s >= 0.0 &&
        Now() - client.connected_at_s > config_.hello_timeout_s) {
      Drop(client, DisconnectReason::kHelloTimeout, "no hello");
    }
  }
  for (Client& client : clients_) {
    if (!client.joined) continue;
    client.input_credit = std::min(client.input_credit + 1, kMaxInputCredit);
    while (client.input_credit > 0 && !client.queue.empty()) {
      const InputCmd cmd = client.queue.front();
      client.queue.pop_front();
      --client.input_credit;
      SimulateInput(client, cmd);
    }
  }
  match_->Update(Now(), &events_);
  ApplyMatchEvents();
  RecordHistory();
  snapshot_accumulator_ +=
      static_cast<double>(config_.snapshot_rate) / static_cast<double>(config_.tick_rate);
  if (snapshot_accumulator_ >= 1.0) {
    snapshot_accumulator_ -= 1.0;
    SendSnapshots();
  }
  enet_host_flush(host_);
  ++tick_;
  ++stats_.ticks;
}

void Server::RecordHistory() {
  HistoryEntry entry;
  entry.tick = tick_;
  for (const Client& c : clients_) {
    if (c.joined) entry.feet.emplace_back(c.id, c.move.position);
  }
  history_.push_back(std::move(entry));
  while (history_.size() > static_cast<size_t>(config_.tick_rate) + 1)
    history_.pop_front();
}

void Server::RewoundPlayers(double tick, uint8_t shooter, std::vector<ShotPlayer>* out) const {
  out->clear();
  // Entries bracketing `tick`; players present in both are interpolated, others taken as they
  // were in the later one. Without history (or at the present), current positions.
  const HistoryEntry* a = nullptr;
  const HistoryEntry* b = nullptr;
  for (const HistoryEntry& e : history_) {
    if (static_cast<double>(e.tick) <= tick) a = &e;
    if (static_cast<double>(e.tick) >= tick) {
      b = &e;
      break;
    }
  }
  if (a == nullptr || b == nullptr || static_cast<double>(tick_) <= tick) {
    for (const Client& c : clients_) {
      if (c.joined && c.id != shooter) out->push_back({c.id, c.move.position});
    }
    return;
  }
  const float t = b->tick == a->tick ? 0.0f
                                     : static_cast<float>((tick - static_cast<double>(a->tick)) /
                                                          static_cast<double>(b->tick - a->tick));
  for (const auto& [id, feet_b] : b->feet) {
    if (id == shooter || !clients_[id].joined) continue;
    glm::vec3 feet = feet_b;
    for (const auto& [id_a, feet_a] : a->feet) {
      if (id_a == id) feet = feet_a + (feet_b - feet_a) * t;
    }
    out->push_back({id, feet});
  }
}

void Server::SendSnapshots() {
  SnapshotFrame frame;
  frame.tick = static_cast<uint32_t>(tick_);
  frame.round = match_->Round();
  frame.phase = match_->Phase();
  frame.phase_ms_left = static_cast<uint16_t>(match_->PhaseTimeLeft(Now()) * 1000.0);
  frame.active_targets = match_->ActiveMask();
  for (const Client& c : clients_) {
    if (!c.joined) continue;
    EntityState e;
    e.id = c.id;
    for (int i = 0; i < 3; ++i) {
      e.pos[i] = QuantizeCoord(c.move.position[i]);
      e.vel[i] = QuantizeCoord(c.move.velocity[i]);
      e.aim[i] = QuantizeAim(c.aim_point[i]);
    }
    e.yaw = QuantizeYaw(c.yaw);
    e.flags = c.move.grounded ? kSnapGrounded : 0;
    const PlayerScore score = match_->ScoreOf(c.id);
    e.score = score.total;
    e.round_score = score.round;
    frame.entities.push_back(e);
  }
  for (const TargetSpec& t : level_.targets) {
    const glm::vec3 pos = TargetPositionAt(t, Now());
    TargetSnap ts;
    for (int i = 0; i < 3; ++i)
      ts.pos[i] = QuantizeCoord(pos[i]);
    frame.targets.push_back(ts);
  }
  const EntityState default_entity{};
  for (Client& c : clients_) {
    if (!c.joined) continue;
    SnapshotFrame own = frame;
    own.last_input = c.last_input;
    for (EntityState& e : own.entities) {
      for (int i = 0; i < 3; ++i) {
        e.normal[i] =
            e.id == c.id ? QuantizeNormal(c.move.ground_normal[i]) : default_entity.normal[i];
      }
    }
    // The newest snapshot the client acknowledged is the baseline, if it is still kept.
    const SnapshotFrame* baseline = nullptr;
    for (const SnapshotFrame& sent : c.sent) {
      if (sent.tick == c.acked_tick) baseline = &sent;
    }
    Snapshot msg;
    msg.server_tick = own.tick;
    msg.baseline_tick = baseline != nullptr ? baseline->tick : 0;
    EncodeSnapshotFrame(own, baseline, c.id, config_.tick_rate, &msg.payload);
    if (baseline == nullptr) ++stats_.full_snapshots;
    stats_.snapshot_bytes += msg.payload.size();
    Send(c.peer, msg);
    ++stats_.snapshots_sent;
    c.sent.push_back(std::move(own));
    while (c.sent.size() > kSnapshotHistory)
      c.sent.pop_front();
  }
}

void Server::Broadcast(const std::vector<uint8_t>& bytes, int channel) {
  for (const Client& c : clients_) {
    if (c.joined) SendBytes(c.peer, channel, bytes);
  }
}

void Server::Shutdown(DisconnectReason reason) {
  if (host_ == nullptr) return;
  size_t pending = 0;
  for (Client& c : clients_) {
    if (c.peer == nullptr) continue;
    enet_peer_disconnect(c.peer, static_cast<uint32_t>(reason));
    ++pending;
  }
  Log("shutdown reason=\"" + std::string(ReasonText(reason)) +
      "\" clients=" + std::to_string(pending));
  // Give the disconnects up to 300 ms to be acknowledged so clients learn why.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
  ENetEvent event;
  while (pending > 0 && std::chrono::steady_clock::now() < deadline) {
    if (enet_host_service(host_, &event, 10) > 0) {
      if (event.type == ENET_EVENT_TYPE_DISCONNECT) --pending;
      if (event.type == ENET_EVENT_TYPE_RECEIVE) enet_packet_destroy(event.packet);
    }
  }
  enet_host_flush(host_);
  for (Client& c : clients_)
    c = Client{};
  enet_host_destroy(host_);
  host_ = nullptr;
}

}  // namespace howl
