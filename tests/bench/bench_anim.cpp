// Animation benchmarks: FABRIK solves (the paper's setups) and whole-character poses.
// Counters: iterations = FABRIK passes per solve (average); error_mm = end effector to target
// after the solve (average); reached = share of solves that ended within tolerance.
#include <cmath>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "common/anim/character.hpp"
#include "common/anim/fabrik.hpp"
#include "common/world/collision.hpp"

namespace howl {
namespace {

// A 3-joint leg (0.45 m + 0.45 m) hanging from the hip, solved to a foot target in front with a
// pole ahead of the knee; tolerance 1 mm, at most 10 passes.
void BM_FabrikLeg(benchmark::State& state) {
  const glm::vec3 rest[3] = {{0, 1, 0}, {0, 0.55f, 0.05f}, {0, 0.1f, 0}};
  const float lengths[2] = {glm::length(rest[1] - rest[0]), glm::length(rest[2] - rest[1])};
  glm::vec3 p[3];
  long passes = 0;
  int k = 0;
  for (auto _ : state) {
    p[0] = rest[0];
    p[1] = rest[1];
    p[2] = rest[2];
    FabrikJob job;
    job.positions = p;
    job.lengths = lengths;
    // A foot target sweeping through a stride, so the solve is not the same every time.
    const float s = static_cast<float>(k++ & 63) / 63.0f;
    job.target = glm::vec3(0.0f, 0.15f + 0.1f * s, -0.3f + 0.6f * s);
    job.use_pole = true;
    job.pole = glm::vec3(0.0f, 0.6f, 1.0f);
    job.tolerance = 1e-3f;
    job.Run();
    passes += job.iterations;
    benchmark::DoNotOptimize(p);
  }
  state.counters["iterations"] =
      benchmark::Counter(static_cast<double>(passes), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_FabrikLeg);

// The paper's setup: a straight chain of `joints` joints, 900 mm long in total, a target 600 mm
// from the root (reachable) or 1200 mm (unreachable); tolerance 1e-3 mm, at most 10 passes
// (`max_iterations`). Every solve starts cold from the straight rest pose: the copy is timed.
void FabrikChain(benchmark::State& state, float target_distance_mm, int max_iterations) {
  const int joints = static_cast<int>(state.range(0));
  const float bone = 900.0f / static_cast<float>(joints - 1);
  std::vector<glm::vec3> rest(joints), p(joints);
  for (int i = 0; i < joints; ++i)
    rest[i] = glm::vec3(bone * static_cast<float>(i), 0, 0);
  const std::vector<float> lengths(joints - 1, bone);
  const glm::vec3 target = glm::normalize(glm::vec3(0.6f, 0.7f, 0.4f)) * target_distance_mm;
  long passes = 0;
  double error = 0.0;
  long reached = 0;
  for (auto _ : state) {
    std::copy(rest.begin(), rest.end(), p.begin());
    FabrikJob job;
    job.positions = p;
    job.lengths = lengths;
    job.target = target;
    job.tolerance = 1e-3f;
    job.max_iterations = max_iterations;
    job.Run();
    passes += job.iterations;
    error += job.error;
    reached += job.error <= job.tolerance;
    benchmark::DoNotOptimize(p.data());
  }
  state.counters["iterations"] =
      benchmark::Counter(static_cast<double>(passes), benchmark::Counter::kAvgIterations);
  state.counters["error_mm"] = benchmark::Counter(error, benchmark::Counter::kAvgIterations);
  state.counters["reached"] =
      benchmark::Counter(static_cast<double>(reached), benchmark::Counter::kAvgIterations);
}
void BM_FabrikChainReachable(benchmark::State& state) {
  FabrikChain(state, 600.0f, 10);
}
// The same solve without the 10-pass cap, so it runs until it meets the 1e-3 mm tolerance:
// what reaching the tolerance costs from the straight rest pose.
void BM_FabrikChainReachableToTolerance(benchmark::State& state) {
  FabrikChain(state, 600.0f, 100);
}
void BM_FabrikChainUnreachable(benchmark::State& state) {
  FabrikChain(state, 1200.0f, 10);
}
BENCHMARK(BM_FabrikChainReachable)->Arg(10);
BENCHMARK(BM_FabrikChainReachableToTolerance)->Arg(10);
BENCHMARK(BM_FabrikChainUnreachable)->Arg(10);

const CharacterRig& Wolf() {
  static CharacterRig rig;
  static bool ok = [] {
    std::string error;
    const bool loaded = CharacterRig::Load(
        std::string(HOWL_SOURCE_DIR) + "/assets/characters/wolf.rig.json", &rig, &error);
    if (!loaded) std::fprintf(stderr, "%s\n", error.c_str());
    return loaded;
  }();
  (void)ok;
  return rig;
}

const CollisionWorld& Floor() {
  static CollisionWorld world;
  static bool built = [] {
    world.Build({{-500, 0, -500}, {500, 0, -500}, {500, 0, 500}, {-500, 0, 500}},
                {0, 2, 1, 0, 3, 2});
    return true;
  }();
  (void)built;
  return world;
}

// One animated player walking in a circle at 3 m/s while aiming; 60 Hz frames.
struct Walker {
  CharacterAnimator anim;
  float phase;
  explicit Walker(float p) : anim(&Wolf()), phase(p) {}
  void Step(float t) {
    const float a = phase + t * 0.3f;
    AnimateInput in;
    in.root_position = glm::vec3(std::cos(a) * 10.0f, 0.0f, std::sin(a) * 10.0f);
    in.velocity = glm::vec3(-std::sin(a), 0.0f, std::cos(a)) * 3.0f;
    in.yaw = std::atan2(in.velocity.x, in.velocity.z);
    in.aim_point = glm::vec3(0.0f, 1.5f, 0.0f);
    in.dt = 1.0f / 60.0f;
    in.world = &Floor();
    anim.Update(in);
  }
};

void BM_AnimateCharacter(benchmark::State& state) {
  Walker w(0.0f);
  float t = 0.0f;
  long passes = 0;
  for (auto _ : state) {
    w.Step(t);
    t += 1.0f / 60.0f;
    passes += w.anim.Debug().ik_iterations;
    benchmark::DoNotOptimize(w.anim.SkinningMatrices().data());
  }
  state.counters["iterations"] =
      benchmark::Counter(static_cast<double>(passes), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_AnimateCharacter);

void BM_AnimateCrowd(benchmark::State& state) {
  std::vector<Walker> crowd;
  for (int i = 0; i < state.range(0); ++i)
    crowd.emplace_back(static_cast<float>(i) * 0.1f);
  float t = 0.0f;
  for (auto _ : state) {
    for (Walker& w : crowd)
      w.Step(t);
    t += 1.0f / 60.0f;
    benchmark::ClobberMemory();
  }
  state.counters["characters"] = static_cast<double>(crowd.size());
}
BENCHMARK(BM_AnimateCrowd)->Arg(64);

}  // namespace
}  // namespace howl
