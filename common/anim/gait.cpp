#include "common/anim/gait.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "common/core/finite.hpp"
#include "common/world/collision.hpp"

namespace howl {
namespace {

// Ground height under (x, z), searched from root.y + ray_up down to root.y - ray_down.
bool GroundAt(const GaitJob& job, float x, float z, float* height) {
  const GaitProfile& g = *job.profile;
  if (!job.world) {
    *height = job.root.y;
    return true;
  }
  RayHit hit;
  const glm::vec3 origin(x, job.root.y + g.ray_up, z);
  if (!job.world->Raycast(origin, glm::vec3(0, -1, 0), g.ray_up + g.ray_down, &hit)) return false;
  *height = hit.point.y;
  return true;
}

// Slerp of two offsets from a common centre: direction by angle, length linearly (as Unity's
// Vector3.Slerp, which the original path used).
glm::vec3 SlerpOffset(const glm::vec3& a, const glm::vec3& b, float t) {
  const float la = glm::length(a), lb = glm::length(b);
  if (la < 1e-6f || lb < 1e-6f) return a + (b - a) * t;
  const glm::vec3 ua = a / la, ub = b / lb;
  const float cos_angle = std::clamp(glm::dot(ua, ub), -1.0f, 1.0f);
  const float angle = std::acos(cos_angle);
  if (angle < 1e-4f) return a + (b - a) * t;
  const float s = std::sin(angle);
  const glm::vec3 dir = ua * (std::sin((1.0f - t) * angle) / s) + ub * (std::sin(t * angle) / s);
  return dir * (la + (lb - la) * t);
}

// Point on the swing path at t in [0, 1]: lift from `from` to the apex, then descend to `to`.
glm::vec3 SwingPoint(const glm::vec3& from, const glm::vec3& to, float height, float t) {
  glm::vec3 centre = (from + to) * 0.5f;
  centre.y = std::min(from.y, to.y);
  const glm::vec3 apex(centre.x, std::max(from.y, to.y) + height, centre.z);
  if (t < 0.5f) return centre + SlerpOffset(from - centre, apex - centre, t * 2.0f);
  return centre + SlerpOffset(apex - centre, to - centre, (t - 0.5f) * 2.0f);
}

}  // namespace

glm::vec3 RotateYaw(float yaw, const glm::vec3& v) {
  const float c = std::cos(yaw), s = std::sin(yaw);
  // Yaw 0 faces +Z, +pi/2 faces +X: rotation about +Y.
  return glm::vec3(c * v.x + s * v.z, v.y, -s * v.x + c * v.z);
}

bool GaitJob::Validate() const {
  if (!profile || !body_offset || !initialized) return false;
  if (legs.empty() || feet.size() != legs.size()) return false;
  for (const GaitLeg& leg : legs) {
    if (leg.phase_group < 0 || leg.phase_group >= kMaxPhaseGroups || !(leg.length > 0.0f)) {
      return false;
    }
  }
  if (!Finite(root) || !Finite(velocity) || !std::isfinite(yaw) || !std::isfinite(dt)) {
    return false;
  }
  return dt >= 0.0f;
}

bool GaitJob::Run() {
  if (!Validate()) return false;
  const GaitProfile& g = *profile;
  const size_t n = legs.size();
  const glm::vec3 flat_velocity(velocity.x, 0.0f, velocity.z);
  const float speed = glm::length(flat_velocity);
  const float speed_fraction = std::clamp(speed / g.run_speed, 0.0f, 1.0f);
  const float swing_time =
      g.swing_time_slow + (g.swing_time_fast - g.swing_time_slow) * speed_fraction;

  auto home_world = [&](size_t i) {
    const glm::vec3 h = legs[i].home;
    return root + RotateYaw(yaw, glm::vec3(h.x, 0.0f, h.z));
  };
  // Where a swing starting now should end: where home will be at landing, half a stance ahead.
  auto predict = [&](size_t i) {
    glm::vec3 p = home_world(i) + flat_velocity * (swing_time * 1.5f);
    float ground;
    if (!GroundAt(*this, p.x, p.z, &ground)) ground = root.y;
    p.y = ground + legs[i].home.y;
    return p;
  };
  auto land = [&](FootState& f, const glm::vec3& at) {
    f.phase = FootPhase::kPlanted;
    f.position = at;
    f.stance_time = 0.0f;
  };

  if (!*initialized) {
    for (size_t i = 0; i < n; ++i) {
      FootState& f = feet[i];
      f = FootState{};
      const glm::vec3 h = home_world(i);
      float ground;
      if (!GroundAt(*this, h.x, h.z, &ground)) ground = root.y;
      f.position = glm::vec3(h.x, ground + legs[i].home.y, h.z);
    }
    *body_offset = 0.0f;
    *initialized = true;
  }

  // Advance feet in the air.
  for (size_t i = 0; i < n; ++i) {
    FootState& f = feet[i];
    const float foot_height = legs[i].home.y;
    if (f.phase == FootPhase::kPlanted) {
      f.stance_time += dt;
      continue;
    }
    if (f.phase == FootPhase::kSwing) {
      if (f.moving_step && speed < g.stop_speed) {
        // Stopped mid-step: the foot falls straight down from where it is.
        f.phase = FootPhase::kReaching;
      } else {
        f.swing_t = std::min(1.0f, f.swing_t + dt / swing_time);
        // During the lift the end follows the body; the descent commits to it.
        if (f.swing_t < 0.5f) f.swing_to = predict(i);
        f.position = SwingPoint(f.swing_from, f.swing_to, g.step_height, f.swing_t);
        if (f.swing_t >= 0.5f) {
          float ground;
          if (GroundAt(*this, f.position.x, f.position.z, &ground) &&
              f.position.y <= ground + foot_height) {
            land(f, glm::vec3(f.position.x, ground + foot_height, f.position.z));
            continue;
          }
          if (f.swing_t >= 1.0f) f.phase = FootPhase::kReaching;
        }
        continue;
      }
    }
    // Reaching: move down until the ground is touched.
    f.position.y -= g.fall_speed * dt;
    f.position.y = std::max(f.position.y, root.y - g.ray_down + foot_height);
    float ground;
    if (GroundAt(*this, f.position.x, f.position.z, &ground) &&
        f.position.y <= ground + foot_height) {
      land(f, glm::vec3(f.position.x, ground + foot_height, f.position.z));
    }
  }

  // Start the next step: the planted group that is furthest off, once no other group is in the
  // air. Error is measured from the ideal landing spot, so it grows with speed and turning.
  bool in_air[kMaxPhaseGroups] = {};
  for (size_t i = 0; i < n; ++i) {
    if (feet[i].phase != FootPhase::kPlanted) in_air[legs[i].phase_group] = true;
  }
  int airborne_groups = 0;
  for (bool a : in_air)
    airborne_groups += a ? 1 : 0;
  if (airborne_groups == 0) {
    const float threshold = std::max(g.idle_threshold * (speed < g.stop_speed ? 1.0f : 0.5f),
                                     0.5f * speed * swing_time);
    float group_error[kMaxPhaseGroups] = {};
    for (size_t i = 0; i < n; ++i) {
      const glm::vec3 ideal = home_world(i) + flat_velocity * (swing_time * 0.5f);
      const glm::vec3 d = feet[i].position - ideal;
      const float e = std::sqrt(d.x * d.x + d.z * d.z);
      group_error[legs[i].phase_group] = std::max(group_error[legs[i].phase_group], e);
    }
    int best = -1;
    for (int grp = 0; grp < kMaxPhaseGroups; ++grp) {
      if (group_error[grp] > threshold && (best < 0 || group_error[grp] > group_error[best])) {
        best = grp;
      }
    }
    if (best >= 0) {
      for (size_t i = 0; i < n; ++i) {
        if (legs[i].phase_group != best) continue;
        FootState& f = feet[i];
        f.phase = FootPhase::kSwing;
        f.moving_step = speed >= g.stop_speed;
        f.swing_t = 0.0f;
        f.swing_from = f.position;
        f.swing_to = predict(i);
      }
    }
  }

  // Body height: ease toward the mean planted ground, then sink at once as far as needed to
  // keep every foot on the ground within reach.
  float ground_sum = 0.0f;
  int planted = 0;
  for (size_t i = 0; i < n; ++i) {
    if (feet[i].phase != FootPhase::kPlanted) continue;
    ground_sum += feet[i].position.y - legs[i].home.y;
    ++planted;
  }
  if (planted > 0) {
    const float target =
        std::clamp(ground_sum / static_cast<float>(planted) - root.y, -g.max_drop, g.max_lift);
    *body_offset += (target - *body_offset) * (1.0f - std::exp(-g.body_rate * dt));
  }
  float sink = 0.0f;
  for (size_t i = 0; i < n; ++i) {
    if (feet[i].phase == FootPhase::kSwing) continue;
    const glm::vec3 hip = root + glm::vec3(0.0f, *body_offset, 0.0f) + RotateYaw(yaw, legs[i].hip);
    const glm::vec3 d = feet[i].position - hip;
    const float reach = g.reach * legs[i].length;
    const float horizontal2 = d.x * d.x + d.z * d.z;
    if (glm::dot(d, d) <= reach * reach) continue;
    const float below = -d.y;  // how far the foot is under the hip
    const float needed =
        horizontal2 < reach * reach ? below - std::sqrt(reach * reach - horizontal2) : below;
    sink = std::max(sink, needed);
  }
  *body_offset = std::max(*body_offset - sink, -g.max_drop);

  // A foot the sunk body still cannot reach (the body fell off a ledge, or was moved far) lets
  // go: it hangs at the end of its reach and falls to whatever ground is below.
  for (size_t i = 0; i < n; ++i) {
    FootState& f = feet[i];
    if (f.phase == FootPhase::kSwing) continue;
    const glm::vec3 hip = root + glm::vec3(0.0f, *body_offset, 0.0f) + RotateYaw(yaw, legs[i].hip);
    const glm::vec3 d = f.position - hip;
    const float reach = g.reach * legs[i].length;
    const float dist = glm::length(d);
    if (dist <= reach * 1.001f) continue;
    f.position = hip + d * (reach / dist);
    f.phase = FootPhase::kReaching;
  }
  return true;
}

}  // namespace howl
