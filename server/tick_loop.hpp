// Tick pacing on the wall clock, for howl-server: ticks at the configured rate, sleeping in the
// transport between them, until `stop`; then the stats line and the shutdown.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

namespace howl {

class Server;

struct TickLoopOptions {
  // Stop once this many rounds have finished and the last one's intermission is over, so the
  // final scores stay on show; the next round never starts (0: never).
  uint32_t stop_after_rounds = 0;
  // Called after every tick with the loop's clock (seconds since it started); returning false
  // stops the loop. Where howl-server hangs the work that is not the match's, e.g. Agones.
  std::function<bool(double now_s)> after_tick;
  // Test only: after this many seconds the loop stops ticking and only sleeps (it still obeys
  // `stop`), standing in for a hung server (< 0: never). Set from HOWL_TEST_STALL_AFTER_S.
  double test_stall_after_s = -1.0;
  // Called between ticks whenever `wake_socket` has something to read (the LAN discovery
  // socket's poll). The loop waits on that socket instead of sleeping, so a quiet socket costs
  // nothing: one wait per tick, no reads.
  std::function<void()> between_ticks;
  int wake_socket = -1;  // a descriptor to wait on, or -1 for none
};

enum class TickLoopEnd : uint8_t {
  kStopped,     // `stop` was set (a signal)
  kRoundsDone,  // stop_after_rounds reached
  kHookStopped  // after_tick returned false
};

// Reads HOWL_TEST_STALL_AFTER_S into `seconds` (left alone when unset). The integration test of
// Agones health uses it to show that a loop that stops ticking stops the health pings; nothing
// else should set it. False with a message when it is not a number of seconds >= 0.
bool ReadTestStallFromEnvironment(double* seconds, std::string* error);

// Runs until `stop` becomes true (or an option ends it), then tells every client why and
// returns (within about 0.3 s).
TickLoopEnd RunTickLoop(Server& server, const std::atomic<bool>& stop,
                        const TickLoopOptions& options = {});

}  // namespace howl
