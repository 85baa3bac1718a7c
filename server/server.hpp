// The authoritative match server: fixed-tick simulation of every player's movement and shots,
// targets and rounds, and snapshots to every client. Embeddable: howl-server runs one in its main
// thread, the graphical client runs one on a thread for offline play.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <enet/enet.h>

#include "common/net/protocol.hpp"
#include "common/net/snapshot_codec.hpp"
#include "common/sim/hitscan.hpp"
#include "common/sim/movement.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"
#include "server/match.hpp"

namespace howl {

struct ServerConfig {
  std::string bind_host;  // "" = every address
  uint16_t port = kDefaultPort;
  size_t max_players = 16;
  int tick_rate = 60;      // simulation ticks per second
  int snapshot_rate = 30;  // snapshots per second, at most tick_rate
  std::string level_path;
  std::string name = "howl";
  double hello_timeout_s = 2.0;  // a connected peer must send Hello within this
  double intermission_s = 5.0;   // scores stay on show this long after a round
  bool log_to_stdout = true;
  // Resolve shots against the world as the shooter saw it (rewound by its latency plus
  // interpolation delay, at most max_rewind_s). Off only to measure what it buys.
  bool lag_compensation = true;
  double max_rewind_s = 0.25;
  double idle_timeout_s = 60.0;  // a joined player sending no input this long is dropped
  size_t max_per_address = 8;    // connections at once from one IP address (0: no limit)
  std::string match_log_path;    // JSON lines, one per finished round; "" = none
};

// Why an input or message from a client was refused. Each is counted per client and in total.
enum class Violation : uint8_t {
  kInputFromFuture,  // a sequence further ahead than the time since its first input allows
  kFireTooFast,      // fire inside the cooldown
  kStaleAck,         // acknowledges a snapshot that was never sent
  kBadInputField,    // a field value no honest client sends
  kCount,
};
const char* ViolationName(Violation v);

// Checks the ranges of every field; returns false with a message naming the bad flag.
bool ValidateServerConfig(const ServerConfig& config, std::string* error);

struct ServerStats {
  uint64_t ticks = 0;
  uint64_t snapshots_sent = 0;
  uint64_t shots = 0;
  uint64_t malformed_packets = 0;
  uint64_t refused = 0;
  uint64_t violations[static_cast<size_t>(Violation::kCount)] = {};
  uint64_t abuse_drops = 0;
  uint64_t half_open_reset = 0;  // handshakes abandoned by the peer, reset by the server
  uint64_t rounds_logged = 0;
  uint64_t snapshot_bytes = 0;  // payload bytes of every snapshot sent
  uint64_t full_snapshots = 0;  // sent without a baseline
};

class Server {
 public:
  Server();
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Loads the level and binds the port. Returns false with a message on failure.
  bool Start(const ServerConfig& config, std::string* error);

  // Runs fixed ticks until `stop` becomes true, then tells every client why and returns
  // (within about 0.3 s of `stop`).
  void Run(const std::atomic<bool>& stop);

  // One fixed tick, with network events handled first. Exposed for tests and embedding.
  void Tick();
  // Handles network events for up to `timeout_ms`.
  void Service(uint32_t timeout_ms);
  // Disconnects everyone with `reason` and waits briefly for the disconnects to go out.
  void Shutdown(DisconnectReason reason);

  uint16_t Port() const;
  const ServerStats& Stats() const { return stats_; }
  const Level& GetLevel() const { return level_; }
  size_t PlayerCount() const;

 private:
  struct Client {
    ENetPeer* peer = nullptr;
    uint8_t id = 0;
    bool joined = false;
    double connected_at_s = 0.0;
    std::string name;
    std::string address;
    MoveState move;
    float yaw = 0.0f;
    glm::vec3 aim_point{0.0f};
    uint32_t last_input = 0;         // last simulated input sequence
    std::deque<InputCmd> queue;      // received, not yet simulated; ascending sequence
    int input_credit = 0;            // ticks' worth of inputs it may still simulate
    uint32_t acked_tick = 0;         // newest snapshot the client says it received
    std::deque<SnapshotFrame> sent;  // the last snapshots sent to it, for delta baselines
    // The client's sequence is its clock, one per tick; it may not run ahead of the server's
    // clock since its first input by more than a little network slack.
    bool has_first_input = false;
    uint32_t first_sequence = 0;
    uint64_t first_input_clock = 0;
    double last_input_s = 0.0;
    uint32_t last_fire_sequence = 0;
    bool has_fired = false;
    uint32_t violations[static_cast<size_t>(Violation::kCount)] = {};
    double violation_score = 0.0;  // decays by half each second; too high and it is dropped
    uint32_t unlogged_violations = 0;
    double last_violation_log_s = -10.0;
  };

  void HandleConnect(ENetPeer* peer, uint32_t data);
  void HandleDisconnect(ENetPeer* peer);
  void HandleReceive(ENetPeer* peer, const ENetPacket* packet);
  void HandleHello(Client& client, const Hello& hello);
  void HandleInput(Client& client, const InputPacket& input);
  void Drop(Client& client, DisconnectReason reason, const std::string& why);
  void SimulateInput(Client& client, const InputCmd& cmd);
  // Counts a violation; logs at most once per client per second; drops repeat offenders.
  void Reject(Client& client, Violation v);
  void LogRound(uint16_t round);
  void Fire(Client& client, const InputCmd& cmd);
  void ApplyMatchEvents();
  void SendSnapshots();
  void RecordHistory();
  // Player feet positions at server time `tick` (fractional), from the lag-compensation history.
  void RewoundPlayers(double tick, uint8_t shooter, std::vector<ShotPlayer>* out) const;
  void Broadcast(const std::vector<uint8_t>& bytes, int channel);
  void Log(const std::string& text) const;
  double Now() const;  // simulation time, seconds since start
  Client* FindClient(ENetPeer* peer);

  ServerConfig config_;
  Level level_;
  CollisionWorld world_;
  MoveParams move_params_;
  std::unique_ptr<Match> match_;
  ENetHost* host_ = nullptr;
  std::vector<Client> clients_;
  std::vector<double> half_open_since_;  // per peer slot: when its handshake started, or -1  //
                                         // slot i holds player id i; peer == nullptr when free
  std::vector<MatchEvent> events_;
  struct HistoryEntry {
    uint64_t tick = 0;
    std::vector<std::pair<uint8_t, glm::vec3>> feet;  // id, feet position after that tick
  };
  std::deque<HistoryEntry> history_;  // about one second of ticks, oldest first
  uint64_t tick_ = 0;
  uint64_t clock_ticks_ = 0;  // ticks of wall-clock time, including ticks skipped after stalls
  int match_log_fd_ = -1;
  uint64_t fire_cooldown_ticks_ = 15;
  double snapshot_accumulator_ = 0.0;
  ServerStats stats_;
};

}  // namespace howl
