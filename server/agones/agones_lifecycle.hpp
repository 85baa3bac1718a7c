// What howl-server tells Agones and when: Ready once the UDP port is bound, its level and protocol
// as labels, the GameServer read back for the log, a health ping every health_interval_s of tick
// loop time, the player count as a counter whenever it changes, and Shutdown when it stops.
// The HTTP work runs on the worker's thread; every call here returns at once.
#pragma once

#include <cstdint>
#include <string>

#include "server/agones/agones_sdk.hpp"
#include "server/agones/agones_worker.hpp"

namespace howl {

struct AgonesLifecycleOptions {
  AgonesSdkOptions sdk;
  AgonesWorkerOptions worker;
  std::string player_counter = "players";
  // Agones marks a GameServer Unhealthy after failureThreshold periods without a ping
  // (deploy/agones: 3 x 5 s); pinging every 2 s leaves room for a missed ping or two.
  double health_interval_s = 2.0;
  double drain_timeout_s = 2.0;
};

// Label keys; the sidecar stores them as agones.dev/sdk-<key>.
constexpr const char* kLevelLabel = "howl-level";
constexpr const char* kProtocolLabel = "howl-protocol";

class AgonesLifecycle {
 public:
  explicit AgonesLifecycle(const AgonesLifecycleOptions& options);

  // The server is listening: Ready, the labels (the level file's stem, the protocol version),
  // then the GameServer as the sidecar sees it.
  void OnStarted(const std::string& level_path);

  // After each tick, with the tick loop's clock. A loop that stops ticking stops the pings, so
  // Agones notices a hung server. False once Ready has failed for good: the server should exit.
  bool OnTick(double now_s, size_t player_count);

  // The server is stopping: Shutdown, then at most drain_timeout_s for what is still queued.
  void OnStopping();

 private:
  AgonesLifecycleOptions options_;
  AgonesWorker worker_;
  bool pinged_ = false;
  double last_ping_s_ = 0.0;
  int64_t reported_players_ = -1;  // -1: none reported yet
  bool stopped_ = false;
};

}  // namespace howl
