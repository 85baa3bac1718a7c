// What a client spends animating every player on server ticks (TickAnimator::Step), with and
// without the live fidelity measurement (BM_TickAnimator/64/1 and /64/0): 64 players walking
// circles over the committed arena with the committed wolf, one iteration per 60 Hz tick.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <benchmark/benchmark.h>

#include "client/anim/tick_animator.hpp"
#include "client/core/world_view.hpp"
#include "common/anim/character.hpp"
#include "tests/bench/bench_arena.hpp"

namespace howl {
namespace {

const CharacterRig& WolfRig() {
  static const CharacterRig rig = [] {
    CharacterRig r;
    std::string error;
    if (!CharacterRig::Load(HOWL_SOURCE_DIR "/assets/characters/wolf.rig.json", &r, &error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      std::abort();
    }
    return r;
  }();
  return rig;
}

void BM_TickAnimator(benchmark::State& state) {
  const bench::Arena& arena = bench::GetArena();
  TickAnimator animator(&WolfRig(), &arena.world);
  animator.MeasureFidelity(state.range(1) != 0);
  constexpr int kRate = 60;
  WorldView view;
  view.players.resize(static_cast<size_t>(state.range(0)));
  uint32_t tick = 0;
  for (auto _ : state) {
    ++tick;
    const float t = static_cast<float>(tick) / kRate;
    for (size_t i = 0; i < view.players.size(); ++i) {
      PlayerView& p = view.players[i];
      // Circles of 3 to 9 m about the arena's middle at 3 m/s.
      const float radius = 3.0f + static_cast<float>(i % 7);
      const float a = static_cast<float>(i) * 0.7f + t * 3.0f / radius;
      p.id = static_cast<uint8_t>(i);
      p.name = "bot";
      p.position = glm::vec3(std::cos(a) * radius, 0.0f, std::sin(a) * radius);
      p.velocity = glm::vec3(-std::sin(a), 0.0f, std::cos(a)) * 3.0f;
      p.yaw = std::atan2(p.velocity.x, p.velocity.z);
      p.aim_point = p.position + p.velocity * 5.0f + glm::vec3(0.0f, 1.0f, 0.0f);
    }
    view.render_tick = tick;
    animator.Step(view, kRate);
    benchmark::ClobberMemory();
  }
  state.counters["players"] = static_cast<double>(view.players.size());
}
BENCHMARK(BM_TickAnimator)->Args({64, 1})->Args({64, 0});

}  // namespace
}  // namespace howl
