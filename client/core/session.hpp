// A client's connection to a howl server: join, input upload with client-side prediction using
// the shared movement code, reconciliation against the server's last processed input, snapshot
// interpolation of remote players and targets, and the server's events. No GL: the bots and the
// graphical client both use it.
//
// Usage: Poll(now) as often as convenient; once per fixed tick (TickClock, at the Welcome's
// tick rate) Sample(now, &view) and SendInput(..., now). `now` is the caller's clock in seconds.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include <memory>

#include <glm/vec3.hpp>

#include "client/core/clock_sync.hpp"
#include "client/core/demo_recorder.hpp"
#include "client/core/hit_agreement.hpp"
#include "client/core/interpolation.hpp"
#include "client/core/prediction.hpp"
#include "client/core/world_view.hpp"
#include "common/net/protocol.hpp"
#include "common/net/snapshot_codec.hpp"
#include "common/net/transport.hpp"
#include "common/sim/movement.hpp"

namespace howl {

class CollisionWorld;
struct Level;

enum class ConnectionState {
  kIdle,          // Connect() not called yet
  kConnecting,    // transport handshake in progress
  kJoining,       // connected, Hello sent, waiting for Welcome
  kConnected,     // in the match
  kRefused,       // the server said no, or dropped us: see Reason()
  kTimedOut,      // no answer / connection lost without a reason
  kDisconnected,  // we left
};
const char* StateText(ConnectionState state);

// Whose states ClientSession::SampleTick gives.
enum class TickPlayers { kOthers, kOwn };

struct ConnectOptions {
  uint32_t connect_data = ConnectData();  // overridable to test version refusal
  uint16_t hello_version = kProtocolVersion;
  // Announced in the Hello (kHelloBot): the server reports bots apart from people in queries.
  bool bot = false;
  double connect_timeout_s = 10.0;
  // Once in the match, a server heard from for no packet in this long is gone (killed, or the
  // link cut), seconds; 0 leaves it to the transport's own timeout (ENet's: 10 to 20 s). The
  // server sends a snapshot many times a second, so a few seconds of silence is no hiccup.
  double silence_timeout_s = 0.0;
  double interpolation_delay_s = 0.1;  // remote players are shown this far behind
  double max_extrapolation_s = 0.1;    // past the newest snapshot, then they stop
  // Ticks per input packet (each carries several inputs); 0 picks by tick rate: every tick up
  // to 40 Hz, every second tick above.
  int input_send_interval = 0;
  // Runs this client's own hit-scan on every shot it fires, for the hit-agreement statistic.
  bool measure_hit_agreement = false;
  // Watching a demo: no inputs are sent, and the recorded player is shown from the snapshots
  // like every other player rather than predicted.
  bool watch_only = false;
};

struct SessionStats {
  uint64_t snapshots = 0;
  uint64_t inputs_sent = 0;
  uint64_t shots_fired = 0;         // fire inputs sent while the cooldown allowed
  uint32_t last_fire_sequence = 0;  // input sequence of the newest of them
  uint64_t shots_server = 0;        // our shots the server resolved
  uint64_t hits_server = 0;         // of those, hits on a target or a player
  uint64_t interpolation_underruns = 0;
  uint64_t snapshots_without_baseline = 0;  // delta against a snapshot we no longer had
  // Packet loss on the snapshot stream, from gaps in the server ticks that snapshots carry:
  // every snapshot newer than the newest before it, usable or not, arrived; every snapshot tick
  // between two that arrived (IsSnapshotTick) was missed. Late ones count as missed, since the
  // channel is sequenced and drops them.
  uint64_t snapshots_arrived = 0;
  uint64_t snapshots_missed = 0;
  uint64_t snapshot_payload_bytes = 0;
  // Hit agreement: shots whose hit-scan on this client's own view hit a target or player, and
  // how many of those the server also resolved as a hit on the same thing.
  uint64_t client_view_hits = 0;
  uint64_t client_view_hits_confirmed = 0;
  uint64_t reconciliations = 0;
  double prediction_error_sum = 0.0;  // metres, summed over reconciliations
  double prediction_error_max = 0.0;
  uint64_t bytes_in = 0;
  uint64_t bytes_out = 0;
  // Our lasers start at the gun as this client predicted it when firing; these compare that
  // with the origin the server fired from, for each of our shots it resolved (metres).
  uint64_t beam_origins_checked = 0;
  uint64_t beam_origins_off = 0;  // of those, more than 1 cm from the server's (a misprediction)
  double beam_origin_error_max = 0.0;
  double beam_origin_error_sum = 0.0;
};

class ClientSession {
 public:
  // `world` is the level's collision, for prediction and the client-side hit-scan; `level` is
  // the same level: snapshots encode targets against its rails, and it gives their hit radii.
  ClientSession(const CollisionWorld* world, const Level* level, MoveParams params = MoveParams{});
  ~ClientSession();
  ClientSession(const ClientSession&) = delete;
  ClientSession& operator=(const ClientSession&) = delete;

