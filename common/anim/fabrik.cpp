#include "common/anim/fabrik.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#endif

namespace howl {
namespace {

bool Finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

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
  for (int it = 1; it <= max_iterations; ++it) {
    p[n - 1] = target;
    for (size_t i = n - 1; i-- > 0;) {
      p[i] = p[i + 1] + DirectionOr(p[i] - p[i + 1], back_fallback) * len[i];
    }
    p[0] = root;
    for (size_t i = 0; i + 1 < n; ++i) {
      p[i + 1] = p[i] + DirectionOr(p[i + 1] - p[i], toward) * len[i];
    }
    iterations = it;
    error = glm::length(p[n - 1] - target);
    if (error <= tolerance) break;
  }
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
