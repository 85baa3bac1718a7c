#include "common/anim/gait.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "common/core/finite.hpp"
#include "common/world/collision.hpp"

namespace howl {
namespace {

// Ground height and normal (unit, world, facing up) under (x, z), searched from root.y + ray_up
// down to root.y - ray_down.
bool GroundAt(const GaitJob& job, float x, float z, float* height, glm::vec3* normal = nullptr) {
  const GaitProfile& g = *job.profile;
  if (normal) *normal = glm::vec3(0.0f, 1.0f, 0.0f);
  if (!job.world) {
    *height = job.root.y;
    return true;
  }
  RayHit hit;
  const glm::vec3 origin(x, job.root.y + g.ray_up, z);
  if (!job.world->Raycast(origin, glm::vec3(0, -1, 0), g.ray_up + g.ray_down, &hit)) return false;
  *height = hit.point.y;
  if (normal) *normal = hit.normal.y > 0.0f ? hit.normal : -hit.normal;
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

// Point on the swing path at t in [0, 1]: lift from `from` to the apex (world height `apex_y`
// above the middle), then descend to `to`. The path stays in the vertical plane through both
// ends, its horizontal position moving from one to the other.
glm::vec3 SwingPoint(const glm::vec3& from, const glm::vec3& to, float apex_y, float t) {
  glm::vec3 centre = (from + to) * 0.5f;
  centre.y = std::min(from.y, to.y);
  const glm::vec3 apex(centre.x, apex_y, centre.z);
  if (t < 0.5f) return centre + SlerpOffset(from - centre, apex - centre, t * 2.0f);
  return centre + SlerpOffset(apex - centre, to - centre, (t - 0.5f) * 2.0f);
}

// Ground samples along a swing's line: at most this far apart (a tread's nose is found within
// this distance of its edge), and at most this many (longer strides sample more coarsely).
constexpr float kProfileSpacing = 0.04f;
constexpr int kMaxProfileSamples = 33;
constexpr int kPathChecks = 24;
// Metres the ground under a landing foot's toe may rise off the slope under the foot: less than
// the 10 mm a toe may sink into the level.
constexpr float kToeRise_m = 0.005f;

// How far ground at height `h` lies above the plane through ground height `here` with unit
// normal `n`, `d` (metres, horizontal) from the point there: a step, not the slope itself.
float RiseOffPlane(float here, const glm::vec3& n, const glm::vec3& d, float h) {
  const float along = n.y > 1e-3f ? -(n.x * d.x + n.z * d.z) / n.y : 0.0f;
  return h - (here + along);
}

// Apex height (world y) of a swing from `from` to `to` whose foot joint, `foot_height` above
// its sole, keeps the profile's swing_clearance above the ground under every point of the path,
// and so does its toe (`toe`: world offset from the foot joint, zero without one): the step
// height above the higher end or the highest ground between them, raised further where the arc
// near an end would still pass into a tread's nose. At most half of `leg_length` higher still.
float SwingApex(const GaitJob& job, const glm::vec3& from, const glm::vec3& to, float foot_height,
                float leg_length, const glm::vec3& toe) {
  const GaitProfile& g = *job.profile;
  const float base = std::max(from.y, to.y);
  const glm::vec3 line(to.x - from.x, 0.0f, to.z - from.z);
  const float run = glm::length(line);
  if (!job.world || run < 1e-4f) return base + g.step_height;
  const int samples =
      std::clamp(static_cast<int>(std::ceil(run / kProfileSpacing)) + 1, 2, kMaxProfileSamples);
  const bool has_toe = toe.x * toe.x + toe.z * toe.z > 1e-6f;
  if (std::abs(from.y - to.y) < 1e-3f) {
    // Ends at one height: when nothing along the line (nor along the toe's) rises 5 mm above the
    // sole, the ground is level for the path and one sweep each spares the samples.
    const float sole = from.y - foot_height;
    const glm::vec3 start(from.x, sole + 0.01f, from.z);
    const glm::vec3 toe_start = start + glm::vec3(toe.x, 0.0f, toe.z);
    SweepHit hit;
    const bool bump =
        job.world->SweepCapsule(Capsule{start, start, 0.005f}, line, &hit) ||
        (has_toe && job.world->SweepCapsule(Capsule{toe_start, toe_start, 0.005f}, line, &hit));
    if (!bump) return base + g.step_height;
  }
  // Per sample along the line, the higher of the ground under the foot and under its toe.
  float ground[kMaxProfileSamples];
  float highest = -1e30f, lowest = 1e30f;
  for (int k = 0; k < samples; ++k) {
    const float u = static_cast<float>(k) / static_cast<float>(samples - 1);
    const float x = from.x + line.x * u, z = from.z + line.z * u;
    float h, t;
    if (!GroundAt(job, x, z, &h)) h = -1e30f;
    if (has_toe && GroundAt(job, x + toe.x, z + toe.z, &t)) h = std::max(h, t);
    ground[k] = h;
    highest = std::max(highest, h);
    lowest = std::min(lowest, h);
  }
  const float need = foot_height + g.swing_clearance;
  float apex = std::max(base, highest + need) + g.step_height;
  // Level under the whole path: the arcs clear it.
  if (highest - lowest < 1e-4f) return apex;
  // An end that starts under the ground beside it (a foot stepping out from a ledge's side) is
  // not lifted without bound.
  const float highest_apex = apex + 0.5f * leg_length;
  // The arcs near the ends run low: check the path against the ground under it (the higher of
  // the two samples around each point, so a nose between samples counts) and lift the apex by
  // what it misses, a few times.
  for (int attempt = 0; attempt < 4; ++attempt) {
    float worst = 0.0f;
    for (int k = 1; k < kPathChecks; ++k) {
      const glm::vec3 p =
          SwingPoint(from, to, apex, static_cast<float>(k) / static_cast<float>(kPathChecks));
      const float u = std::clamp(
          glm::dot(glm::vec3(p.x - from.x, 0.0f, p.z - from.z), line) / (run * run), 0.0f, 1.0f);
      const float f = u * static_cast<float>(samples - 1);
      const int i0 = std::min(static_cast<int>(f), samples - 2);
      const float under = std::max(ground[i0], ground[i0 + 1]);
      // Within a sample of the ends the foot stands on its own ground.
      if ((i0 == 0 && ground[0] >= ground[1] - 1e-4f) ||
          (i0 == samples - 2 && ground[samples - 1] >= ground[samples - 2] - 1e-4f)) {
        continue;
      }
      worst = std::max(worst, under + need - p.y);
    }
    if (worst <= 0.0f) break;
    apex = std::min(apex + worst * 1.5f, highest_apex);
  }
  return apex;
}

// Rotation by `angle` (radians) about unit `axis`, as a matrix.
glm::mat3 AxisAngle(const glm::vec3& axis, float angle) {
  const float c = std::cos(angle), s = std::sin(angle), k = 1.0f - c;
  const float x = axis.x, y = axis.y, z = axis.z;
  return glm::mat3(glm::vec3(c + x * x * k, y * x * k + z * s, z * x * k - y * s),
                   glm::vec3(x * y * k - z * s, c + y * y * k, z * y * k + x * s),
                   glm::vec3(x * z * k + y * s, y * z * k - x * s, c + z * z * k));
}

}  // namespace

glm::vec3 RotateYaw(float yaw, const glm::vec3& v) {
  const float c = std::cos(yaw), s = std::sin(yaw);
  // Yaw 0 faces +Z, +pi/2 faces +X: rotation about +Y.
  return glm::vec3(c * v.x + s * v.z, v.y, -s * v.x + c * v.z);
}

glm::mat3 FootTilt(const glm::vec3& normal, float yaw, float max_tilt) {
  const glm::vec3 n = RotateYaw(-yaw, normal);
  const glm::vec3 axis = glm::cross(glm::vec3(0.0f, 1.0f, 0.0f), n);
  const float s = glm::length(axis);
  if (s < 1e-6f || !(n.y > 0.0f)) return glm::mat3(1.0f);
  const float angle = std::min(std::atan2(s, n.y), max_tilt);
  return AxisAngle(axis / s, angle);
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
  auto toe_world = [&](size_t i) { return RotateYaw(yaw, legs[i].toe); };
  auto hip_world = [&](size_t i) {
    return root + glm::vec3(0.0f, *body_offset, 0.0f) + RotateYaw(yaw, legs[i].hip);
  };
  // A spot the leg can reach: no part of the level on the line from the hip to the foot joint
  // there, so the foot neither lands beyond a wall the body runs against nor on a top beside
  // it that the leg would cut through (a ray from inside a solid finds its underside: a spot
  // inside one fails here too).
  auto can_stand = [&](size_t i, float x, float z, float ground) {
    if (!world) return true;
    const glm::vec3 hip = hip_world(i);
    const glm::vec3 d = glm::vec3(x, ground + legs[i].home.y, z) - hip;
    const float dist = glm::length(d);
    RayHit hit;
    return dist < 1e-4f || !world->Raycast(hip, d / dist, dist, &hit);
  };
  // Where the swing should end: where home will be at landing, half a stance ahead. Also sets
  // the foot's swing end normal. The spot keeps tread_margin from a step's edge along the step,
  // so neither the toe nor the shin meets a riser or a nose.
  auto predict = [&](size_t i) {
    const glm::vec3 home = home_world(i);
    // What is left of the swing, then half a stance: the lift re-aims every run, so the stride
    // shrinks as the swing goes on and the landing stays half a stance ahead of home.
    const float left = 1.0f - std::clamp(feet[i].swing_t, 0.0f, 1.0f);
    const glm::vec3 stride = flat_velocity * (swing_time * (left + 0.5f));
    glm::vec3 p = home + stride;
    float here = root.y;
    glm::vec3 n_here(0.0f, 1.0f, 0.0f);
    bool found = GroundAt(*this, p.x, p.z, &here, &n_here);
    if (world && !(found && can_stand(i, p.x, p.z, here))) {
      // A shorter stride, down to none, then a spot drawn in from home toward the hip (a leg
      // spread wider than the body, beside a wall): the first that the leg can stand on. Where
      // none can, the full stride stays (the body is leaving its ground: off a ledge, or
      // pushed).
      const glm::vec3 hip = hip_world(i);
      const glm::vec3 inward(hip.x - home.x, 0.0f, hip.z - home.z);
      for (const float s : {0.75f, 0.5f, 0.25f, 0.0f, -0.5f}) {
        const glm::vec3 q = s >= 0.0f ? home + stride * s : home - inward * s;
        float h;
        glm::vec3 nq;
        if (GroundAt(*this, q.x, q.z, &h, &nq) && can_stand(i, q.x, q.z, h)) {
          p = q;
          here = h;
          n_here = nq;
          found = true;
          break;
        }
      }
    }
    if (world && g.tread_margin > 0.0f && found) {
      glm::vec3 dir(p.x - feet[i].position.x, 0.0f, p.z - feet[i].position.z);
      const float run = glm::length(dir);
      bool moved = false;
      if (run > 1e-4f) {
        // A step (a change of height off the spot's own slope) or a crease (a change of slope,
        // as where a ramp meets a platform): a foot landing a little short of the spot would
        // turn to the other slope.
        auto edge_at = [&](const glm::vec3& d) {
          float h;
          glm::vec3 n;
          return GroundAt(*this, p.x + d.x, p.z + d.z, &h, &n) &&
                 (std::abs(RiseOffPlane(here, n_here, d, h)) > 0.02f ||
                  glm::dot(n, n_here) < 0.9962f);
        };
        dir *= g.tread_margin / run;
        const bool edge_behind = edge_at(-dir), edge_ahead = edge_at(dir);
        if (edge_behind != edge_ahead) {
          p += edge_behind ? dir : -dir;
          moved = true;
        }
      }
      // A toe over a step up (into its riser) or down, or over ground rising off the foot's
      // slope at all (a ramp beyond a crease, which the toe would cut into): the foot goes back
      // by the toe's reach and the margin, so the whole foot stands on the tread.
      const glm::vec3 toe = toe_world(i);
      const float toe_len = std::sqrt(toe.x * toe.x + toe.z * toe.z);
      if (toe_len > 1e-3f) {
        if (moved) found = GroundAt(*this, p.x, p.z, &here, &n_here);
        const glm::vec3 reach = glm::vec3(toe.x, 0.0f, toe.z) * (1.0f + g.tread_margin / toe_len);
        float at_toe;
        if (found && GroundAt(*this, p.x + reach.x, p.z + reach.z, &at_toe)) {
          const float rise = RiseOffPlane(here, n_here, reach, at_toe);
          if (rise > kToeRise_m || rise < -0.02f) {
            p -= reach;
            moved = true;
          }
        }
      }
      if (moved) found = GroundAt(*this, p.x, p.z, &here, &n_here);
    }
    feet[i].normal_to = found ? n_here : glm::vec3(0.0f, 1.0f, 0.0f);
    p.y = (found ? here : root.y) + legs[i].home.y;
    return p;
  };

  auto land = [&](FootState& f, const glm::vec3& at, const glm::vec3& normal) {
    f.phase = FootPhase::kPlanted;
    f.position = at;
    f.stance_time = 0.0f;
    f.normal = normal;
    ++f.landings;
  };

  auto start_swing = [&](size_t i) {
    FootState& f = feet[i];
    f.phase = FootPhase::kSwing;
    f.moving_step = speed >= g.stop_speed;
    f.swing_t = 0.0f;
    f.swing_from = f.position;
    f.normal_from = f.normal;
    f.swing_to = predict(i);
    f.apex_y =
        SwingApex(*this, f.swing_from, f.swing_to, legs[i].home.y, legs[i].length, toe_world(i));
  };

  if (!*initialized) {
    for (size_t i = 0; i < n; ++i) {
      FootState& f = feet[i];
      f = FootState{};
      const glm::vec3 h = home_world(i);
      float ground;
      if (!GroundAt(*this, h.x, h.z, &ground, &f.normal)) ground = root.y;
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
        if (f.swing_t < 0.5f) {
          f.swing_to = predict(i);
          f.apex_y =
              SwingApex(*this, f.swing_from, f.swing_to, foot_height, legs[i].length, toe_world(i));
        }
        f.position = SwingPoint(f.swing_from, f.swing_to, f.apex_y, f.swing_t);
        // The foot turns from the ground it left to the ground it will land on, closing what is
        // left of the turn over what is left of the swing, so a landing spot that moves onto
        // other ground during the lift does not make it jump.
        const float w = f.swing_t * f.swing_t * (3.0f - 2.0f * f.swing_t);
        const glm::vec3 target = f.normal_from + (f.normal_to - f.normal_from) * w;
        const float left = (1.0f - f.swing_t) * swing_time;
        const glm::vec3 n = f.normal + (target - f.normal) * std::min(1.0f, dt / (left + dt));
        if (glm::dot(n, n) > 1e-8f) f.normal = glm::normalize(n);
        if (f.swing_t >= 0.5f) {
          float ground;
          glm::vec3 normal;
          if (GroundAt(*this, f.position.x, f.position.z, &ground, &normal) &&
              f.position.y <= ground + foot_height) {
            land(f, glm::vec3(f.position.x, ground + foot_height, f.position.z), normal);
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
    glm::vec3 normal;
    if (GroundAt(*this, f.position.x, f.position.z, &ground, &normal)) {
      f.normal = glm::normalize(f.normal + (normal - f.normal) * (1.0f - std::exp(-20.0f * dt)));
      const float under = ground + foot_height - f.position.y;
      if (under > g.fall_speed * dt + 0.02f) {
        // Deep under the ground it is over: it was pulled into a riser or a ledge's side, not
        // onto a top. It steps from there instead of jumping up onto it.
        start_swing(i);
      } else if (under >= 0.0f) {
        land(f, glm::vec3(f.position.x, ground + foot_height, f.position.z), normal);
      }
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
        start_swing(i);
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
  // Nor does the body ever sit so low over a planted foot (after a fall, or easing down).
  for (size_t i = 0; i < n; ++i) {
    if (feet[i].phase != FootPhase::kPlanted) continue;
    const float lowest = feet[i].position.y + g.min_leg_height * legs[i].length - legs[i].hip.y;
    *body_offset = std::max(*body_offset, std::min(lowest - root.y, g.max_lift));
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
  // No leg on or near the ground (planted, or swinging from or onto it) folds below
  // min_leg_height for another's reach: that foot lets go instead. A foot high in its swing
  // counts where it will land: its leg is folded now by the lift itself, which does not stop
  // the body sinking, but it must not land folded tighter.
  for (size_t i = 0; i < n && sink > 0.0f; ++i) {
    const FootState& f = feet[i];
    if (f.phase == FootPhase::kReaching) continue;
    float foot_y = f.position.y;
    if (f.phase == FootPhase::kSwing &&
        f.position.y - std::min(f.swing_from.y, f.swing_to.y) > 0.5f * g.step_height) {
      foot_y = f.swing_to.y;
    }
    const float hip_y = root.y + *body_offset + legs[i].hip.y;
    const float room = hip_y - foot_y - g.min_leg_height * legs[i].length;
    sink = std::min(sink, std::max(room, 0.0f));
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
    if (dist <= reach * 1.001f) {
      // A planted foot the body has moved past a wall's edge or a box's corner from (its leg
      // would bend round the level to keep it, and fall short): it steps to where it can stand.
      RayHit hit;
      if (world && f.phase == FootPhase::kPlanted && dist > 1e-4f &&
          world->Raycast(hip, d / dist, dist, &hit)) {
        start_swing(i);
      }
      continue;
    }
    const glm::vec3 held = hip + d * (reach / dist);
    float ground;
    const bool buried =
        GroundAt(*this, held.x, held.z, &ground) && held.y < ground + legs[i].home.y;
    if (f.phase == FootPhase::kReaching || buried) {
      // Already hanging and dragged along with the body (the ground it reaches for is further
      // than the other legs let the body sink), or held in it would be inside the level (a
      // riser, a ledge's side): it steps again, toward where it can land.
      if (!buried) f.position = held;
      start_swing(i);
      continue;
    }
    f.position = held;
    f.phase = FootPhase::kReaching;
  }

  // A foot off the ground whose leg would pass through the level to reach it (over a ledge's
  // edge, past a riser) is held where the line from the hip meets the level: on it, where that
  // is walkable ground within reach.
  if (world) {
    for (size_t i = 0; i < n; ++i) {
      FootState& f = feet[i];
      if (f.phase == FootPhase::kPlanted) continue;
      const glm::vec3 hip =
          root + glm::vec3(0.0f, *body_offset, 0.0f) + RotateYaw(yaw, legs[i].hip);
      const glm::vec3 d = f.position - hip;
      const float dist = glm::length(d);
      RayHit hit;
      if (dist < 1e-4f || !world->Raycast(hip, d / dist, dist, &hit)) continue;
      const glm::vec3 up = hit.normal.y > 0.0f ? hit.normal : -hit.normal;
      const glm::vec3 stand = hit.point + glm::vec3(0.0f, legs[i].home.y, 0.0f);
      if (up.y >= 0.7f && glm::length(stand - hip) <= g.reach * legs[i].length) {
        // Set down there; it lands on the next run (a foot let go this run starts a new stance
        // then, not this one again somewhere else).
        f.position = stand;
        f.phase = FootPhase::kReaching;
      } else {
        f.position = hip + d * std::max(0.0f, (hit.distance - legs[i].home.y) / dist);
      }
    }
  }
  return true;
}

}  // namespace howl
