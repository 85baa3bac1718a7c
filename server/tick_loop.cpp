#include "server/tick_loop.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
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

}  // namespace

void RunTickLoop(Server& server, const std::atomic<bool>& stop) {
  using Clock = std::chrono::steady_clock;
  const auto tick_length = std::chrono::nanoseconds(1'000'000'000LL / server.Config().tick_rate);
  const auto start = Clock::now();
  auto next_tick = start;
  const double cpu_start = CpuSeconds();
  while (!stop.load(std::memory_order_relaxed)) {
    const auto now = Clock::now();
    if (now < next_tick) {
      // The socket is left alone until the tick: the tick drains everything that arrived, so
      // traffic costs one receive per datagram and no wake-up per datagram. Sleeps are bounded
      // so the stop flag stays responsive at low tick rates.
      std::this_thread::sleep_until(std::min(next_tick, now + kMaxSleep));
      continue;
    }
    server.Tick(std::chrono::duration<double>(now - start).count());
    next_tick += tick_length;
    if (Clock::now() - next_tick > kMaxBacklog) next_tick = Clock::now();
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  if (server.Config().log_to_stdout) {
    LogLine("server", server.StatsLine(wall, CpuSeconds() - cpu_start));
  }
  server.Shutdown(DisconnectReason::kServerShutdown, kShutdownLinger_ms);
}

}  // namespace howl
