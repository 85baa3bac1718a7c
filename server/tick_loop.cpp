#include "server/tick_loop.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>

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

}  // namespace

void RunTickLoop(Server& server, const std::atomic<bool>& stop,
                 const std::function<void()>& between_ticks) {
  using Clock = std::chrono::steady_clock;
  const auto tick_length = std::chrono::nanoseconds(1'000'000'000LL / server.Config().tick_rate);
  const auto start = Clock::now();
  auto next_tick = start;
  const double cpu_start = CpuSeconds();
  while (!stop.load(std::memory_order_relaxed)) {
    if (between_ticks) between_ticks();
    const auto now = Clock::now();
    if (now < next_tick) {
      const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next_tick - now);
      // Short waits keep the stop flag responsive; the transport wakes early on traffic.
      server.Wait(static_cast<uint32_t>(std::clamp<int64_t>(wait.count(), 0, 5)));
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
