#include "server/tick_loop.hpp"

#include <poll.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>

#include "common/core/log.hpp"
#include "server/server.hpp"

namespace howl {
namespace {

double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
}

// After a stall longer than this the loop resumes from now instead of simulating a burst of
// catch-up ticks; the server's clock still counts the skipped time.
constexpr auto kMaxBacklog = std::chrono::milliseconds(250);
constexpr uint32_t kShutdownLinger_ms = 300;
constexpr auto kMaxSleep = std::chrono::milliseconds(20);

// Waits up to `timeout` for `fd` to become readable; true when it is, or when it reports an
// error (the read that follows takes the error, so the wait does not spin on it).
bool WaitReadable(int fd, std::chrono::nanoseconds timeout) {
  const long long ns = std::max<long long>(0, timeout.count());
  const timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
  pollfd p{fd, POLLIN, 0};
  return ppoll(&p, 1, &ts, nullptr) > 0;
}

// Checked after each tick, so the loop ends before the tick that would start the next round.
bool RoundsDone(const Server& server, uint32_t rounds) {
  if (rounds == 0 || server.RoundsFinished() < rounds) return false;
  return server.Phase() == RoundPhase::kPlaying || server.IntermissionLeft() <= 0.0;
}

}  // namespace

bool ReadTestStallFromEnvironment(double* seconds, std::string* error) {
  const char* text = std::getenv("HOWL_TEST_STALL_AFTER_S");
  if (text == nullptr) return true;
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (*text == '\0' || end == nullptr || *end != '\0' || !std::isfinite(value) || value < 0.0) {
    *error = std::string("HOWL_TEST_STALL_AFTER_S must be a number of seconds >= 0, got \"") +
             text + "\"";
    return false;
  }
  *seconds = value;
  return true;
}

TickLoopEnd RunTickLoop(Server& server, const std::atomic<bool>& stop,
                        const TickLoopOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto tick_length = std::chrono::nanoseconds(1'000'000'000LL / server.Config().tick_rate);
  const auto start = Clock::now();
  auto next_tick = start;
  const double cpu_start = CpuSeconds();
  TickLoopEnd end = TickLoopEnd::kStopped;
  bool stalled = false;
  bool waited = false;  // since the last tick
  while (!stop.load(std::memory_order_relaxed)) {
    const auto now = Clock::now();
    const double now_s = std::chrono::duration<double>(now - start).count();
    if (options.test_stall_after_s >= 0.0 && now_s >= options.test_stall_after_s) {
      if (!stalled && server.Config().log_to_stdout) LogLine("server", "test stall: ticking stops");
      stalled = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    if (now < next_tick) {
      // The game socket is left alone until the tick: the tick drains everything that arrived,
      // so traffic costs one receive per datagram and no wake-up per datagram. Waits are
      // bounded so the stop flag stays responsive at low tick rates.
      const auto until = std::min(next_tick, now + kMaxSleep);
      if (options.wake_socket >= 0 && options.between_ticks) {
        if (WaitReadable(options.wake_socket, until - now)) options.between_ticks();
        waited = true;
      } else {
        std::this_thread::sleep_until(until);
      }
      continue;
    }
    // A server running behind never waits between ticks; it still answers between them.
    if (!waited && options.wake_socket >= 0 && options.between_ticks &&
        WaitReadable(options.wake_socket, std::chrono::nanoseconds(0))) {
      options.between_ticks();
    }
    waited = false;
    server.Tick(now_s);
    next_tick += tick_length;
    if (Clock::now() - next_tick > kMaxBacklog) next_tick = Clock::now();
    if (options.after_tick && !options.after_tick(now_s)) {
      end = TickLoopEnd::kHookStopped;
      break;
    }
    if (RoundsDone(server, options.stop_after_rounds)) {
      if (server.Config().log_to_stdout) {
        LogLine("server", "rounds done rounds=" + std::to_string(server.RoundsFinished()));
      }
      end = TickLoopEnd::kRoundsDone;
      break;
    }
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  if (server.Config().log_to_stdout) {
    LogLine("server", server.StatsLine(wall, CpuSeconds() - cpu_start));
  }
  // A match that ran its --rounds ended as planned; every other end is a shutdown.
  server.Shutdown(end == TickLoopEnd::kRoundsDone ? DisconnectReason::kMatchOver
                                                  : DisconnectReason::kServerShutdown,
                  kShutdownLinger_ms);
  return end;
}

}  // namespace howl
