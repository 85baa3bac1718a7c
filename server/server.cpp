#include "server/server.hpp"

#include <algorithm>
#include <cmath>

#include "common/core/log.hpp"
#include "common/sim/hitscan.hpp"

namespace howl {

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
  if (!(c.silence_timeout_s >= 0.5 && c.silence_timeout_s <= 600.0)) {
    *error = "--silence-timeout must be between 0.5 and 600 seconds";
    return false;
  }
  if (c.idle_timeout_s < 1.0) {
    *error = "--idle-timeout must be at least 1 second";
    return false;
  }
  if (!(c.intermission_s >= 0.0 && c.intermission_s <= 60.0)) {
    *error = "--intermission must be between 0 and 60 seconds";
    return false;
  }
  if (c.level_path.empty()) {
    *error = "--level must name a level file";
    return false;
  }
  return true;
}

Server::Server() = default;
Server::~Server() = default;

bool Server::Start(const ServerConfig& config, std::unique_ptr<ServerTransport> transport,
                   std::string* error) {
  if (!ValidateServerConfig(config, error)) return false;
  if (transport == nullptr) {
    *error = "no transport";
    return false;
  }
  config_ = config;
  if (!LoadLevel(config.level_path, &level_, error)) return false;
  if (level_.spawns.empty()) {
    *error = config.level_path + ": level has no spawn points";
    return false;
  }
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(level_.bounds_min[i]) > kCoordLimit_m ||
        std::fabs(level_.bounds_max[i]) > kCoordLimit_m) {
      *error = config.level_path + ": level extends past +-" +
               std::to_string(static_cast<int>(kCoordLimit_m)) + " m, the snapshot grid";
      return false;
    }
  }
  auto on_grid = [](const glm::vec3& p) {
    return std::fabs(p.x) <= kCoordLimit_m && std::fabs(p.y) <= kCoordLimit_m &&
           std::fabs(p.z) <= kCoordLimit_m;
  };
  for (const SpawnPoint& s : level_.spawns) {
    if (!on_grid(s.position)) {
      *error = config.level_path + ": a spawn point lies past +-" +
               std::to_string(static_cast<int>(kCoordLimit_m)) + " m, the snapshot grid";
      return false;
    }
  }
  for (const TargetSpec& t : level_.targets) {
    if (!on_grid(t.position) || !on_grid(t.rail_end)) {
      *error = config.level_path + ": target '" + t.name + "' lies past +-" +
               std::to_string(static_cast<int>(kCoordLimit_m)) + " m, the snapshot grid";
      return false;
    }
  }
  world_.Build(level_.positions, level_.indices);
  move_params_.tick_dt = 1.0f / static_cast<float>(config.tick_rate);
  fire_cooldown_ticks_ =
      static_cast<uint64_t>(std::ceil(kFireCooldown * static_cast<float>(config.tick_rate)));
  match_ = std::make_unique<Match>(level_.targets.size(), config.intermission_s);
  history_.Reset(static_cast<size_t>(std::ceil(RewindCap() * config.snapshot_rate)) + 2);
  if (!config.match_log_path.empty() && !match_log_.Open(config.match_log_path, error)) {
    return false;
  }
  transport_ = std::move(transport);
  clients_.assign(transport_->PeerCapacity(), Client{});
  Log("start name=\"" + config.name + "\" port=" + std::to_string(Port()) +
      " level=" + config.level_path + " max_players=" + std::to_string(config.max_players) +
      " tick_rate=" + std::to_string(config.tick_rate) + " snapshot_rate=" +
      std::to_string(config.snapshot_rate) + " targets=" + std::to_string(level_.targets.size()));
  // Later rounds log their start from the match's events; the first starts with the server.
  Log("round " + std::to_string(match_->Round()) + " started");
  return true;
}

uint16_t Server::Port() const {
  return transport_ != nullptr ? transport_->Port() : 0;
}

double Server::Now() const {
  return static_cast<double>(tick_) / config_.tick_rate;
}

double Server::RewindCap() const {
  return config_.max_rewind_s + ViewDelay(0.1, config_.snapshot_rate) - 0.1;
}

size_t Server::PlayerCount() const {
  return static_cast<size_t>(
      std::count_if(clients_.begin(), clients_.end(), [](const Client& c) { return c.Playing(); }));
}

std::string Server::StatsLine(double wall_s, double cpu_s) const {
  ServerStats s = stats_;
  if (transport_ != nullptr) {
    const TransportStats t = transport_->Stats();
    s.half_open_reset = t.half_open_reset;
    s.datagrams_out = t.datagrams_out;
    s.send_calls = t.send_calls;
    s.datagrams_in = t.datagrams_in;
    s.receive_calls = t.receive_calls;
  }
  return FormatStats(s, wall_s, cpu_s);
}

void Server::Log(const std::string& text) const {
  if (config_.log_to_stdout) LogLine("server", text);
}

void Server::Broadcast(const std::vector<uint8_t>& bytes, int channel) {
  for (const Client& c : clients_) {
    if (c.Playing()) transport_->Send(c.peer, channel, bytes);
  }
  Record(bytes, channel);
}

