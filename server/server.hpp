// The authoritative match server: fixed-tick simulation of every player's movement and shots,
// targets and rounds, and snapshots to every client. Time is an input and the transport is
// passed in: howl-server drives it from the wall clock over ENet (tick_loop.hpp), the local match
// and the deterministic tests drive it over the in-memory network with a simulated clock.
//
// Its rooms: admission.cpp (connections, hello, leaves), input_guard.cpp (input validation and
// violations), shots.cpp (hit-scan with lag compensation, match events), snapshot_sender.cpp
// (per-client baselines and snapshots), lag_compensation.hpp, match_log.hpp, server_stats.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/core/ring_buffer.hpp"
#include "common/net/a2s.hpp"
#include "common/net/protocol.hpp"
#include "common/net/snapshot_codec.hpp"
#include "common/net/transport.hpp"
#include "common/sim/movement.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"
#include "server/lag_compensation.hpp"
#include "server/match.hpp"
#include "server/match_log.hpp"
#include "server/match_recorder.hpp"
#include "server/server_stats.hpp"

namespace howl {

struct ServerConfig {
  std::string bind_host;  // "" = every address (ENet transport only)
  uint16_t port = kDefaultPort;
  size_t max_players = 16;
  int tick_rate = 60;      // simulation ticks per second
  int snapshot_rate = 30;  // snapshots per second, at most tick_rate
  std::string level_path;
  std::string name = "howl";
  // A connected peer must send Hello within this, seconds. At 150 ms and 5% loss a hello (or
  // its acknowledgement) lost twice waits out two of ENet's doubling retransmit timeouts, which
  // passes 2 s now and then; 5 s leaves room for three.
  double hello_timeout_s = 5.0;
  double intermission_s = 5.0;  // scores stay on show this long after a round
  bool log_to_stdout = true;
  // Resolve shots against the world as the shooter saw it (rewound by its latency plus
  // interpolation delay, at most max_rewind_s). Off only to measure what it buys.
  bool lag_compensation = true;
  // The view a client shows lags the server by its round trip plus the interpolation delay
  // (100 ms at 30 Hz snapshots); half a second covers round trips up to about 350 ms. At low
  // snapshot rates the cap grows with the clients' longer interpolation delay (ViewDelay).
  double max_rewind_s = 0.5;
  double idle_timeout_s = 60.0;  // a joined player sending no input this long is dropped
  // A connected peer heard from not at all this long is dropped and its slot freed, so a dead
  // peer is found within 2 s even at a 10 Hz tick. Clients send inputs at 10 Hz or more: 1.75 s
  // is at least 17 packets lost in a row, which 5% loss does once in 1e22 tries.
  double silence_timeout_s = 1.75;
  size_t max_per_address = 8;  // connections at once from one IP address (0: no limit)
  std::string match_log_path;  // JSON lines, one per finished round; "" = none
  std::string record_dir;      // each match as a demo file here (MatchRecorder); "" = none
};

// Checks the ranges of every field; returns false with a message naming the bad flag.
bool ValidateServerConfig(const ServerConfig& config, std::string* error);

// Peer slots beyond max_players, so a connection to a full server is answered with a reason
// instead of being ignored by the transport.
constexpr size_t kExtraPeerSlots = 64;

class Server {
 public:
  Server();
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Loads the level and takes the transport. Returns false with a message on failure.
  bool Start(const ServerConfig& config, std::unique_ptr<ServerTransport> transport,
             std::string* error);

  // One fixed tick at `now_s` (seconds on the caller's clock, the same clock every call): the
  // network events that arrived, every player's inputs, shots, rules, then snapshots.
  void Tick(double now_s);
  // Disconnects everyone with `reason` and gives the disconnects `linger_ms` to go out.
  void Shutdown(DisconnectReason reason, uint32_t linger_ms);

  uint16_t Port() const;
  const ServerConfig& Config() const { return config_; }
  const ServerStats& Stats() const { return stats_; }
  const Level& GetLevel() const { return level_; }
  size_t PlayerCount() const;
  // What server queries report (A2S, LAN discovery): name, level, joined players with bots
  // counted apart, each player's total and time connected, and the match's rules. Safe to call
  // at any time, also from inside the transport while Tick() reads the network.
  ServerInfo QueryInfo() const;
  uint64_t CurrentTick() const { return tick_; }
  // 0 before Start.
  uint32_t RoundsFinished() const { return match_ != nullptr ? match_->RoundsFinished() : 0; }
  RoundPhase Phase() const { return match_ != nullptr ? match_->Phase() : RoundPhase::kPlaying; }
  // Seconds of the intermission left at the next tick's time; 0 while playing, or when the next
  // tick starts the next round.
  double IntermissionLeft() const { return match_ != nullptr ? match_->PhaseTimeLeft(Now()) : 0.0; }
  // The counters as one log line, with `wall_s` and `cpu_s` the caller measured.
  std::string StatsLine(double wall_s, double cpu_s) const;

