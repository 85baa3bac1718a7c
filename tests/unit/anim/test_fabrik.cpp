// FABRIK job: properties over random chains, and every degenerate case by name. Tolerances are
// stated per check; positions are in arbitrary units (the job is unit-free).
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "common/anim/fabrik.hpp"

namespace howl {
namespace {

constexpr float kLengthRelTol = 1e-5f;

float MaxLengthError(const std::vector<glm::vec3>& p, const std::vector<float>& len) {
  float worst = 0.0f;
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const float d = glm::length(p[i + 1] - p[i]);
    worst = std::max(worst, std::abs(d - len[i]) / std::max(len[i], 1e-6f));
  }
  return worst;
}

struct Chain {
  std::vector<glm::vec3> p;
  std::vector<float> len;
  float total = 0.0f;
};

Chain Straight(int joints, float bone, glm::vec3 dir = {1, 0, 0}) {
  Chain c;
  for (int i = 0; i < joints; ++i)
    c.p.push_back(dir * (bone * static_cast<float>(i)));
  c.len.assign(joints - 1, bone);
  c.total = bone * static_cast<float>(joints - 1);
  return c;
}

FabrikJob MakeJob(Chain& c, glm::vec3 target) {
  FabrikJob job;
  job.positions = c.p;
  job.lengths = c.len;
  job.target = target;
  return job;
}

TEST(Fabrik, ReachableTargetIsReachedWithinTolerance) {
  Chain c = Straight(4, 1.0f);
  FabrikJob job = MakeJob(c, {1.0f, 1.5f, 0.5f});
  job.tolerance = 1e-4f;
  job.max_iterations = 50;
  ASSERT_TRUE(job.Run());
  EXPECT_TRUE(job.reachable);
  EXPECT_LE(glm::length(c.p.back() - job.target), 1e-4f);
  EXPECT_EQ(c.p.front(), glm::vec3(0.0f));
  EXPECT_LE(MaxLengthError(c.p, c.len), kLengthRelTol);
}

TEST(Fabrik, UnreachableTargetLaysChainStraightInOnePass) {
  Chain c = Straight(5, 0.5f, {0, 1, 0});
  const glm::vec3 target(3.0f, 4.0f, 0.0f);  // 5 away, chain is 2 long
  FabrikJob job = MakeJob(c, target);
  ASSERT_TRUE(job.Run());
  EXPECT_FALSE(job.reachable);
  EXPECT_EQ(job.iterations, 1);
  const glm::vec3 dir = glm::normalize(target);
  for (size_t i = 0; i < c.p.size(); ++i) {
    EXPECT_LE(glm::length(c.p[i] - dir * (0.5f * static_cast<float>(i))), 1e-6f);
  }
}

TEST(Fabrik, ZeroLengthBoneKeepsJointsTogether) {
  Chain c;
  c.p = {{0, 0, 0}, {0, 1, 0}, {0, 1, 0}, {0, 2, 0}};
  c.len = {1.0f, 0.0f, 1.0f};
  FabrikJob job = MakeJob(c, {1.0f, 1.0f, 0.0f});
  job.max_iterations = 50;
  ASSERT_TRUE(job.Run());
  EXPECT_LE(glm::length(c.p[2] - c.p[1]), 1e-6f);
  EXPECT_LE(glm::length(c.p.back() - job.target), job.tolerance);
  for (const glm::vec3& p : c.p)
    EXPECT_TRUE(std::isfinite(p.x + p.y + p.z));
}

TEST(Fabrik, TargetAtTheRootFoldsTheChain) {
  Chain c = Straight(3, 1.0f);
  FabrikJob job = MakeJob(c, {0, 0, 0});
  job.max_iterations = 10;
  ASSERT_TRUE(job.Run());
  EXPECT_TRUE(job.reachable);  // two equal bones fold onto the root
  EXPECT_LE(glm::length(c.p.back()), 1e-3f);
  EXPECT_LE(MaxLengthError(c.p, c.len), kLengthRelTol);
  for (const glm::vec3& p : c.p)
    EXPECT_TRUE(std::isfinite(p.x + p.y + p.z));
}

TEST(Fabrik, TargetCollinearWithThePoleIgnoresThePole) {
  Chain c = Straight(3, 1.0f, {0, 1, 0});
  c.p[1] = {0.3f, 0.95f, 0.0f};
  FabrikJob job = MakeJob(c, {0.0f, 1.5f, 0.0f});
  job.use_pole = true;
  job.pole = {0.0f, 3.0f, 0.0f};  // on the root->target line
  job.max_iterations = 50;
  ASSERT_TRUE(job.Run());
  EXPECT_LE(glm::length(c.p.back() - job.target), job.tolerance);
  EXPECT_LE(MaxLengthError(c.p, c.len), kLengthRelTol);
  EXPECT_GT(c.p[1].x, 0.0f);  // keeps its own bend
}

TEST(Fabrik, PoleChoosesTheBendSide) {
  for (float side : {1.0f, -1.0f}) {
    Chain c = Straight(3, 1.0f, {0, -1, 0});  // straight leg hanging down
    FabrikJob job = MakeJob(c, {0.0f, -1.5f, 0.0f});
    job.use_pole = true;
    job.pole = {0.0f, -1.0f, side};
    ASSERT_TRUE(job.Run());
    EXPECT_GT(c.p[1].z * side, 0.4f);
    EXPECT_NEAR(c.p[1].x, 0.0f, 1e-5f);
  }
}

TEST(Fabrik, BendSignsMirrorInnerJoints) {
  // A digitigrade leg: knee toward the pole, hock away from it.
  Chain c;
  c.p = {{0, 0, 0}, {0, -0.4f, 0.1f}, {0, -0.7f, -0.1f}, {0, -0.9f, 0}};
  c.len = {glm::length(c.p[1] - c.p[0]), glm::length(c.p[2] - c.p[1]),
           glm::length(c.p[3] - c.p[2])};
  const int8_t signs[2] = {1, -1};
  FabrikJob job = MakeJob(c, {0.0f, -0.8f, 0.1f});
  job.use_pole = true;
  job.pole = {0.0f, -0.4f, 1.0f};
  job.bend_signs = signs;
  job.tolerance = 1e-4f;
  job.max_iterations = 30;
  ASSERT_TRUE(job.Run());
  EXPECT_LE(job.error, 1e-4f);
  const glm::vec3 axis = glm::normalize(job.target);
  auto side = [&](glm::vec3 p) { return (p - axis * glm::dot(p, axis)).z; };
  EXPECT_GT(side(c.p[1]), 0.0f);
  EXPECT_LT(side(c.p[2]), 0.0f);
}

TEST(Fabrik, NonFiniteInputIsRejectedAndChainUnchanged) {
  for (float bad : {NAN, INFINITY, -INFINITY}) {
    Chain c = Straight(3, 1.0f);
    const std::vector<glm::vec3> before = c.p;
    FabrikJob job = MakeJob(c, {bad, 0.0f, 0.0f});
    EXPECT_FALSE(job.Validate());
    EXPECT_FALSE(job.Run());
    EXPECT_EQ(c.p, before);
    job.target = {1, 1, 0};
    job.use_pole = true;
    job.pole = {0, bad, 0};
    EXPECT_FALSE(job.Run());
    EXPECT_EQ(c.p, before);
  }
}

TEST(Fabrik, ValidateListsEachFailure) {
  Chain c = Straight(3, 1.0f);
  FabrikJob ok = MakeJob(c, {1, 1, 0});
  EXPECT_TRUE(ok.Validate());
  FabrikJob j = ok;
  j.positions = std::span<glm::vec3>(c.p.data(), 1);
  j.lengths = {};
  EXPECT_FALSE(j.Validate());  // fewer than two joints
  j = ok;
  j.lengths = std::span<const float>(c.len.data(), 1);
  EXPECT_FALSE(j.Validate());  // length count
  std::vector<float> neg = {1.0f, -1.0f};
  j = ok;
  j.lengths = neg;
  EXPECT_FALSE(j.Validate());  // negative length
  j = ok;
  j.tolerance = -1.0f;
  EXPECT_FALSE(j.Validate());
  j = ok;
  j.max_iterations = 0;
  EXPECT_FALSE(j.Validate());
  j = ok;
  j.max_iterations = FabrikJob::kIterationCap + 1;
  EXPECT_FALSE(j.Validate());
  const int8_t bad_signs[1] = {2};
  j = ok;
  j.bend_signs = bad_signs;
  EXPECT_FALSE(j.Validate());
  c.p[1].y = NAN;
  EXPECT_FALSE(ok.Validate());  // non-finite position
}

TEST(Fabrik, AlreadyWithinToleranceRunsNoPass) {
  Chain c = Straight(3, 1.0f);
  FabrikJob job = MakeJob(c, {1.9995f, 0.0f, 0.0f});
  job.tolerance = 1e-3f;
  ASSERT_TRUE(job.Run());
  EXPECT_EQ(job.iterations, 0);
}

// The passes are written for latency (carried offsets, a split Newton step, no backward root
// update); this is the paper's loop written plainly, to check they still compute it.
void ReferenceFabrik(std::vector<glm::vec3>& p, const std::vector<float>& len, glm::vec3 target,
                     int passes) {
  const glm::vec3 root = p[0];
  const size_t n = p.size();
  for (int it = 0; it < passes; ++it) {
    p[n - 1] = target;
    for (size_t i = n - 1; i-- > 0;)
      p[i] = p[i + 1] + glm::normalize(p[i] - p[i + 1]) * len[i];
    p[0] = root;
    for (size_t i = 0; i + 1 < n; ++i)
      p[i + 1] = p[i] + glm::normalize(p[i + 1] - p[i]) * len[i];
  }
}

TEST(Fabrik, PassesMatchThePlainAlgorithm) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_real_distribution<float> len_dist(0.2f, 1.0f);
  for (int trial = 0; trial < 1000; ++trial) {
    const int n = 2 + trial % 11;
    Chain c;
    c.p.push_back({unit(rng), unit(rng), unit(rng)});
    for (int i = 0; i + 1 < n; ++i) {
      c.len.push_back(len_dist(rng));
      c.total += c.len.back();
      c.p.push_back(c.p.back() +
                    glm::normalize(glm::vec3(unit(rng), unit(rng), 0.5f)) * c.len.back());
    }
    const glm::vec3 target =
        c.p[0] + glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)) + 1e-3f) *
                     (c.total * (0.3f + 0.5f * (unit(rng) * 0.5f + 0.5f)));
    std::vector<glm::vec3> ref = c.p;
    FabrikJob job = MakeJob(c, target);
    job.tolerance = 0.0f;  // every pass, unless one lands exactly (a two-joint chain can)
    job.max_iterations = 5;
    ASSERT_TRUE(job.Run());
    ReferenceFabrik(ref, c.len, target, job.iterations);
    for (int i = 0; i < n; ++i)
      ASSERT_LE(glm::length(c.p[i] - ref[i]), 1e-4f * c.total) << "trial " << trial;
    EXPECT_NEAR(job.error, glm::length(ref.back() - target), 1e-4f * c.total);
  }
}

