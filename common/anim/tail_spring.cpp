#include "common/anim/tail_spring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "common/core/finite.hpp"
#include "common/world/collision.hpp"

namespace howl {
namespace {

// Ground rays start this far above the higher of the tail's root and the joint (metres): the
// root hangs from the body, which stands in free space.
constexpr float kRayAbove = 0.05f;
// Ground deeper than this below a joint (metres) cannot reach it within a frame.
constexpr float kRayBelow = 2.0f;
constexpr float kNoGround = -std::numeric_limits<float>::max();

// Rigid transform as rotation and translation, so two frames' bodies can be blended.
struct Rigid {
  glm::quat q{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 t{0.0f};
};

Rigid FromMatrix(const glm::mat4& m) {
  glm::mat3 r(m);
  // Tolerate a little scale or shear from float round-off in the pose chain.
  r[0] = glm::normalize(r[0]);
  r[1] = glm::normalize(r[1] - r[0] * glm::dot(r[0], r[1]));
  r[2] = glm::cross(r[0], r[1]);
  return {glm::normalize(glm::quat_cast(r)), glm::vec3(m[3])};
}

// World height of the ground under `p`, looked for from above the higher of p and `top`.
float GroundUnder(const TailJob& job, const glm::vec3& p, float top) {
  if (!job.world) return job.floor_height;
  const float from = std::max(top, p.y) + kRayAbove;
  RayHit hit;
  const glm::vec3 origin(p.x, from, p.z);
  if (!job.world->Raycast(origin, glm::vec3(0, -1, 0), from - p.y + kRayBelow, &hit)) {
    return kNoGround;
  }
  return hit.point.y;
}

// Per joint, the highest ground under it and under its neighbours along the chain, plus the
// clearance: both ends of a bone held above the higher of the treads under them keep the bone
// clear of a step's edge between them. `merge`: keep the higher of this and the last query (the
// joint moves from where that query looked to where this one looks during the frame).
void QueryFloor(const TailJob& job, const glm::vec3* p, int n, bool merge, TailState* s) {
  const float clearance = job.profile->clearance;
  float ground[kMaxTailJoints];
  const float top = p[0].y;
  ground[0] = kNoGround;  // the root hangs from the body
  for (int i = 1; i < n; ++i)
    ground[i] = GroundUnder(job, p[i], top);
  for (int i = 1; i < n; ++i) {
    float g = std::max(ground[i], ground[i - 1]);
    if (i + 1 < n) g = std::max(g, ground[i + 1]);
    const float f = g == kNoGround ? kNoGround : g + clearance;
    s->floor[i] = merge ? std::max(s->floor[i], f) : f;
  }
  s->floor[0] = kNoGround;
}

// Puts `x` `length` from `parent`, then at or above `floor` (world y): raised, it swings about
// the parent to keep the length; where the floor is out of its reach (a wall rather than
// ground), it points straight up and the bone pass along the chain keeps it out of the wall.
glm::vec3 Place(const glm::vec3& parent, glm::vec3 x, float length, float floor,
                const glm::vec3& fallback_dir) {
  const glm::vec3 d = x - parent;
  const float l = glm::length(d);
  x = parent + (l > 1e-9f ? d / l : fallback_dir) * length;
  if (x.y >= floor) return x;
  const float dy = floor - parent.y;
  if (dy >= length) return parent + glm::vec3(0.0f, length, 0.0f);
  glm::vec2 h(x.x - parent.x, x.z - parent.z);
  const float hl = glm::length(h);
  const float r = std::sqrt(length * length - dy * dy);
  h = hl > 1e-9f ? h * (r / hl) : glm::vec2(fallback_dir.x, fallback_dir.z) * r;
  return parent + glm::vec3(h.x, dy, h.y);
}

// Keeps the bone from `parent` to *x (world metres) out of `world`: a bone that meets a surface
// turns along it (keeping `clearance` off it), or, where that is blocked too, ends `clearance`
// short of the surface. True when *x moved.
bool KeepBoneOut(const CollisionWorld& world, const glm::vec3& parent, float length,
                 float clearance, glm::vec3* x) {
  const glm::vec3 d = *x - parent;
  const float l = glm::length(d);
  if (l < 1e-6f) return false;
  glm::vec3 dir = d / l;
  RayHit hit;
  if (!world.Raycast(parent, dir, l + clearance, &hit)) return false;
  const glm::vec3 slide = dir - hit.normal * glm::dot(dir, hit.normal);
  const float slide_len = glm::length(slide);
  if (slide_len > 1e-3f) {
    // Along the surface, lifted off it by the clearance over the bone's length.
    const glm::vec3 along =
        glm::normalize(slide / slide_len * length + hit.normal * std::min(clearance, length));
    RayHit again;
    if (!world.Raycast(parent, along, length + clearance, &again)) {
      *x = parent + along * length;
      return true;
    }
    if (again.distance > hit.distance) {
      dir = along;
      hit = again;
    }
  }
  *x = parent + dir * std::max(hit.distance - clearance, 0.0f);
  return true;
}

}  // namespace

bool TailJob::Validate() const {
  if (!profile || !state) return false;
  if (rest.size() < 2 || rest.size() > static_cast<size_t>(kMaxTailJoints)) return false;
  if (out.size() != rest.size()) return false;
  for (const glm::vec3& r : rest) {
    if (!Finite(r)) return false;
  }
  if (!Finite(body) || !std::isfinite(floor_height)) return false;
  return std::isfinite(dt) && dt >= 0.0f;
}

bool TailJob::Run() {
  if (!Validate()) return false;
  TailState& s = *state;
  const TailProfile& p = *profile;
  const int n = static_cast<int>(rest.size());
  const Rigid to = FromMatrix(body);
  const float frame = std::min(dt, kMaxDt);

  const bool jumped = s.initialized && glm::length(to.t - s.body_translation) >
                                           kTeleportDistance + kTeleportSpeed * frame;
  if (!s.initialized || s.count != n || jumped) {
    s = TailState{};
    s.initialized = true;
    s.count = n;
    for (int i = 0; i < n; ++i) {
      s.local[i] = s.previous_local[i] = rest[i];
      s.position[i] = to.q * rest[i] + to.t;
    }
    s.body_rotation = s.step_rotation = to.q;
    s.body_translation = to.t;
    QueryFloor(*this, s.position.data(), n, false, &s);
  } else {
    // Where the body carries each joint by the end of this frame.
    glm::vec3 ahead[kMaxTailJoints];
    for (int i = 0; i < n; ++i)
      ahead[i] = to.q * s.local[i] + to.t;
    QueryFloor(*this, ahead, n, true, &s);
  }

  const Rigid from{s.body_rotation, s.body_translation};
  const glm::quat to_q = glm::dot(from.q, to.q) < 0.0f ? -to.q : to.q;
  const float h = p.substep;
  const float total = s.accumulator + frame;
  const int steps = static_cast<int>(std::floor(total / h));
  const glm::vec3 gravity(0.0f, -p.gravity, 0.0f);
  // Rest bones (character space) and their lengths, and the bones turned with the body at the
  // last sub-step.
  glm::vec3 bones[kMaxTailJoints], turned_before[kMaxTailJoints], turned[kMaxTailJoints];
  float lengths[kMaxTailJoints];
  {
    const glm::mat3 turn_before = glm::mat3_cast(s.step_rotation);
    for (int i = 1; i < n; ++i) {
      bones[i] = rest[i] - rest[i - 1];
      lengths[i] = glm::length(bones[i]);
      turned_before[i] = turn_before * bones[i];
    }
  }
  for (int k = 0; k < steps; ++k) {
    if (k > 0 && k % kGroundRefreshSteps == 0) QueryFloor(*this, s.position.data(), n, false, &s);
    // Sub-step k ends (k + 1) * h - accumulator into this frame; the body is blended along the
    // frame so a fast body does not yank the tail at frame edges.
    const float t_end = static_cast<float>(k + 1) * h - s.accumulator;
    const float u = frame > 0.0f ? std::clamp(t_end / frame, 0.0f, 1.0f) : 1.0f;
    const glm::quat q = glm::normalize(glm::mix(from.q, to_q, u));
    const glm::vec3 t = from.t + (to.t - from.t) * u;
    const glm::mat3 turn = glm::mat3_cast(q);

    glm::vec3 parent_before = s.position[0];
    s.position[0] = turn * rest[0] + t;
    s.velocity[0] = (s.position[0] - parent_before) / h;
    // The share of the body's rise and fall the joints do not feel carries them with it (the
    // velocities are relative to that carrying, vertical frame): the gait's bob, several times
    // a second, would otherwise whip the tail.
    const float carried = (1.0f - p.vertical_inertia) * (s.position[0].y - parent_before.y);
    for (int i = 1; i < n; ++i)
      s.position[i].y += carried;
    parent_before.y += carried;
    for (int i = 1; i < n; ++i) {
      const float length = lengths[i];
      turned[i] = turn * bones[i];
      // Where the rest shape puts this joint beside its parent one sub-step ago (when x and v
      // were) and now. The spring pulls toward the first and damps motion relative to it, so a
      // steady walk or turn does not bend the tail.
      const glm::vec3 target_before = parent_before + turned_before[i];
      const glm::vec3 target = s.position[i - 1] + turned[i];
      const glm::vec3 target_velocity = (target - target_before) * (1.0f / h);
      glm::vec3 x = s.position[i];
      glm::vec3 v = s.velocity[i];
      const glm::vec3 accel =
          p.stiffness * (target_before - x) - p.damping * (v - target_velocity) + gravity;
      // Semi-implicit Euler: stable while h * c < 2 and h^2 * k + 2 * h * c < 4.
      v += accel * h;
      x += v * h;
      const glm::vec3 off = x - target;
      const float off_len = glm::length(off);
      if (off_len > p.max_deflection) x = target + off * (p.max_deflection / off_len);
      const glm::vec3 fallback = length > 0.0f ? turned[i] / length : glm::vec3(0, 0, -1);
      x = Place(s.position[i - 1], x, length, s.floor[i], fallback);
      const glm::vec3 before = s.position[i];
      s.velocity[i] = (x - before) / h;
      s.position[i] = x;
      parent_before = before;
    }
    // Only the last two sub-steps' joints are read (the output interpolates between them).
    if (k + 2 >= steps) {
      const glm::mat3 inverse = glm::transpose(turn);
      for (int i = 0; i < n; ++i) {
        s.previous_local[i] = s.local[i];
        s.local[i] = i == 0 ? rest[0] : inverse * (s.position[i] - t);
      }
    }
    for (int i = 1; i < n; ++i)
      turned_before[i] = turned[i];
    s.step_rotation = q;
  }
  s.accumulator = total - static_cast<float>(steps) * h;
  s.body_rotation = to.q;
  s.body_translation = to.t;

  // Between the last two sub-steps by the time carried over (continuous across frames), carried
  // by this frame's body so the root stays on it; then the floor again, for the body's motion
  // since the last sub-step.
  const float a = std::clamp(s.accumulator / h, 0.0f, 1.0f);
  const glm::mat3 turn = glm::mat3_cast(to.q);
  const glm::mat3 inverse = glm::transpose(turn);
  out[0] = turn * rest[0] + to.t;
  bool moved = false;
  for (int i = 1; i < n; ++i) {
    const glm::vec3 local = s.previous_local[i] + (s.local[i] - s.previous_local[i]) * a;
    const glm::vec3 bone = rest[i] - rest[i - 1];
    const float length = glm::length(bone);
    const glm::vec3 fallback = length > 0.0f ? turn * bone / length : glm::vec3(0, 0, -1);
    out[i] = Place(out[i - 1], turn * local + to.t, length, s.floor[i], fallback);
    // The bone from its parent (in free space: the root hangs from the body) must not pass
    // through the level: one that would slides along the surface it meets, or stops short.
    if (world && KeepBoneOut(*world, out[i - 1], length, p.clearance, &out[i])) moved = true;
    if (moved) {
      // The state follows, so the next frame starts outside the level, at rest against it.
      s.local[i] = s.previous_local[i] = inverse * (out[i] - to.t);
      s.position[i] = out[i];
      s.velocity[i] = s.velocity[0];
    }
  }
  return true;
}

}  // namespace howl
