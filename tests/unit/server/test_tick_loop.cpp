#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "common/net/memory_transport.hpp"
#include "server/server.hpp"
#include "server/tick_loop.hpp"

namespace howl {
namespace {

// A server whose every tick overruns its length never waits between ticks; the socket the loop
// waits on there (LAN discovery's) must still be served between them.
TEST(TickLoop, AServerRunningBehindStillServesItsWakeSocket) {
  ServerConfig config;
  config.level_path = std::string(HOWL_SOURCE_DIR) + "/assets/levels/arena.gltf";
  config.tick_rate = 128;
  config.snapshot_rate = 64;
  config.log_to_stdout = false;
  MemoryNetwork network(1, config.max_players + kExtraPeerSlots);
  Server server;
  std::string error;
  ASSERT_TRUE(server.Start(config, network.Listen(), &error)) << error;
  int pair[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK, 0, pair), 0);
  std::atomic<bool> stop{false};
  int ticks = 0, served = 0;
  TickLoopOptions options;
  options.wake_socket = pair[0];
  options.between_ticks = [&] {
    char byte;
    while (recv(pair[0], &byte, 1, 0) == 1)
      ++served;
  };
  options.after_tick = [&](double) {
    // Each tick takes twice its length (7.8 ms at 128 Hz), and a query comes in meanwhile.
    std::this_thread::sleep_for(std::chrono::milliseconds(16));
    const char byte = 1;
    EXPECT_EQ(send(pair[1], &byte, 1, 0), 1);
    return ++ticks < 20;
  };
  EXPECT_EQ(RunTickLoop(server, stop, options), TickLoopEnd::kHookStopped);
  // One query comes in after each tick and is served before the next: 19 of the 20.
  EXPECT_GE(served, 19);
  close(pair[0]);
  close(pair[1]);
}

}  // namespace
}  // namespace howl
