#include "server/server.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/core/log.hpp"
#include "common/net/transport.hpp"
#include "common/sim/hitscan.hpp"
#include "common/sim/player_input.hpp"

namespace howl {
namespace {

// Peer slots beyond max_players, so a connection to a full server is answered with a reason
// instead of being ignored by ENet.
constexpr size_t kExtraPeerSlots = 64;
// Peers ENet is still handshaking with (perhaps forged connects) are reset after these times, so
// half-open connections cannot hold every slot: the short one only while slots are scarce, since
// an honest handshake over a very lossy link can take several retransmissions.
constexpr double kHalfOpenTimeout_s = 20.0;
constexpr double kHalfOpenTimeoutScarce_s = 1.0;
// Inputs a client may bank while its packets are late; bounds catch-up bursts so no client
// simulates faster than the tick rate over any window longer than this.
constexpr int kMaxInputCredit = 4;
constexpr size_t kMaxQueuedInputs = 32;
// How far (ticks) a client's input sequence may run ahead of the server's clock since its first
// input: network jitter and the first input's own delay.
constexpr uint32_t kSequenceSlack = 60;
// Violation score (each adds 1, halving every second) above which a client is dropped: a steady
// 30 violations per second gets there in about two seconds; honest clients make none.
constexpr double kAbuseScore = 60.0;
// Snapshots kept per client as possible delta baselines (as Quake 3's PACKET_BACKUP).
constexpr size_t kSnapshotHistory = 32;
constexpr double kQuietSnapshotInterval_s = 0.25;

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

const char* ViolationName(Violation v) {
  switch (v) {
    case Violation::kInputFromFuture:
      return "input_from_future";
    case Violation::kFireTooFast:
      return "fire_too_fast";
    case Violation::kStaleAck:
      return "bad_ack";
    case Violation::kBadInputField:
      return "bad_input_field";
    case Violation::kCount:
      break;
  }
  return "unknown";
}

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
  if (c.idle_timeout_s < 1.0) {
    *error = "--idle-timeout must be at least 1 second";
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
  if (match_log_fd_ >= 0) close(match_log_fd_);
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
  if (!config.match_log_path.empty()) {
    match_log_fd_ =
        open(config.match_log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (match_log_fd_ < 0) {
      *error = config.match_log_path + ": cannot open match log: " + std::strerror(errno);
      return false;
    }
  }
  host_ =
      CreateServerHost(config.bind_host, config.port, config.max_players + kExtraPeerSlots, error);
  if (host_ == nullptr) return false;
  // The decoder, not ENet, rejects oversized packets, so their sender is dropped with a reason;
  // packets beyond twice the limit are discarded by ENet unread.
  host_->maximumPacketSize = 2 * kMaxPacketBytes;
  if (config.max_per_address > 0) host_->duplicatePeers = config.max_per_address + 2;
  clients_.assign(host_->peerCount, Client{});
  half_open_since_.assign(host_->peerCount, -1.0);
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
    // After a stall, resume from now rather than simulating a burst of catch-up ticks; the
    // clients' clocks went on, so the skipped ticks still count toward their input budgets.
    if (Clock::now() - next_tick > std::chrono::milliseconds(250)) {
      clock_ticks_ += static_cast<uint64_t>((Clock::now() - next_tick) / tick_length);
      next_tick = Clock::now();
    }
  }
  const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
  std::string violations;
  for (size_t i = 0; i < static_cast<size_t>(Violation::kCount); ++i) {
    violations += std::string(" ") + ViolationName(static_cast<Violation>(i)) + "=" +
                  std::to_string(stats_.violations[i]);
  }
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
  uint64_t rejected = 0;
  for (uint64_t v : stats_.violations)
    rejected += v;
  Log(std::string(stats) + " rejected=" + std::to_string(rejected) +
      " half_open_reset=" + std::to_string(stats_.half_open_reset) +
      " abuse_drops=" + std::to_string(stats_.abuse_drops) +
      " rounds_logged=" + std::to_string(stats_.rounds_logged) + violations);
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
    // Refusals free the slot at once; the reason still reaches the client.
    enet_peer_disconnect_now(peer, static_cast<uint32_t>(DisconnectReason::kVersionMismatch));
    return;
  }
  const size_t connected = static_cast<size_t>(std::count_if(
      clients_.begin(), clients_.end(), [](const Client& c) { return c.peer != nullptr; }));
  const size_t index = static_cast<size_t>(peer - host_->peers);
  if (connected >= config_.max_players || index >= clients_.size()) {
    ++stats_.refused;
    Log("refuse addr=" + address + " reason=\"" + ReasonText(DisconnectReason::kServerFull) + "\"");
    enet_peer_disconnect_now(peer, static_cast<uint32_t>(DisconnectReason::kServerFull));
    return;
  }
  if (config_.max_per_address > 0) {
    const size_t same = static_cast<size_t>(
        std::count_if(clients_.begin(), clients_.end(), [peer](const Client& c) {
          return c.peer != nullptr && c.peer->address.host == peer->address.host;
        }));
    if (same >= config_.max_per_address) {
      ++stats_.refused;
      Log("refuse addr=" + address + " reason=\"" +
          ReasonText(DisconnectReason::kTooManyConnections) + "\"");
      enet_peer_disconnect_now(peer, static_cast<uint32_t>(DisconnectReason::kTooManyConnections));
      return;
    }
  }
  // Dead peers are noticed within seconds rather than ENet's 30 s default.
  enet_peer_timeout(peer, 0, 10000, 20000);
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
  if (packet.ack_tick > tick_) {
    Reject(client, Violation::kStaleAck);
    if (!client.joined) return;
  } else if (packet.ack_tick > client.acked_tick) {
    client.acked_tick = packet.ack_tick;
  }
  client.last_input_s = Now();
  if (!client.has_first_input) {
    client.has_first_input = true;
    client.first_sequence = inputs.front().sequence;
    client.first_input_clock = clock_ticks_;
    client.last_input = inputs.front().sequence - 1;
  }
  const uint64_t allowed = static_cast<uint64_t>(client.first_sequence) +
                           (clock_ticks_ - client.first_input_clock) + kSequenceSlack;
  uint32_t newest = client.queue.empty() ? client.last_input : client.queue.back().sequence;
  for (const InputCmd& cmd : inputs) {
    if (cmd.sequence <= newest) continue;  // redundant copy of one we already have
    // Values an honest client never produces: axis -128 (QuantizeAxis stops at -127), unknown
    // buttons, a view time ahead of the server's present.
    if (cmd.forward == -128 || cmd.right == -128 || (cmd.buttons & ~kButtonFire) != 0 ||
        cmd.view_time > (tick_ + kSequenceSlack) * kViewTimeScale) {
      Reject(client, Violation::kBadInputField);
      if (!client.joined) return;
      newest = cmd.sequence;
      continue;
    }
    if (cmd.sequence > allowed) {
      // Time cannot be fast-forwarded: inputs ahead of the clock are refused, not simulated.
      Reject(client, Violation::kInputFromFuture);
      break;
    }
    client.queue.push_back(cmd);
    newest = cmd.sequence;
  }
  // A client sending faster than the tick rate only fills its queue; the oldest are discarded.
  while (client.queue.size() > kMaxQueuedInputs)
    client.queue.pop_front();
}

void Server::Reject(Client& client, Violation v) {
  const size_t k = static_cast<size_t>(v);
  ++client.violations[k];
  ++stats_.violations[k];
  ++client.unlogged_violations;
  client.violation_score += 1.0;
  if (Now() - client.last_violation_log_s >= 1.0) {
    std::string line = "reject id=" + std::to_string(client.id) + " name=" + client.name +
                       " addr=" + client.address + " reason=\"" + ViolationName(v) +
                       "\" since_last_log=" + std::to_string(client.unlogged_violations);
    for (size_t i = 0; i < static_cast<size_t>(Violation::kCount); ++i) {
      line += std::string(" ") + ViolationName(static_cast<Violation>(i)) + "=" +
              std::to_string(client.violations[i]);
    }
    Log(line);
    client.last_violation_log_s = Now();
    client.unlogged_violations = 0;
  }
  if (client.violation_score > kAbuseScore && client.peer != nullptr &&
      client.connected_at_s >= 0.0) {
    ++stats_.abuse_drops;
    Drop(client, DisconnectReason::kAbuse, "repeated violations");
  }
}

void Server::LogRound(uint16_t round) {
  if (match_log_fd_ < 0) return;
  nlohmann::json line;
  line["time"] = UtcTimestamp();
  line["server"] = config_.name;
  line["level"] = config_.level_path;
  line["round"] = round;
  line["players"] = nlohmann::json::array();
  for (const auto& [id, score] : match_->Scores()) {
    line["players"].push_back({{"id", id},
                               {"name", clients_[id].name},
                               {"round_score", score.round},
                               {"total", score.total}});
  }
  const std::string text = line.dump() + "\n";
  // One write of the whole line, then fsync: a crash or kill at any moment leaves every
  // finished round on disk and never half a line.
  const ssize_t written = write(match_log_fd_, text.data(), text.size());
  if (written != static_cast<ssize_t>(text.size()) || fsync(match_log_fd_) != 0) {
    Log(std::string("match log write failed: ") + std::strerror(errno));
    return;
  }
  ++stats_.rounds_logged;
}

void Server::SimulateInput(Client& client, const InputCmd& cmd) {
  StepPlayer(world_, move_params_, cmd, &client.move);
  client.yaw = DequantizeYaw(cmd.yaw);
  client.aim_point = AimPoint(cmd);
  client.last_input = cmd.sequence;
  if ((cmd.buttons & kButtonFire) != 0) Fire(client, cmd);
}

void Server::Fire(Client& client, const InputCmd& cmd) {
  // The cooldown counts the shooter's input sequence (its clock, bounded by the server's), so
  // jitter or a lost input never eats a legitimate shot.
  if (client.has_fired && cmd.sequence - client.last_fire_sequence < fire_cooldown_ticks_) {
    Reject(client, Violation::kFireTooFast);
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
  client.last_fire_sequence = cmd.sequence;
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
        // Persisted before it is announced, so every announced round is on disk.
        LogRound(e.round);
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
  size_t free_slots = 0;
  for (size_t i = 0; i < host_->peerCount; ++i) {
    if (host_->peers[i].state == ENET_PEER_STATE_DISCONNECTED) ++free_slots;
  }
  const double half_open_limit =
      free_slots < kExtraPeerSlots / 2 ? kHalfOpenTimeoutScarce_s : kHalfOpenTimeout_s;
  for (size_t i = 0; i < host_->peerCount; ++i) {
    ENetPeer* peer = &host_->peers[i];
    const bool handshaking = peer->state == ENET_PEER_STATE_ACKNOWLEDGING_CONNECT ||
                             peer->state == ENET_PEER_STATE_CONNECTION_PENDING ||
                             peer->state == ENET_PEER_STATE_CONNECTION_SUCCEEDED;
    if (!handshaking) {
      half_open_since_[i] = -1.0;
    } else if (half_open_since_[i] < 0.0) {
      half_open_since_[i] = Now();
    } else if (Now() - half_open_since_[i] > half_open_limit) {
      ++stats_.half_open_reset;
      enet_peer_reset(peer);
      half_open_since_[i] = -1.0;
    }
  }
  for (Client& client : clients_) {
    if (client.peer != nullptr && !client.joined && client.connected_at_s >= 0.0 &&
        Now() - client.connected_at_s > config_.hello_timeout_s) {
      Drop(client, DisconnectReason::kHelloTimeout, "no hello");
    }
  }
  const double decay = std::pow(0.5, 1.0 / config_.tick_rate);
  for (Client& client : clients_) {
    if (!client.joined) continue;
    client.violation_score *= decay;
    const double since_input =
        Now() - (client.has_first_input ? client.last_input_s : client.connected_at_s);
    if (since_input > config_.idle_timeout_s) {
      Drop(client, DisconnectReason::kIdleTimeout, "no input");
      continue;
    }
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
  ++clock_ticks_;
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
  std::vector<TargetSnap> rails;
  PredictTargets(level_, frame.tick, config_.tick_rate, &rails);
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
    // When nothing but the input ack changed since the last snapshot to this client, a
    // heartbeat every kQuietSnapshotInterval_s is enough (idle matches cost little).
    if (!c.sent.empty()) {
      const SnapshotFrame& prev = c.sent.back();
      // Targets on their rails do not count: clients compute rail positions from the level.
      const bool targets_on_rails = own.targets == rails;
      const bool quiet = prev.entities == own.entities &&
                         (prev.targets == own.targets || targets_on_rails) &&
                         prev.active_targets == own.active_targets && prev.round == own.round &&
                         prev.phase == own.phase && prev.phase_ms_left == own.phase_ms_left;
      if (quiet && static_cast<double>(own.tick - prev.tick) <
                       kQuietSnapshotInterval_s * config_.tick_rate) {
        continue;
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
    EncodeSnapshotFrame(own, baseline, c.id, config_.tick_rate, &msg.payload, rails);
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
