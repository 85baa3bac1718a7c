#include "common/anim/tail_spring.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "common/core/finite.hpp"

namespace howl {

bool TailSpringJob::Validate() const {
  if (!profile || !state) return false;
  if (!Finite(anchor)) return false;
  return std::isfinite(dt) && dt >= 0.0f;
}

bool TailSpringJob::Run() {
  if (!Validate()) return false;
  TailSpringState& s = *state;
  const TailProfile& p = *profile;
  if (!s.initialized) {
    s = TailSpringState{};
    s.tip = s.previous = s.anchor = anchor;
    s.initialized = true;
  }
  const float h = p.substep;
  const float frame = std::min(dt, kMaxDt);
  const glm::vec3 anchor_from = s.anchor;
  const float total = s.accumulator + frame;
  const int steps = static_cast<int>(std::floor(total / h));
  // Sub-step k ends at time (k + 1) * h - accumulator into this frame; the anchor is
  // interpolated along the frame so a fast body does not yank the spring at frame edges.
  for (int k = 0; k < steps; ++k) {
    const float t_end = (static_cast<float>(k + 1) * h - s.accumulator);
    const float u = frame > 0.0f ? std::clamp(t_end / frame, 0.0f, 1.0f) : 1.0f;
    const glm::vec3 a = anchor_from + (anchor - anchor_from) * u;
    const glm::vec3 accel =
        -p.stiffness * (s.tip - a) - p.damping * s.velocity + glm::vec3(0.0f, -p.gravity, 0.0f);
    s.previous = s.tip;
    // Semi-implicit Euler: stable while h * c < 2 and h^2 * k + 2 * h * c < 4 (tail_spring.hpp).
    s.velocity += accel * h;
    s.tip += s.velocity * h;
    const glm::vec3 stretch = s.tip - a;
    const float len = glm::length(stretch);
    if (len > p.max_stretch && len > 0.0f) {
      const glm::vec3 dir = stretch / len;
      s.tip = a + dir * p.max_stretch;
      const float outward = glm::dot(s.velocity, dir);
      if (outward > 0.0f) s.velocity -= dir * outward;
    }
  }
  s.accumulator = total - static_cast<float>(steps) * h;
  s.anchor = anchor;
  // Between the last two sub-steps, by the time carried over: continuous across frames.
  tip = s.previous + (s.tip - s.previous) * std::clamp(s.accumulator / h, 0.0f, 1.0f);
  return true;
}

}  // namespace howl
