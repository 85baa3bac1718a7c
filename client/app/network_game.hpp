// The game over the network: a ClientSession to a server (remote, or an embedded one on loopback
// with headless bots in this process), turned into a GameView each frame.
#pragma once

#include <atomic>
#include <ctime>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "client/app/game_view.hpp"

namespace howl {

struct Level;
class CollisionWorld;
class ClientSession;
class Server;
class BotBrain;
class SceneDirector;

struct NetworkGameConfig {
  std::string connect;  // HOST:PORT; empty starts an embedded server on loopback
  std::string name = "player";
  int bots = 3;  // headless bots joining the embedded server
  std::string level_path;
  // Seconds between an embedded bot's shots: sparring partners shoot less often than the server
  // allows, so a human still finds targets to hit.
  double bot_fire_interval_s = 2.5;
  // Steers the embedded bots that have a spot in a staged scene (slot 1 + bot index); they do not
  // fire. Null for a normal match. Not owned.
  SceneDirector* scene = nullptr;
};

class NetworkGame : public Game {
 public:
  NetworkGame(const Level& level, const CollisionWorld& world);
  ~NetworkGame() override;
  // Starts the embedded server (when asked) and connects; false with *error.
  bool Start(const NetworkGameConfig& config, std::string* error);
  // Runs the session on the wall clock; `dt_s` only ages the lasers.
  void Update(const PlayerCommand& command, double dt_s) override;
  const GameView& view() const override { return view_; }
  void Disconnect() override;
  double LastNetMs() const override { return net_ms_; }
  bool UsesWallClock() const override { return true; }
  bool InMatch() const override;
  bool Failed() const override;
  double EmbeddedServerCpuMs() const override;

 private:
  struct Bot;
  double Now() const;
  void Tick(const PlayerCommand& command, double now_s);
  void AddLaser(uint32_t shooter, const glm::vec3& from, const glm::vec3& to, bool hit);

  const Level& level_;
  const CollisionWorld& world_;
  std::unique_ptr<Server> server_;
  std::thread server_thread_;
  std::atomic<bool> server_stop_{false};
  clockid_t server_clock_{};  // CPU-time clock of server_thread_
  bool has_server_clock_ = false;
  std::unique_ptr<ClientSession> session_;
  std::vector<std::unique_ptr<Bot>> bots_;
  std::string address_;
  GameView view_;
  double start_s_ = 0.0;
  double bot_fire_interval_s_ = 2.5;
  double next_tick_s_ = 0.0;
  bool pending_fire_ = false;
  SceneDirector* scene_ = nullptr;
  double net_ms_ = 0.0;
  uint64_t last_snapshots_ = 0;
  double rate_window_start_s_ = 0.0;
};

}  // namespace howl
