// What the game layer (the local match or a remote session) exposes each frame: plain data the
// animation and the renderer read. Nothing here knows about the network or GL.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "common/world/level.hpp"

namespace howl {

class ClientSession;

struct GamePlayer {
  uint32_t id = 0;
  std::string name;
  glm::vec3 feet{0.0f};       // bottom of the capsule, world metres
  float yaw = 0.0f;           // radians about +Y, 0 faces +Z
  glm::vec3 velocity{0.0f};   // world m/s
  glm::vec3 aim_point{0.0f};  // world metres, what the gun and head point at
  int score = 0;
  int ping_ms = -1;  // round trip in ms; -1 when unknown (the session measures only its own)
  bool is_local = false;
};

struct GameTarget {
  glm::vec3 position{0.0f};                         // centre, world metres
  float radius = TargetSpec::kDefaultTargetRadius;  // metres
  bool active = false;                              // hit this round
};

// A shot drawn as a laser from the shooter's gun to where it stopped.
struct GameLaser {
  uint32_t shooter_id = 0;
  glm::vec3 from{0.0f};  // gun muzzle as the simulation saw it, world metres
  glm::vec3 to{0.0f};    // first hit or end of range, world metres
  float age_s = 0.0f;    // seconds since the shot
  bool hit = false;      // stopped on something (draws a spark at `to`)
};

// Something that happened this Update, for sound, the hit marker, "+1", the event feed and the
// round banner. Positions are world metres.
struct GameEvent {
  enum class Kind {
    kShot,       // a laser appeared: `player` fired from `from` to `to`
    kHitMarker,  // the server confirms one of the local player's shots hit a target or player
    kScore,      // `player` activated target `target` (at `to`), now `score` points this match
    kRoundStart,
    kRoundEnd,  // `scores`: each player's points in the round that ended
  };
  Kind kind = Kind::kShot;
  uint32_t player = 0;  // shooter or scorer id
  std::string name;     // that player's name
  bool local = false;   // `player` is the local player
  glm::vec3 from{0.0f};
  glm::vec3 to{0.0f};
  bool hit = false;        // kShot: stopped on something
  bool on_target = false;  // kShot: stopped on a target, as the shot was resolved
  int target = -1;         // kScore: target index
  int score = 0;           // kScore: the player's match total
  int round = 0;           // kRoundStart, kRoundEnd
  struct RoundScore {
    std::string name;
    int score = 0;
    bool local = false;
  };
  std::vector<RoundScore> scores;  // kRoundEnd, best first
};

struct GameRound {
  enum class Phase { kWaiting, kPlaying, kEnded };
  Phase phase = Phase::kPlaying;
  int number = 1;
  int targets_left = 0;
  float countdown_s = 0.0f;  // seconds until the next phase; 0 when none runs
};

// Connection and the figures of the net graph.
struct GameNet {
  bool online = false;  // true once the game has started a session
  // The local player is in the match: the targets, round and scores are the server's. Before
  // the Welcome and after the connection ends they are not, and the HUD shows none of them.
  bool in_match = false;
  std::string status;  // "local match", "connecting to ...", "refused: server full", ...
  float ping_ms = 0.0f;
  float loss = 0.0f;  // packet loss: of the snapshots sent in the last second, the fraction missed
  float snapshot_hz = 0.0f;
  float prediction_error_m = 0.0f;
};

struct GameView {
  double time_s = 0.0;       // match time, seconds
  double render_tick = 0.0;  // the server tick (fractional) other players are shown at
  // The local player is shown this far from its second newest predicted tick to its newest.
  double own_fraction = 1.0;
  std::vector<GamePlayer> players;
  std::vector<GameTarget> targets;
  std::vector<GameLaser> lasers;
  std::vector<GameEvent> events;  // this Update's only, oldest first
  GameRound round;
  GameNet net;
};

// The local player in `view`; null while it is not in the match.
inline const GamePlayer* LocalPlayer(const GameView& view) {
  for (const GamePlayer& p : view.players) {
    if (p.is_local) return &p;
  }
  return nullptr;
}

// What the local player asks for this frame, from the camera and the bindings.
struct PlayerCommand {
  float forward = 0.0f;  // [-1, 1] along the camera's horizontal facing
  float right = 0.0f;    // [-1, 1]
  float yaw = 0.0f;      // camera yaw, radians about +Y
  glm::vec3 aim_point{0.0f};
  bool fire = false;  // pressed this frame
};

// The source of a GameView.
class Game {
 public:
  virtual ~Game() = default;
  // Advances by `dt_s` seconds of wall time with the local player's command.
  virtual void Update(const PlayerCommand& command, double dt_s) = 0;
  virtual const GameView& view() const = 0;
  virtual void Disconnect() {}
  // Milliseconds of the last Update spent receiving and decoding network traffic (with the
  // reconciliation it triggers); the rest of Update counts as simulation.
  virtual double LastNetMs() const { return 0.0; }
  // CPU milliseconds the local match's server ticks have used so far; 0 when there is none.
  virtual double EmbeddedServerCpuMs() const { return 0.0; }
  // True while the local player is in the match.
  virtual bool InMatch() const { return true; }
  // True once the connection is lost for good: refused, timed out or disconnected by the
  // server. view().net.status says why.
  virtual bool Failed() const { return false; }
  // True once the server has shut down and told us so: the game is over, not failed.
  virtual bool ServerShutDown() const { return false; }
  // True when the game runs on the wall clock whatever dt it is given (a network session), so
  // animation must follow the wall clock too.
  virtual bool UsesWallClock() const { return false; }
  // The session behind the view, whose snapshots animate the other players tick by tick; null
  // when there is none yet.
  virtual const ClientSession* Session() const { return nullptr; }
};

}  // namespace howl