// 100,000 random chains (2..12 joints, random shapes, lengths 0.05..1 and some zero) with random
// targets inside and beyond reach and random poles.
TEST(Fabrik, RandomChainProperties) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_real_distribution<float> len_dist(0.05f, 1.0f);
  std::uniform_int_distribution<int> joints_dist(2, 12);
  auto random_dir = [&] {
    glm::vec3 v;
    do
      v = {unit(rng), unit(rng), unit(rng)};
    while (glm::dot(v, v) < 1e-2f || glm::dot(v, v) > 1.0f);
    return glm::normalize(v);
  };
  int reachable_cases = 0, reached = 0, unreachable_cases = 0, pole_cases = 0;
  std::vector<glm::vec3> p;
  std::vector<float> len;
  for (int trial = 0; trial < 100000; ++trial) {
    const int n = joints_dist(rng);
    p.assign(n, glm::vec3(0.0f));
    len.resize(n - 1);
    float total = 0.0f, longest = 0.0f;
    p[0] = glm::vec3(unit(rng), unit(rng), unit(rng));
    for (int i = 0; i + 1 < n; ++i) {
      len[i] = (trial % 97 == 0 && i == 0 && n >= 3) ? 0.0f : len_dist(rng);
      total += len[i];
      longest = std::max(longest, len[i]);
      p[i + 1] = p[i] + random_dir() * len[i];
    }
    const float inner = std::max(0.0f, 2.0f * longest - total);
    // Mostly reachable, well inside the annulus; one in four beyond reach.
    const bool want_reachable = trial % 4 != 0;
    const float dist = want_reachable
                           ? inner + (total - inner) * (0.1f + 0.8f * (unit(rng) * 0.5f + 0.5f))
                           : total * (1.01f + (unit(rng) * 0.5f + 0.5f));
    const glm::vec3 target = p[0] + random_dir() * dist;
    FabrikJob job;
    job.positions = p;
    job.lengths = len;
    job.target = target;
    job.tolerance = 1e-3f * total;
    job.max_iterations = want_reachable ? 200 : 10;
    const bool with_pole = n >= 3 && trial % 2 == 0;
    if (with_pole) {
      job.use_pole = true;
      job.pole = p[0] + random_dir() * total;
    }
    const glm::vec3 root = p[0];
    ASSERT_TRUE(job.Run());
    ASSERT_LE(job.iterations, job.max_iterations);
    ASSERT_LE(MaxLengthError(p, len), kLengthRelTol) << "trial " << trial;
    ASSERT_EQ(p[0], root);
    if (want_reachable) {
      ++reachable_cases;
      ASSERT_TRUE(job.reachable);
      if (job.error <= job.tolerance) ++reached;
    } else {
      ++unreachable_cases;
      ASSERT_FALSE(job.reachable);
      ASSERT_EQ(job.iterations, 1);
      const glm::vec3 dir = glm::normalize(target - p[0]);
      for (int i = 1; i < n; ++i) {
        const glm::vec3 d = p[i] - p[0];
        ASSERT_LE(glm::length(d - dir * glm::dot(d, dir)), 1e-4f * total) << "trial " << trial;
      }
    }
    if (with_pole && want_reachable) {
      // The chain lies in the root/target/pole plane and bends toward the pole: its inner
      // joints' offsets from the root->target axis add up on the pole's side.
      const glm::vec3 axis = glm::normalize(target - p[0]);
      const glm::vec3 pr = job.pole - p[0];
      const glm::vec3 pole_perp = pr - axis * glm::dot(pr, axis);
      if (glm::length(pole_perp) < 1e-3f * total) continue;
      const glm::vec3 normal = glm::normalize(glm::cross(axis, pole_perp));
      float bend = 0.0f, spread = 0.0f;
      for (int i = 1; i + 1 < n; ++i) {
        const glm::vec3 d = p[i] - p[0];
        ASSERT_LE(std::abs(glm::dot(d, normal)), 1e-3f * total) << "trial " << trial;
        const glm::vec3 perp = d - axis * glm::dot(d, axis);
        bend += glm::dot(perp, glm::normalize(pole_perp));
        spread += glm::length(perp);
      }
      if (spread > 1e-2f * total) {
        ++pole_cases;
        ASSERT_GT(bend, -1e-3f * total) << "trial " << trial;
      }
    }
  }
  // FABRIK converges for reachable targets; a handful of near-singular random shapes may need
  // more than 200 passes.
  EXPECT_GE(reached, reachable_cases * 999 / 1000) << reached << " of " << reachable_cases;
  EXPECT_GT(unreachable_cases, 20000);
  EXPECT_GT(pole_cases, 20000);
}

}  // namespace
}  // namespace howl
