// howl-server: the dedicated headless server. One match, fixed tick, no window.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include <CLI/CLI.hpp>

#include "common/core/flag_parse.hpp"
#include "common/core/log.hpp"
#include "common/net/enet_transport.hpp"
#include "server/agones/agones_lifecycle.hpp"
#include "server/query_service.hpp"
#include "server/server.hpp"
#include "server/tick_loop.hpp"

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) {
  g_stop.store(true);
}
}  // namespace

int main(int argc, char** argv) {
  howl::ServerConfig config;
  config.level_path = std::string(HOWL_ASSET_DIR) + "/levels/arena.gltf";
  int port = howl::kDefaultPort;
  int max_players = static_cast<int>(config.max_players);

  CLI::App app{"howl-server: authoritative dedicated server for howl"};
  app.add_option("--port", port,
                 "UDP port to listen on (0: one the OS picks, named in the start line)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--bind", config.bind_host, "address to bind (default: every address)");
  app.add_option("--max-players", max_players, "players allowed at once")
      ->check(CLI::Range(1, static_cast<int>(howl::kMaxPlayers)));
  app.add_option("--tick-rate", config.tick_rate, "simulation ticks per second")
      ->check(CLI::Range(10, 240));
  app.add_option("--snapshot-rate", config.snapshot_rate, "snapshots per second to each client")
      ->check(CLI::Range(1, 240));
  app.add_option("--level", config.level_path, "level glTF file (.gltf or .glb)");
  app.add_option("--name", config.name, "server name shown to players");
  app.add_option("--hello-timeout", config.hello_timeout_s,
                 "seconds a new connection has to send its hello")
      ->check(CLI::Range(0.1, 60.0));
  app.add_option("--silence-timeout", config.silence_timeout_s,
                 "seconds without any packet before a peer is dropped and its slot freed")
      ->check(CLI::Range(0.5, 600.0));
  app.add_option("--idle-timeout", config.idle_timeout_s,
                 "seconds without input before a player is dropped")
      ->check(CLI::Range(1.0, 86400.0));
  int max_per_address = static_cast<int>(config.max_per_address);
  app.add_option("--max-per-address", max_per_address,
                 "connections at once from one IP address (0: no limit)")
      ->check(CLI::Range(0, 1024));
  app.add_option("--intermission", config.intermission_s,
                 "seconds the scores stay on show between rounds")
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--match-log", config.match_log_path,
                 "append each finished round to this JSON-lines file (fsynced)");
  app.add_option("--record", config.record_dir,
                 "write each match (first join to last leave) to a demo file in this folder")
      ->check(CLI::ExistingDirectory);
  bool no_discovery = false;
  app.add_flag("--no-discovery", no_discovery, "do not answer LAN discovery pings");
  int discovery_port = howl::kDiscoveryPort;
  app.add_option("--discovery-port", discovery_port,
                 "UDP port for LAN discovery pings, shared with other servers on this host")
      ->check(CLI::Range(1, 65535));
  bool no_lag_compensation = false;
  app.add_flag("--no-lag-compensation", no_lag_compensation,
               "resolve shots against the present instead of the shooter's view (for comparison)");
  int rounds = 0;
  app.add_option("--rounds", rounds, "exit after this many rounds (and the last intermission)")
      ->check(CLI::Range(1, 65535));
  bool agones = false;
  app.add_flag("--agones", agones,
               "talk to the Agones SDK sidecar (implied by AGONES_SDK_HTTP_PORT; port 9358 "
               "without it)");
  std::string agones_api = "v1beta1";
  app.add_option("--agones-api", agones_api, "Agones counters API: v1beta1 or v1alpha1")
      ->check(CLI::IsMember({"v1beta1", "v1alpha1"}));
  std::string agones_counter = "players";
  app.add_option("--agones-player-counter", agones_counter,
                 "Agones counter that holds the player count");
  if (const auto exit_code = howl::ParseFlags(app, argc, argv)) return *exit_code;

  std::string error;
  howl::TickLoopOptions loop;
  loop.stop_after_rounds = static_cast<uint32_t>(rounds);
  if (!howl::ReadTestStallFromEnvironment(&loop.test_stall_after_s, &error)) {
    std::fprintf(stderr, "howl-server: %s\n", error.c_str());
    return 1;
  }
  std::optional<howl::AgonesLifecycleOptions> agones_options;
  const char* sdk_port = std::getenv("AGONES_SDK_HTTP_PORT");
  if (agones || sdk_port != nullptr) {
    howl::AgonesLifecycleOptions o;
    if (sdk_port != nullptr && !howl::ParseAgonesSdkPort(sdk_port, &o.sdk.port, &error)) {
      std::fprintf(stderr, "howl-server: %s\n", error.c_str());
      return 1;
    }
    howl::ParseAgonesApi(agones_api, &o.sdk.api);
    if (!howl::ValidAgonesCounterName(agones_counter)) {
      std::fprintf(stderr,
                   "howl-server: --agones-player-counter must be 1-63 characters of "
                   "[A-Za-z0-9._-], got \"%s\"\n",
                   agones_counter.c_str());
      return howl::kExitBadFlags;
    }
    o.player_counter = agones_counter;
    agones_options = o;
  }
  config.lag_compensation = !no_lag_compensation;
  config.max_per_address = static_cast<size_t>(max_per_address);
  config.port = static_cast<uint16_t>(port);
  config.max_players = static_cast<size_t>(max_players);
  if (!no_discovery && discovery_port == port) {
    std::fprintf(stderr,
                 "howl-server: --discovery-port %d is the game port; pick another or pass "
                 "--no-discovery\n",
                 discovery_port);
    return howl::kExitBadFlags;
  }
  // Flags that are each in range but do not fit together (a snapshot rate above the tick
  // rate) are bad flags too; Start() checks the same again for every caller.
  if (!howl::ValidateServerConfig(config, &error)) {
    std::fprintf(stderr, "howl-server: %s\n", error.c_str());
    return howl::kExitBadFlags;
  }

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGPIPE, SIG_IGN);

  // The query service reads the server, and the server owns the transport that calls it.
  howl::Server server;
  howl::QueryService queries(server);
  howl::EnetServerOptions net;
  net.bind_host = config.bind_host;
  net.port = config.port;
  net.peer_slots = config.max_players + howl::kExtraPeerSlots;
  net.max_per_address = config.max_per_address;
  // ENet's own timeout for unacknowledged reliable data matches the server's silence timeout.
  net.peer_timeout_s = config.silence_timeout_s;
  net.datagram_handler = queries.Handler();
  std::unique_ptr<howl::ServerTransport> transport = howl::CreateEnetServer(net, &error);
  if (transport == nullptr || !server.Start(config, std::move(transport), &error)) {
    std::fprintf(stderr, "howl-server: %s\n", error.c_str());
    return 1;
  }
  if (!no_discovery) {
    // A server without discovery still plays: players can connect by address.
    if (queries.OpenDiscovery(static_cast<uint16_t>(discovery_port), &error)) {
      if (config.log_to_stdout) {
        howl::LogLine("server", "discovery port=" + std::to_string(discovery_port));
      }
    } else {
      howl::LogLine("server", "discovery off: " + error);
    }
  }
  loop.between_ticks = [&queries] { queries.Poll(); };
  loop.wake_socket = queries.DiscoveryHandle();
  // Only once the port is bound: Ready tells Agones that players may be sent here.
  std::optional<howl::AgonesLifecycle> lifecycle;
  if (agones_options) {
    lifecycle.emplace(*agones_options);
    lifecycle->OnStarted(config.level_path);
    loop.after_tick = [&](double now_s) { return lifecycle->OnTick(now_s, server.PlayerCount()); };
  }
  const howl::TickLoopEnd end = howl::RunTickLoop(server, g_stop, loop);
  if (config.log_to_stdout) howl::LogLine("server", queries.StatsLine());
  if (lifecycle) lifecycle->OnStopping();
  // Only a sidecar that never accepted Ready ends the loop from the hook: the pod is useless.
  return end == howl::TickLoopEnd::kHookStopped ? 1 : 0;
}
