// A whole match in one process and one thread: the real server over the in-memory network,
// with bots and optionally the local player's session, all advanced from the caller's clock.
// The graphical client plays its offline game on it; the deterministic netcode tests measure it.
// Same seed and same sequence of Advance() times give the same match, byte for byte.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "client/bot/bot_player.hpp"
#include "client/core/tick_clock.hpp"
#include "common/net/memory_transport.hpp"
#include "server/server.hpp"

namespace howl {

struct LocalMatchConfig {
  ServerConfig server;  // level_path required; port and bind are unused
  int bots = 3;
  BotOptions bot_options;  // every bot's, unless per_bot_options names the bot's own
  // Bot i plays with per_bot_options[i] where i < its size (mixed skills, an idle player).
  std::vector<BotOptions> per_bot_options;
  ConnectOptions bot_connect;  // hit agreement, timeouts, ...
  uint32_t seed = 1;           // the network's and the bots' choices
  Impairment up;               // client-to-server link of every connection
  Impairment down;             // server-to-client
};

class LocalMatch {
 public:
  LocalMatch();
  ~LocalMatch();
  LocalMatch(const LocalMatch&) = delete;
  LocalMatch& operator=(const LocalMatch&) = delete;

  // Starts the server and connects the bots at `now_s`. `world` and `level` are the same level
  // the server loads, for the bots' prediction and sight; not owned.
  bool Start(const LocalMatchConfig& config, const CollisionWorld* world, const Level* level,
             double now_s, std::string* error);
  // Connects `session` to the match over the in-memory network.
  void Join(ClientSession* session, const std::string& name, const ConnectOptions& options,
            double now_s);
  // Runs the server ticks due by `now_s` (each at its own tick time), then the bots.
  void Advance(double now_s);
  // Stops the server: every session is told it is shutting down.
  void Stop();

  Server& server() { return *server_; }
  std::vector<std::unique_ptr<BotPlayer>>& bots() { return bots_; }
  // CPU milliseconds spent in server ticks so far (this thread's CPU clock).
  double ServerCpuMs() const { return server_cpu_ms_; }

 private:
  LocalMatchConfig config_;
  std::unique_ptr<MemoryNetwork> network_;
  std::unique_ptr<Server> server_;
  std::vector<std::unique_ptr<BotPlayer>> bots_;
  TickClock server_clock_;
  double server_cpu_ms_ = 0.0;
  bool running_ = false;
};

}  // namespace howl
