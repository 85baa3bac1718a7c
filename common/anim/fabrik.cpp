#include "common/anim/fabrik.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <glm/geometric.hpp>

#include "common/core/finite.hpp"

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#endif

namespace howl {
namespace {

// 1 / sqrt(x) to about 1e-7 relative: the hardware estimate refined by one Newton step,
// about half the latency of sqrt + divide on the passes' dependency chain.
inline float InverseSqrt(float x) {
#if defined(__SSE__) || defined(__x86_64__)
  const float y = _mm_cvtss_f32(_mm_rsqrt_ss(_mm_set_ss(x)));
  return y * (1.5f - 0.5f * x * y * y);
#else
  return 1.0f / std::sqrt(x);
#endif
}

// Unit vector along v, or `fallback` (unit) when v is too short to have a direction: a zero
// length bone or two joints on top of each other.
inline glm::vec3 DirectionOr(const glm::vec3& v, const glm::vec3& fallback) {
  const float len2 = glm::dot(v, v);
  if (len2 < 1e-24f) return fallback;
  return v * InverseSqrt(len2);
}

// d scaled to `length`, or `fallback` (unit) times `length` when d is too short to have a
// direction. This is the passes' whole dependency chain, one call per bone, so it is written for
// latency: one estimate, and the Newton step s = L y (1.5 - 0.5 l2 y^2) split into
// 1.5 L y - (0.5 L l2 y) y^2, whose two halves start from the estimate side by side. Scalar
// components, because a horizontal SIMD sum costs more than the three products it saves.
inline glm::vec3 ScaledTo(const glm::vec3& d, float length, const glm::vec3& fallback) {
  const float l2 = (d.x * d.x + d.y * d.y) + d.z * d.z;
  if (l2 < 1e-24f) [[unlikely]]
    return fallback * length;
#if defined(__SSE__) || defined(__x86_64__)
  float y = l2;
#if defined(__GNUC__)
  // In place on the scalar's own register: _mm_set_ss would zero the upper lanes through a
  // general register and _mm_set1_ps adds a shuffle, each on the chain; the upper lanes written
  // here come from the chain's own last add, so the merge adds no dependency.
  asm("rsqrtss %0, %0" : "+x"(y));
#else
  y = _mm_cvtss_f32(_mm_rsqrt_ps(_mm_set1_ps(l2)));
#endif
  const float half_l2_length = 0.5f * length * l2;  // off the chain: overlaps the estimate
  const float s = (1.5f * length) * y - (half_l2_length * y) * (y * y);
#else
  const float s = length / std::sqrt(l2);
#endif
  return d * s;
}

// One FABRIK pass: joints p[first], p[first + step], ... (`count` >= 1 of them) each pulled onto
// the sphere of its bone's length about the joint before it in pass order, `anchor` for the
// first. lengths[j + length_offset] is joint j's bone. `first_joint` is p[first] as the caller
// holds it in registers (the other pass has just stored it; reloading it would put a
// store-to-load forward on the chain); returns the last joint, likewise. The previous joint is
// carried as base + delta, so the next bone's vector (p[j] - base) - delta needs one subtraction
// after delta, not two: the add that forms the stored joint runs beside the chain.
inline glm::vec3 Pass(glm::vec3* p, const float* lengths, ptrdiff_t first, ptrdiff_t step,
                      ptrdiff_t length_offset, ptrdiff_t count, const glm::vec3& anchor,
                      const glm::vec3& first_joint, const glm::vec3& fallback) {
  glm::vec3 base = anchor;
  glm::vec3 delta = ScaledTo(first_joint - anchor, lengths[first + length_offset], fallback);
  p[first] = base + delta;
  for (ptrdiff_t k = 1, j = first + step; k < count; ++k, j += step) {
    const glm::vec3 d = (p[j] - base) - delta;
    base += delta;
    delta = ScaledTo(d, lengths[j + length_offset], fallback);
    p[j] = base + delta;
  }
  return base + delta;
}

}  // namespace

bool FabrikJob::Validate() const {
  if (positions.size() < 2) return false;
  if (lengths.size() != positions.size() - 1) return false;
  for (float l : lengths) {
    if (!std::isfinite(l) || l < 0.0f) return false;
  }
  for (const glm::vec3& p : positions) {
    if (!Finite(p)) return false;
  }
  if (!Finite(target)) return false;
  if (use_pole && !Finite(pole)) return false;
  if (!std::isfinite(tolerance) || tolerance < 0.0f) return false;
  if (max_iterations < 1 || max_iterations > kIterationCap) return false;
  if (!bend_signs.empty()) {
    if (bend_signs.size() != positions.size() - 2) return false;
    for (int8_t s : bend_signs) {
      if (s != 1 && s != -1) return false;
    }
  }
  return true;
}

bool FabrikJob::Run() {
  if (!Validate()) return false;
  glm::vec3* p = positions.data();
  const float* len = lengths.data();
  const size_t n = positions.size();
  const glm::vec3 root = p[0];

  float total = 0.0f;
  float longest = 0.0f;
  for (size_t i = 0; i + 1 < n; ++i) {
    total += len[i];
    longest = std::max(longest, len[i]);
  }
  const glm::vec3 to_target = target - root;
  const float dist = glm::length(to_target);
  const glm::vec3 toward = DirectionOr(to_target, glm::vec3(0.0f, 1.0f, 0.0f));

  // Out of reach: one pass lays the chain straight toward the target.
  if (dist >= total) {
    for (size_t i = 0; i + 1 < n; ++i)
      p[i + 1] = p[i] + toward * len[i];
    iterations = 1;
    error = glm::length(p[n - 1] - target);
    reachable = error <= tolerance;
    return true;
  }
  // Closer than the folded chain can get (one bone longer than all others together).
  reachable = dist + tolerance >= 2.0f * longest - total;

  bool moved = false;
  glm::vec3 side(0.0f);
  if (use_pole && n >= 3 && dist > 1e-6f * total) {
    // Lay every inner joint into the half plane through the root->target axis that holds the
    // pole (or its mirror, per bend sign), keeping its distance from the axis. FABRIK's passes
    // then never leave that plane, so the solve bends toward the pole.
    const glm::vec3 pole_rel = pole - root;
    const glm::vec3 pole_perp = pole_rel - toward * glm::dot(pole_rel, toward);
    const float pole_perp_len = glm::length(pole_perp);
    if (pole_perp_len > 1e-6f * std::max(total, glm::length(pole_rel))) {
      side = pole_perp / pole_perp_len;
      bool placed = false;
      if (n == 3 && dist <= total && dist >= std::abs(len[0] - len[1]) && dist > 0.0f) {
        // One inner joint: start from the triangle's own bend in the pole plane (law of
        // cosines), so the passes only confirm it.
        const float along = (dist * dist + len[0] * len[0] - len[1] * len[1]) / (2.0f * dist);
        const float height = std::sqrt(std::max(len[0] * len[0] - along * along, 0.0f));
        const float sign = bend_signs.empty() ? 1.0f : static_cast<float>(bend_signs[0]);
        p[1] = root + toward * along + side * (sign * height);
        p[2] = target;
        placed = true;
      }
      for (size_t i = 1; i + 1 < n && !placed; ++i) {
        const glm::vec3 v = p[i] - root;
        const float along = glm::dot(v, toward);
        // FABRIK crawls when it starts from a joint near the axis (a nearly straight chain),
        // so every inner joint starts at least a third of its shorter bone off the axis.
        const float radius =
            std::max(glm::length(v - toward * along),
                     0.33f * std::max(std::min(len[i - 1], len[i]), 1e-3f * total));
        const float sign = bend_signs.empty() ? 1.0f : static_cast<float>(bend_signs[i - 1]);
        p[i] = root + toward * along + side * (sign * radius);
      }
      moved = true;
    }
  }

  error = glm::length(p[n - 1] - target);
  iterations = 0;
  if (!moved && error <= tolerance) return true;

  const glm::vec3 back_fallback = -toward;
  const float tolerance2 = tolerance * tolerance;
  const ptrdiff_t bones = static_cast<ptrdiff_t>(n) - 1;
  float error2 = 0.0f;
  for (int it = 1; it <= max_iterations; ++it) {
    // Backward from the target over joints n-2..1: the backward pass's root position would be
    // overwritten by the root at once, so it is not computed.
    p[n - 1] = target;
    const glm::vec3 second =
        bones > 1 ? Pass(p, len, bones - 1, -1, 0, bones - 1, target, p[bones - 1], back_fallback)
                  : p[1];
    // Forward from the root over joints 1..n-1; joint j hangs on bone j-1.
    const glm::vec3 end = Pass(p, len, 1, 1, -1, bones, root, second, toward);
    iterations = it;
    const glm::vec3 miss = end - target;
    error2 = glm::dot(miss, miss);
    if (error2 <= tolerance2) break;
  }
  error = std::sqrt(error2);
  if (moved) {
    // Long chains can fold through the axis during the passes. If the chain as a whole bends
    // away from the pole, turn it half a turn about the root->end axis: lengths, root and end
    // stay exactly where they are.
    const glm::vec3 axis = DirectionOr(p[n - 1] - root, toward);
    float bend = 0.0f;
    for (size_t i = 1; i + 1 < n; ++i) {
      const glm::vec3 v = p[i] - root;
      const float sign = bend_signs.empty() ? 1.0f : static_cast<float>(bend_signs[i - 1]);
      bend += sign * glm::dot(v - axis * glm::dot(v, axis), side);
    }
    if (bend < 0.0f) {
      for (size_t i = 1; i + 1 < n; ++i) {
        const glm::vec3 v = p[i] - root;
        const glm::vec3 along = axis * glm::dot(v, axis);
        p[i] = root + along - (v - along);
      }
    }
  }
  return true;
}

}  // namespace howl
