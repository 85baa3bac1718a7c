// Collision and movement costs on the committed arena.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>

#include "common/sim/movement.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"
#include "tests/bench/bench_arena.hpp"

namespace howl {
namespace {

using bench::Arena;
using bench::GetArena;

// Fixed pseudo-random rays from player height in random directions across the arena.
std::vector<std::pair<glm::vec3, glm::vec3>> Rays(int count) {
  std::vector<std::pair<glm::vec3, glm::vec3>> rays;
  uint32_t x = 1u;
  auto next = [&x] {
    x = x * 1664525u + 1013904223u;
    return static_cast<float>(x >> 8) / 16777216.0f;
  };
  while (static_cast<int>(rays.size()) < count) {
    const glm::vec3 o(next() * 36.0f - 18.0f, 0.5f + next() * 2.0f, next() * 36.0f - 18.0f);
    glm::vec3 d(next() * 2.0f - 1.0f, next() * 0.6f - 0.4f, next() * 2.0f - 1.0f);
    if (glm::length(d) < 0.1f) continue;
    rays.emplace_back(o, glm::normalize(d));
  }
  return rays;
}

void BM_Raycast(benchmark::State& state) {
  const Arena& arena = GetArena();
  const auto rays = Rays(1024);
  size_t i = 0;
  int hits = 0;
  for (auto _ : state) {
    RayHit hit;
    const auto& r = rays[i++ & 1023];
    hits += arena.world.Raycast(r.first, r.second, 100.0f, &hit) ? 1 : 0;
    benchmark::DoNotOptimize(hit);
  }
  state.counters["hit_rate"] =
      benchmark::Counter(static_cast<double>(hits) / static_cast<double>(state.iterations()));
  state.counters["triangles"] = arena.world.TriangleCount();
}
BENCHMARK(BM_Raycast);

void BM_SweepCapsule(benchmark::State& state) {
  const Arena& arena = GetArena();
  const auto rays = Rays(1024);
  size_t i = 0;
  for (auto _ : state) {
    const auto& r = rays[i++ & 1023];
    const glm::vec3 feet(r.first.x, 0.01f, r.first.z);
    const Capsule cap{feet + glm::vec3(0, 0.3f, 0), feet + glm::vec3(0, 1.4f, 0), 0.3f};
    SweepHit hit;
    benchmark::DoNotOptimize(
        arena.world.SweepCapsule(cap, glm::vec3(r.second.x, 0, r.second.z) * 0.1f, &hit));
  }
}
BENCHMARK(BM_SweepCapsule);

// One player's tick of movement, walking around the arena with changing inputs.
void BM_MovementTick(benchmark::State& state) {
  const Arena& arena = GetArena();
  MoveParams params;
  MoveState s;
  s.position = arena.level.spawns[0].position;
  MoveInput in;
  in.forward = 1.0f;
  uint32_t tick = 0;
  for (auto _ : state) {
    // Turn slowly and strafe now and then so the walk meets walls, stairs and ramps.
    in.yaw = static_cast<float>(tick % 1200) * (6.2831853f / 1200.0f);
    in.right = (tick / 90) % 3 == 0 ? 1.0f : 0.0f;
    SimulateMove(arena.world, params, in, &s);
    benchmark::DoNotOptimize(s);
    ++tick;
  }
}
BENCHMARK(BM_MovementTick);

// Movement at max fall speed, the most sub-stepped case.
void BM_MovementTickFalling(benchmark::State& state) {
  const Arena& arena = GetArena();
  MoveParams params;
  for (auto _ : state) {
    MoveState s;
    s.position = glm::vec3(3.0f, 10.0f, 3.0f);
    s.velocity = glm::vec3(0.0f, -params.max_fall_speed, 0.0f);
    SimulateMove(arena.world, params, MoveInput{}, &s);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_MovementTickFalling);

}  // namespace
}  // namespace howl