Welcome Server::MakeWelcome(uint8_t player_id) const {
  Welcome welcome;
  welcome.player_id = player_id;
  welcome.tick_rate = static_cast<uint16_t>(config_.tick_rate);
  welcome.snapshot_rate = static_cast<uint16_t>(config_.snapshot_rate);
  welcome.server_tick = static_cast<uint32_t>(tick_);
  welcome.server_name = config_.name;
  welcome.level = LevelFileName();
  for (const Client& c : clients_) {
    if (c.Playing()) welcome.roster.push_back({c.id, c.name, match_->ScoreOf(c.id).total});
  }
  return welcome;
}

std::string Server::LevelFileName() const {
  const size_t slash = config_.level_path.find_last_of('/');
  return slash == std::string::npos ? config_.level_path : config_.level_path.substr(slash + 1);
}

void Server::Record(const std::vector<uint8_t>& bytes, int channel) {
  recorder_.Message(Now(), channel, bytes);
}

void Server::UpdateRecording() {
  if (config_.record_dir.empty()) return;
  const bool anyone =
      std::any_of(clients_.begin(), clients_.end(), [](const Client& c) { return c.Playing(); });
  std::string error;
  if (anyone && !recorder_.Recording()) {
    DemoHeader header;
    header.protocol_version = kProtocolVersion;
    header.source = DemoSource::kServer;
    const Welcome welcome = MakeWelcome(MatchRecorder::kSpectator);
    header.level = welcome.level;
    header.level_checksum = FileChecksum(config_.level_path);
    header.tick_rate = welcome.tick_rate;
    header.snapshot_rate = welcome.snapshot_rate;
    header.player_name = "server";
    if (recorder_.Begin(config_.record_dir, header, welcome, Now(), &error)) {
      Log("recording " + recorder_.Path());
    } else {
      Log("recording failed: " + error);
    }
  } else if (!anyone && recorder_.Recording()) {
    const std::string path = recorder_.Path();
    if (recorder_.End(&error)) {
      Log("recorded " + path);
    } else {
      Log("recording failed: " + error);
    }
  }
}

void Server::Tick(double now_s) {
  // The caller's clock, in ticks since the first one: the input budget counts time, so ticks
  // skipped after a stall still count.
  if (!started_clock_) {
    started_clock_ = true;
    clock_start_s_ = now_s;
  }
  const uint64_t clock =
      static_cast<uint64_t>(std::floor((now_s - clock_start_s_) * config_.tick_rate + 1e-6));
  clock_ticks_ = std::max(clock_ticks_, clock);

  tick_now_s_ = now_s;
  NetEvent event;
  while (transport_->Receive(now_s, &event)) {
    switch (event.kind) {
      case NetEvent::Kind::kConnect:
        HandleConnect(event.peer, event.data);
        break;
      case NetEvent::Kind::kDisconnect:
        HandleDisconnect(event.peer, event.data);
        break;
      case NetEvent::Kind::kReceive:
        HandleReceive(event.peer, event.bytes);
        break;
      case NetEvent::Kind::kNone:
        break;
    }
  }
  ExpireSilentClients(now_s);
  const double decay = std::pow(0.5, 1.0 / config_.tick_rate);
  for (Client& client : clients_) {
    if (!client.Playing()) continue;
    client.violation_score *= decay;
    RunInputs(client);
  }
  match_->Update(Now(), &events_);
  ApplyMatchEvents();
  UpdateRecording();
  if (IsSnapshotTick(tick_, config_.tick_rate, config_.snapshot_rate)) {
    // The history holds the world at snapshot ticks only: clients interpolate between
    // snapshots, so rewinding between the same two states reproduces what the shooter saw.
    std::vector<std::pair<uint8_t, glm::vec3>> feet;
    for (const Client& c : clients_) {
      if (c.Playing()) feet.emplace_back(c.id, c.move.position);
    }
    history_.Record(tick_, std::move(feet));
    SendSnapshots();
  }
  // Every player's round trip for the scoreboards, every two seconds.
  if (tick_ % (2 * static_cast<uint64_t>(config_.tick_rate)) == 0) SendPings();
  transport_->Flush(now_s);
  ++tick_;
  ++stats_.ticks;
}

void Server::SendPings() {
  PingTable table;
  for (const Client& c : clients_) {
    if (!c.Playing()) continue;
    const uint32_t rtt = transport_->PeerRttMs(c.peer);
    table.players.push_back({c.id, static_cast<uint16_t>(std::min<uint32_t>(rtt, 65535))});
  }
  if (!table.players.empty()) Broadcast(Encode(table), kChannelUnreliable);
}

void Server::Shutdown(DisconnectReason reason, uint32_t linger_ms) {
  if (transport_ == nullptr) return;
  size_t pending = 0;
  for (Client& c : clients_) {
    if (c.state == SlotState::kFree) continue;
    transport_->Disconnect(c.peer, static_cast<uint32_t>(reason));
    ++pending;
  }
  Log("shutdown reason=\"" + std::string(ReasonText(reason)) +
      "\" clients=" + std::to_string(pending));
  if (recorder_.Recording()) {
    const std::string path = recorder_.Path();
    std::string error;
    Log(recorder_.End(&error) ? "recorded " + path : "recording failed: " + error);
  }
  transport_->Flush(Now());
  // Gives the disconnects time to be acknowledged so clients learn why.
  if (pending > 0) transport_->Close(linger_ms);
  for (Client& c : clients_)
    c = Client{};
  transport_.reset();
}

}  // namespace howl
