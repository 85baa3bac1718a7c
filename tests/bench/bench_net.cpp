// Snapshot encoding and server tick cost over the real code paths: players walking the arena with
// the shared movement, frames built as the server builds them, delta-encoded against a baseline
// as old as the acknowledgement at about 150 ms round trip.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "common/net/protocol.hpp"
#include "common/net/snapshot_codec.hpp"
#include "common/sim/movement_step.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"
#include "tests/bench/bench_arena.hpp"

namespace howl {
namespace {

constexpr int kTickRate = 60;
constexpr int kSnapshotRate = 30;
constexpr int kTicksPerSnapshot = kTickRate / kSnapshotRate;
// Acks arrive one round trip plus up to a snapshot interval after sending: at 150 ms, about five
// snapshots back.
constexpr int kBaselineAgeSnapshots = 5;
// Bytes a snapshot costs on the wire beyond its payload: message type, ticks and length
// (11 bytes), ENet's protocol and unreliable-command headers (12 bytes).
constexpr double kPerPacketOverhead = 23.0;

using bench::Arena;
using bench::GetArena;

// Players that walk in a direction for a second or two, then turn, aiming ahead of themselves.
std::vector<SnapshotFrame> SimulateFrames(int players, int snapshots, uint32_t seed) {
  const Arena& arena = GetArena();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> angle(0.0f, 6.2831853f);
  std::vector<MoveState> states(static_cast<size_t>(players));
  std::vector<float> yaw(static_cast<size_t>(players));
  std::vector<int> turn_in(static_cast<size_t>(players), 0);
  for (int i = 0; i < players; ++i) {
    const SpawnPoint& spawn =
        arena.level.spawns[static_cast<size_t>(i) % arena.level.spawns.size()];
    states[static_cast<size_t>(i)].position = spawn.position + glm::vec3(0.3f * (i / 8), 0, 0);
    yaw[static_cast<size_t>(i)] = spawn.yaw;
  }
  MoveParams params;
  std::vector<SnapshotFrame> frames;
  uint32_t sequence = 0;
  for (int tick = 1; tick <= snapshots * kTicksPerSnapshot; ++tick) {
    ++sequence;
    for (int i = 0; i < players; ++i) {
      const size_t k = static_cast<size_t>(i);
      if (--turn_in[k] <= 0) {
        yaw[k] = angle(rng);
        turn_in[k] = 60 + static_cast<int>(rng() % 60);
      }
      InputCmd cmd;
      cmd.sequence = sequence;
      cmd.forward = 127;
      cmd.yaw = QuantizeYaw(yaw[k]);
      StepPlayer(arena.world, params, cmd, &states[k]);
    }
    if (tick % kTicksPerSnapshot != 0) continue;
    SnapshotFrame f;
    f.tick = static_cast<uint32_t>(tick);
    f.last_input = sequence;
    f.round = 1;
    for (int i = 0; i < players; ++i) {
      const size_t k = static_cast<size_t>(i);
      EntityState e;
      e.id = static_cast<uint8_t>(i);
      const glm::vec3 aim = states[k].position + YawForward(yaw[k]) * 15.0f + glm::vec3(0, 1.3f, 0);
      for (int c = 0; c < 3; ++c) {
        e.pos[c] = QuantizeCoord(states[k].position[c]);
        e.vel[c] = QuantizeCoord(states[k].velocity[c]);
        e.aim[c] = QuantizeAim(aim[c]);
      }
      e.yaw = QuantizeYaw(yaw[k]);
      e.flags = states[k].grounded ? kSnapGrounded : 0;
      f.entities.push_back(e);
    }
    for (const TargetSpec& t : arena.level.targets) {
      const glm::vec3 p = TargetPositionAt(t, tick / static_cast<double>(kTickRate));
      TargetSnap ts;
      for (int c = 0; c < 3; ++c)
        ts.pos[c] = QuantizeCoord(p[c]);
      f.targets.push_back(ts);
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

void BM_SnapshotEncode(benchmark::State& state) {
  const int players = static_cast<int>(state.range(0));
  const std::vector<SnapshotFrame> frames = SimulateFrames(players, 300, 7);
  std::vector<uint8_t> payload;
  std::vector<TargetSnap> rails;
  size_t index = kBaselineAgeSnapshots;
  double bytes = 0.0;
  double encoded = 0.0;
  for (auto _ : state) {
    const SnapshotFrame& frame = frames[index];
    const SnapshotFrame& baseline = frames[index - kBaselineAgeSnapshots];
    PredictTargets(GetArena().level, frame.tick, kTickRate, &rails);
    EncodeSnapshotFrame(frame, &baseline, 0, kTickRate, &payload, rails);
    benchmark::DoNotOptimize(payload.data());
    bytes += static_cast<double>(payload.size());
    encoded += 1.0;
    if (++index == frames.size()) index = kBaselineAgeSnapshots;
  }
  const double per_snapshot = bytes / encoded;
  state.counters["payload_bytes_per_snapshot"] = per_snapshot;
  state.counters["wire_bytes_per_s"] = (per_snapshot + kPerPacketOverhead) * kSnapshotRate;
  // The same frames with no baseline: what a full snapshot costs.
  EncodeSnapshotFrame(frames.back(), nullptr, 0, kTickRate, &payload);
  state.counters["full_snapshot_bytes"] = static_cast<double>(payload.size());
}
BENCHMARK(BM_SnapshotEncode)->Arg(16)->Arg(64);

void BM_SnapshotDecode(benchmark::State& state) {
  const int players = static_cast<int>(state.range(0));
  const std::vector<SnapshotFrame> frames = SimulateFrames(players, 60, 11);
  std::vector<std::vector<uint8_t>> payloads;
  for (size_t i = kBaselineAgeSnapshots; i < frames.size(); ++i) {
    payloads.emplace_back();
    EncodeSnapshotFrame(frames[i], &frames[i - kBaselineAgeSnapshots], 0, kTickRate,
                        &payloads.back());
  }
  size_t index = 0;
  SnapshotFrame out;
  const char* error = nullptr;
  for (auto _ : state) {
    const size_t f = index + kBaselineAgeSnapshots;
    const bool ok =
        DecodeSnapshotFrame(payloads[index], frames[f].tick, &frames[f - kBaselineAgeSnapshots], 0,
                            kTickRate, &out, &error);
    benchmark::DoNotOptimize(ok);
    if (++index == payloads.size()) index = 0;
  }
}
BENCHMARK(BM_SnapshotDecode)->Arg(16)->Arg(64);

}  // namespace
}  // namespace howl