 private:
  // A connection slot's place in the player lifecycle.
  enum class SlotState : uint8_t {
    kFree,      // nobody
    kGreeting,  // connected, its Hello not yet received
    kPlaying,   // joined the match
    kLeaving,   // dropped: the disconnect is on its way, nothing more is read from it
  };
  // Inputs a client may have queued; at one a tick that is a quarter second at 128 Hz.
  static constexpr size_t kMaxQueuedInputs = 32;
  static constexpr size_t kSnapshotHistory = 32;
  // A snapshot as one client received it: the shared world frame, and what was its alone.
  struct SentSnapshot {
    uint32_t tick = 0;  // world->tick, kept here so finding a baseline reads no frame
    std::shared_ptr<const SnapshotFrame> world;
    RecipientState self;
  };
  struct Client {
    SlotState state = SlotState::kFree;
    PeerId peer = 0;
    uint8_t id = 0;
    double connected_at_s = 0.0;  // server time
    std::string name;
    std::string address;
    bool bot = false;  // its Hello said kHelloBot
    MoveState move;
    bool spawn_parity = false;  // kSnapSpawnParity: flipped at each spawn in this slot
    float yaw = 0.0f;
    glm::vec3 aim_point{0.0f};
    uint32_t last_input = 0;  // last simulated input sequence
    // Received, not yet simulated; ascending sequence. A client sending faster than the tick
    // rate only fills it, and the oldest inputs are discarded.
    RingBuffer<InputCmd, kMaxQueuedInputs> queue;
    int input_credit = 0;     // ticks' worth of inputs it may still simulate
    uint32_t acked_tick = 0;  // newest snapshot the client says it received
    // The last snapshots sent to it, for delta baselines (as Quake 3's PACKET_BACKUP).
    RingBuffer<SentSnapshot, kSnapshotHistory> sent;
    // The client's sequence is its clock, one per tick; it may not run ahead of the server's
    // clock since its first input by more than a little network slack.
    bool has_first_input = false;
    uint32_t first_sequence = 0;
    uint64_t first_input_clock = 0;
    double last_input_s = 0.0;
    double last_packet_s = 0.0;  // caller clock of its newest message, or of the connect
    uint32_t last_fire_sequence = 0;
    bool has_fired = false;
    uint32_t violations[static_cast<size_t>(Violation::kCount)] = {};
    double violation_score = 0.0;  // decays by half each second; too high and it is dropped
    uint32_t unlogged_violations = 0;
    double last_violation_log_s = -10.0;

    bool Playing() const { return state == SlotState::kPlaying; }
    // Counts towards --max-players and the per-address limit. A leaving slot does not: it only
    // waits for the transport to finish the disconnect, on one of the extra peer slots.
    bool Admitted() const { return state == SlotState::kGreeting || state == SlotState::kPlaying; }
  };

  // admission.cpp
  void HandleConnect(PeerId peer, uint32_t data);
  void HandleDisconnect(PeerId peer, uint32_t reason);
  void HandleReceive(PeerId peer, std::span<const uint8_t> bytes);
  void HandleHello(Client& client, const Hello& hello);
  void Leave(Client& client, DisconnectReason reason);
  void Drop(Client& client, DisconnectReason reason, const std::string& why);
  void Refuse(PeerId peer, DisconnectReason reason, const std::string& detail = "");
  void ExpireSilentClients(double now_s);
  // input_guard.cpp
  void HandleInput(Client& client, const InputPacket& input);
  // Counts a violation; logs at most once per client per second; drops repeat offenders.
  void Reject(Client& client, Violation v);
  void RunInputs(Client& client);
  // shots.cpp
  void SimulateInput(Client& client, const InputCmd& cmd);
  void Fire(Client& client, const InputCmd& cmd);
  void ApplyMatchEvents();
  // snapshot_sender.cpp
  void SendSnapshots();
  void SendPings();
  // The world quantized, as every client sees it but for its own player's ground normal.
  SnapshotFrame WorldFrame() const;

  template <class M>
  void SendTo(const Client& client, const M& message);
  void Broadcast(const std::vector<uint8_t>& bytes, int channel);
  void Log(const std::string& text) const;
  double Now() const;  // simulation time, seconds since the first tick
  // How far back a shot may be resolved, seconds: max_rewind_s plus any interpolation delay the
  // snapshot rate forces on clients beyond the usual 100 ms.
  double RewindCap() const;

  ServerConfig config_;
  Level level_;
  CollisionWorld world_;
  MoveParams move_params_;
  std::unique_ptr<Match> match_;
  std::unique_ptr<ServerTransport> transport_;
  std::vector<Client> clients_;  // slot i holds player id i
  std::vector<MatchEvent> events_;
  LagCompensation history_;
  MatchLog match_log_;
  uint64_t tick_ = 0;
  double tick_now_s_ = 0.0;   // the caller's clock at the current tick
  uint64_t clock_ticks_ = 0;  // ticks of caller time since the first tick, stalls included
  bool started_clock_ = false;
  double clock_start_s_ = 0.0;
  uint64_t fire_cooldown_ticks_ = 15;
  SnapshotFanout fanout_;
  MatchRecorder recorder_;
  // Starts a match's recording when the first player is in; ends it when the last has left.
  void UpdateRecording();
  // The level's file name without its folder, as the Welcome names it ("arena.gltf").
  std::string LevelFileName() const;
  // What a joining player (or the recording's spectator) is told: rates, level, the roster.
  Welcome MakeWelcome(uint8_t player_id) const;
  // A message every player gets, into the recording.
  void Record(const std::vector<uint8_t>& bytes, int channel);
  // The players at the last kMaxHistoryFrames snapshot ticks, newest first (snapshot history).
  std::vector<SnapshotFrame> recent_worlds_;  // the last snapshot ticks' players, newest first
  // This snapshot tick's history encoded for each number of unacknowledged earlier ticks.
  std::array<std::optional<std::vector<uint8_t>>, kMaxHistoryFrames + 1> histories_;
  std::vector<TargetSnap> rails_;          // the targets where their rails put them, this tick
  std::vector<uint8_t> snapshot_payload_;  // reused for every client's snapshot
  std::vector<uint8_t> send_bytes_;        // reused for every message SendTo encodes
  std::vector<InputCmd> decoded_inputs_;   // reused for every input packet
  ServerStats stats_;
};

template <class M>
void Server::SendTo(const Client& client, const M& message) {
  EncodeInto(message, &send_bytes_);
  transport_->Send(client.peer, ChannelOf(M::kType), send_bytes_);
}

}  // namespace howl
