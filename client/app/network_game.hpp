// The game: a ClientSession to a server, turned into a GameView each frame. The server is remote
// (over ENet, on the wall clock), or the local match in this process (the real server and bots
// over the in-memory network, on the game's own clock).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "client/app/game_view.hpp"
#include "client/core/tick_clock.hpp"
#include "common/net/protocol.hpp"

namespace howl {

struct Level;
class CollisionWorld;
class ClientSession;
class LocalMatch;
struct BotCommand;
struct MoveState;

// Replaces an embedded bot's command for one tick; `self` is the bot's predicted state.
using BotSteering = std::function<void(const MoveState& self, BotCommand* command)>;

struct Demo;
class DemoReplay;

struct NetworkGameConfig {
  std::string connect;  // HOST:PORT; empty starts the local match
  // Plays this demo back instead (watch only: no inputs, no local player); must outlive the game.
  const Demo* demo = nullptr;
  // Records what the session receives into this demo file, naming `record_rigs` in its header.
  std::string record_path;
  std::vector<std::string> record_rigs;
  std::string name = "player";
  int bots = 3;  // bots in the local match
  std::string level_path;
  // Seconds between an embedded bot's shots (and before its first), beyond its skill's own pace.
  double bot_fire_interval_s = 0.0;
  // The embedded bots' skill, 0 to 1: sparring partners at the default leave a human targets to
  // hit (BotSkill::FromLevel).
  double bot_skill = 0.5;
  // Asked once per embedded bot at the start, with its slot (1 + the bot's index; slot 0 is the
  // local player): the steering that replaces that bot's brain's command each tick, or an empty
  // one to leave the bot to its brain. Unset: every bot plays by its brain.
  std::function<BotSteering(int slot)> bot_steering;
};

// How a game stands, for the client's connection screen.
enum class GameEnd {
  kPlaying,    // connecting, joining or in the match
  kLeft,       // the player disconnected
  kNoAnswer,   // never reached the match: no answer within kConnectTimeout_s
  kLost,       // was in the match, then nothing heard for kSilenceTimeout_s (or the link died)
  kShutDown,   // the server said it is shutting down
  kMatchOver,  // the server's last round is done (--rounds)
  kRefused,    // refused or dropped with a reason: RefusalText()
};

class NetworkGame : public Game {
 public:
  // A remote server must welcome us within this long, seconds: a --connect to nothing fails
  // in a few seconds rather than ENet's half a minute.
  static constexpr double kConnectTimeout_s = 2.5;
  // In the match, this long without a packet from a remote server means it is gone, seconds
  // (ClientSession's silence timeout).
  static constexpr double kSilenceTimeout_s = 2.0;

  NetworkGame(const Level& level, const CollisionWorld& world);
  ~NetworkGame() override;
  // Starts the local match (when asked) and connects; false with *error.
  bool Start(const NetworkGameConfig& config, std::string* error);
  // A remote game runs on the wall clock; the local match advances by `dt_s`.
  void Update(const PlayerCommand& command, double dt_s) override;
  const GameView& view() const override { return view_; }
  void Disconnect() override;
  double LastNetMs() const override { return net_ms_; }
  bool UsesWallClock() const override { return local_ == nullptr; }
  bool InMatch() const override;
  bool Failed() const override;
  bool ServerShutDown() const override;
  double EmbeddedServerCpuMs() const override;
  const ClientSession* Session() const override { return session_; }
  GameEnd End() const;
  // Why the server refused or dropped us (GameEnd::kRefused).
  std::string RefusalText() const;
  // True once the local player has been in the match, even if it has since ended.
  bool ReachedMatch() const { return reached_match_; }
  // HOST:PORT of the remote server; empty for the local match.
  const std::string& Address() const { return address_; }

  // Demo playback: the demo's clock runs at `speed` times real time (0.25 to 4) unless paused;
  // seeking jumps to `time_s` (seconds since the recording began; back means playing it again
  // from the start, at once).
  bool Watching() const { return replay_ != nullptr; }
  void SetPlayback(double speed, bool paused);
  void SeekDemo(double time_s);
  double DemoTime() const { return demo_clock_s_; }
  double DemoDuration() const;

 private:
  double WallNow() const;
  void Tick(const PlayerCommand& command, double now_s);
  void AddLaser(uint32_t shooter, const glm::vec3& from, const glm::vec3& to, HitKind hit);
  std::string DemoStatus() const;
  // An event about `player`, with its name and whether it is the local player.
  GameEvent PlayerEvent(GameEvent::Kind kind, uint32_t player) const;

  const Level& level_;
  const CollisionWorld& world_;
  std::unique_ptr<LocalMatch> local_;
  std::unique_ptr<ClientSession> owned_session_;
  std::unique_ptr<DemoReplay> replay_;
  ClientSession* session_ = nullptr;  // owned_session_ or the replay's (which a seek replaces)
  double demo_clock_s_ = 0.0;
  double demo_speed_ = 1.0;
  bool demo_paused_ = false;
  bool drop_events_ = false;  // a seek played through them: the next Update shows none
  std::string address_;
  GameView view_;
  std::vector<ShotEvent> pending_lasers_;  // others' shots the view has not reached yet
  // Points whose shot is still pending: announced once the view shows the shot that scored.
  std::vector<ScoreEvent> pending_scores_;
  double wall_start_s_ = 0.0;
  double local_clock_s_ = 0.0;  // the local match's clock, advanced by Update's dt
  TickClock ticks_;
  bool pending_fire_ = false;
  bool reached_match_ = false;
  double net_ms_ = 0.0;
  uint64_t last_snapshots_ = 0;
  uint64_t last_arrived_ = 0, last_missed_ = 0;  // SessionStats' snapshot counts a second ago
  double rate_window_start_s_ = 0.0;
};

}  // namespace howl