  // Over ENet to "HOST:PORT".
  bool Connect(const std::string& address, const std::string& name, const ConnectOptions& options,
               double now_s, std::string* error);
  // Over a transport whose connection attempt has started (an in-memory network's).
  void Connect(std::unique_ptr<ClientTransport> transport, const std::string& name,
               const ConnectOptions& options, double now_s);
  // Handles everything the network delivered by `now_s`.
  void Poll(double now_s);
  // One fixed tick of input: quantized, predicted locally, sent with the last few inputs.
  // `yaw` in radians, axes in [-1, 1], aim point in world metres.
  void SendInput(float forward, float right, float yaw, const glm::vec3& aim_point, bool fire,
                 double now_s);
  void Disconnect();
  // Records everything received from now on into `recorder` (call before Connect).
  void RecordTo(std::unique_ptr<DemoRecorder> recorder);
  // Ends the recording, if any; false with *error when the demo file is incomplete.
  bool FinishRecording(std::string* error);
  const DemoRecorder* Recorder() const { return recorder_.get(); }

  // Remote players interpolated for `now_s`; the local player from prediction, `own_fraction`
  // of the way from its second newest predicted tick to its newest (TickClock::SinceLastTick):
  // a frame between two input ticks draws the player between them, so its motion on screen is
  // as smooth as the frame rate allows rather than stepping by whole ticks.
  void Sample(double now_s, WorldView* view, double own_fraction = 1.0);

  ConnectionState State() const { return state_; }
  DisconnectReason Reason() const { return reason_; }
  bool InMatch() const { return state_ == ConnectionState::kConnected; }
  uint8_t PlayerId() const { return player_id_; }
  const std::string& Name() const { return name_; }
  const Welcome& ServerInfo() const { return welcome_; }
  const MoveState& Predicted() const { return prediction_.State(); }
  float PredictedYaw() const { return predicted_yaw_; }
  bool CanFire() const;
  uint16_t Score() const { return score_; }
  uint16_t RoundScore() const { return round_score_; }
  const std::map<uint8_t, std::string>& Names() const { return names_; }
  // Every player's round trip from the server's latest ping table, milliseconds by player id.
  const std::map<uint8_t, uint16_t>& Pings() const { return pings_; }
  uint32_t RttMs() const;
  SessionStats Stats() const;
  // True once the server has answered (with a ShotEvent) every fire input this client sent.
  bool ShotsAnswered() const { return last_answered_fire_ >= stats_.last_fire_sequence; }
  int TickRate() const { return welcome_.tick_rate > 0 ? welcome_.tick_rate : 60; }
  // The gun of the newest fire input SendInput sent, at the predicted state the server will
  // fire it from (after that input's movement); false if the last SendInput did not fire.
  bool FiredGun(GunPose* gun) const;
  // Events since the last call (lasers, points, rounds), oldest first.
  std::vector<ShotEvent> TakeShots();
  std::vector<ScoreEvent> TakeScores();
  std::vector<RoundEvent> TakeRounds();
  // Latest snapshot received, decoded (for target activity and scores).
  const SnapshotFrame& LatestFrame() const { return latest_; }
  // Every remote player (kOthers), or this client's own player alone (kOwn), as the snapshots
  // have it at server tick `tick` exactly: interpolated between the kept snapshots around it,
  // never extrapolated, so every client holding those snapshots gets the same values. False
  // when no snapshot at or after `tick` has arrived yet, or the snapshots before it are no
  // longer kept.
  bool SampleTick(uint32_t tick, WorldView* view, TickPlayers which = TickPlayers::kOthers) const;
  // The own player after each input the newest snapshot has not simulated yet, oldest first,
  // quantized as the server will replicate it: what SampleTick(kOwn) will give for the ticks
  // after NewestSnapshotTick() once the prediction proves right. Empty while watching.
  void PredictedTicks(std::vector<PlayerView>* out) const;
  // Tick of the newest snapshot received; 0 before the first.
  uint32_t NewestSnapshotTick() const {
    return tick_states_.empty() ? 0 : tick_states_.back().tick;
  }
  // How far behind the server's present remote players are shown, seconds (ViewDelay).
  double InterpolationDelay() const;
  // Estimated current server time in ticks.
  double EstimatedServerTick(double now_s) const;

