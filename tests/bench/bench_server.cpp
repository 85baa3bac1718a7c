// The real server tick at scale: 64 bots walking and shooting in the arena, the server at 128 Hz
// with 64 Hz snapshots, over the in-memory network (no impairment, so every input and snapshot
// arrives). Only the server's ticks are timed, on this thread's CPU clock: the bots' sessions run
// between them, untimed. What the server spends on its transport's events and sends is included,
// as it is in howl-server; what ENet's sockets add there is measured by the bot report.
//
// BM_ServerTickPaced runs the same ticks on the wall clock, 1/128 s apart, with the thread asleep
// between them as howl-server's is. The difference from BM_ServerTick is what sleeping between
// ticks costs the tick itself on this host: caches, TLB and a halted CPU that take time to come
// back. On a virtual machine that is large, and it is in every figure measured on the real
// server process.
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>
#include <thread>

#include "client/local/local_match.hpp"
#include "tests/bench/bench_arena.hpp"

namespace howl {
namespace {

constexpr int kTickRate = 128;
constexpr int kSnapshotRate = 64;
constexpr double kWarmup_s = 3.0;  // every bot joined and moving before timing starts

void RunServerTicks(benchmark::State& state, bool paced) {
  const bench::Arena& arena = bench::GetArena();
  const int players = static_cast<int>(state.range(0));
  LocalMatchConfig config;
  config.server.level_path = HOWL_SOURCE_DIR "/assets/levels/arena.gltf";
  config.server.tick_rate = kTickRate;
  config.server.snapshot_rate = kSnapshotRate;
  config.server.max_players = static_cast<size_t>(players);
  config.server.max_per_address = 0;
  config.server.log_to_stdout = false;
  config.bots = players;
  config.bot_options.skill = 1.0f;  // bots that shoot nearly as often as the server allows
  config.seed = 5;
  LocalMatch match;
  std::string error;
  if (!match.Start(config, &arena.world, &arena.level, 0.0, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  long tick = 0;
  const auto advance = [&] {
    ++tick;
    match.Advance(static_cast<double>(tick) / kTickRate);
  };
  while (tick < static_cast<long>(kWarmup_s * kTickRate))
    advance();
  if (match.server().PlayerCount() != static_cast<size_t>(players)) {
    state.SkipWithError("not every bot joined");
    return;
  }
  const ServerStats before = match.server().Stats();
  double server_s = 0.0;
  const auto interval = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / kTickRate));
  auto next = std::chrono::steady_clock::now();
  for (auto _ : state) {
    if (paced) {
      next += interval;
      std::this_thread::sleep_until(next);
    }
    // LocalMatch times its server ticks on the same thread CPU clock; take the difference.
    const double cpu0 = match.ServerCpuMs();
    advance();
    const double spent_s = (match.ServerCpuMs() - cpu0) * 1e-3;
    server_s += spent_s;
    state.SetIterationTime(spent_s);
  }
  const ServerStats& after = match.server().Stats();
  const double ticks = static_cast<double>(after.ticks - before.ticks);
  state.counters["players"] = static_cast<double>(match.server().PlayerCount());
  state.counters["shots_per_s"] =
      static_cast<double>(after.shots - before.shots) * kTickRate / ticks;
  state.counters["snapshot_bytes_per_tick"] =
      static_cast<double>(after.snapshot_bytes - before.snapshot_bytes) / ticks;
  // Of those, the snapshot history (the previous ticks' players, for the tick animation).
  state.counters["history_bytes_per_tick"] =
      static_cast<double>(after.snapshot_history_bytes - before.snapshot_history_bytes) / ticks;
  state.counters["server_ms_per_tick"] = server_s * 1e3 / ticks;
}
void BM_ServerTick(benchmark::State& state) {
  RunServerTicks(state, false);
}
BENCHMARK(BM_ServerTick)->Arg(16)->Arg(64)->UseManualTime()->Unit(benchmark::kMicrosecond);

void BM_ServerTickPaced(benchmark::State& state) {
  RunServerTicks(state, true);
}
// Google Benchmark's default half second of timed ticks is about 18 s of wall clock here.
BENCHMARK(BM_ServerTickPaced)->Arg(64)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace howl