 private:
  void HandlePacket(std::span<const uint8_t> bytes, double now_s);
  template <class M>
  void SendMessage(const M& message);
  void HandleSnapshot(const Snapshot& snap, double now_s);
  void KeepTickState(uint32_t tick, std::vector<EntityState> entities);
  void Fail(ConnectionState state, DisconnectReason reason);

  const CollisionWorld* world_;
  const Level* level_;
  ConnectOptions options_;
  std::unique_ptr<ClientTransport> transport_;
  std::unique_ptr<DemoRecorder> recorder_;
  ConnectionState state_ = ConnectionState::kIdle;
  DisconnectReason reason_ = DisconnectReason::kNone;
  double connect_started_s_ = 0.0;
  double last_heard_s_ = 0.0;  // caller's clock, seconds: the newest packet from the server
  std::string name_;
  uint8_t player_id_ = 0;
  Welcome welcome_;
  uint64_t newest_snapshot_tick_ = 0;  // server tick of the newest snapshot that arrived
  std::map<uint8_t, std::string> names_;
  std::map<uint8_t, uint16_t> pings_;  // round trips, milliseconds, by player id

  uint32_t next_sequence_ = 1;
  Prediction prediction_;
  float predicted_yaw_ = 0.0f;
  uint32_t ticks_since_fire_ = 1000;
  uint32_t fire_cooldown_ticks_ = 15;
  uint32_t last_answered_fire_ = 0;  // input sequence of the newest own ShotEvent

  std::deque<SnapshotFrame> frames_;  // baselines and interpolation, ascending tick
  // The players at every snapshot tick received or recovered from a snapshot's history,
  // ascending tick (only `tick` and `entities` are set): SampleTick's source.
  std::deque<SnapshotFrame> tick_states_;
  SnapshotFrame latest_;
  ClockSync clock_;
  Interpolator interpolator_;
  HitAgreement agreement_;
  WorldView last_view_;  // the last Sample(), for the client-side hit-scan
  double last_render_tick_ = 0.0;
  uint16_t score_ = 0;
  uint16_t round_score_ = 0;

  struct FiredShot {
    uint32_t sequence = 0;
    glm::vec3 origin{0.0f};  // predicted muzzle, world metres
  };
  std::deque<FiredShot> fired_;  // our newest shots, awaiting the server's ShotEvent
  bool fired_last_input_ = false;
  GunPose fired_gun_;

  std::vector<ShotEvent> shots_;
  std::vector<ScoreEvent> scores_;
  std::vector<RoundEvent> rounds_;
  SessionStats stats_;
};

}  // namespace howl
