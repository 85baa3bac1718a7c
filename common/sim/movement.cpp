#include "common/sim/movement.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "common/core/finite.hpp"
#include "common/world/collision.hpp"

namespace howl {
namespace {

// Gap (metres) kept between the capsule and the geometry after a contact. It must exceed
// kSweepTolerance so that sliding over coplanar triangle seams never registers as a hit.
constexpr float kSkin = 0.004f;
// Reach (metres) beyond the capsule's radius within which geometry counts as support.
constexpr float kGroundProbe = 0.02f;
constexpr int kMaxSlideIterations = 4;
constexpr int kMaxSubSteps = 64;
constexpr int kMaxContacts = 16;
// Each sub-step moves at most this fraction of the radius, on top of the swept tests.
constexpr float kSubStepFraction = 0.25f;

struct Ctx {
  const CollisionRegion& world;
  const MoveParams& p;
  float cos_slope;  // ground is walkable when its face normal's y is at least this
};

Capsule CapsuleAt(const Ctx& c, const glm::vec3& feet, float extra_radius = 0.0f) {
  Capsule cap;
  cap.a = feet + glm::vec3(0.0f, c.p.radius, 0.0f);
  cap.b = feet + glm::vec3(0.0f, c.p.height - c.p.radius, 0.0f);
  cap.radius = c.p.radius + extra_radius;
  return cap;
}

float SanitizeAxis(float v) {
  if (!std::isfinite(v)) return 0.0f;
  return std::clamp(v, -1.0f, 1.0f);
}

glm::vec3 Horizontal(const glm::vec3& v) {
  return glm::vec3(v.x, 0.0f, v.z);
}

// Removes the part of `v` that goes into the plane with normal `n`.
glm::vec3 ClipInto(const glm::vec3& v, const glm::vec3& n) {
  const float into = glm::dot(v, n);
  return into < 0.0f ? v - n * into : v;
}

// Moves the capsule by `delta` (swept); returns how far it got. Stops short of contact.
struct MoveResult {
  glm::vec3 position;
  bool hit = false;
  SweepHit contact;
};

MoveResult SweepMove(const Ctx& c, const glm::vec3& feet, const glm::vec3& delta) {
  MoveResult r;
  r.position = feet;
  const float len = glm::length(delta);
  if (len < 1e-7f) return r;
  SweepHit h;
  if (!c.world.SweepCapsule(CapsuleAt(c, feet), delta, &h)) {
    r.position = feet + delta;
    return r;
  }
  r.hit = true;
  r.contact = h;
  // Back off along the motion, then separate to kSkin along the contact normal (swept as well,
  // so the separation can never push through anything).
  const float travel = std::max(0.0f, h.fraction * len - 1e-4f);
  glm::vec3 pos = feet + delta * (travel / len);
  const glm::vec3 push = h.normal * kSkin;
  SweepHit hp;
  if (c.world.SweepCapsule(CapsuleAt(c, pos), push, &hp))
    pos += push * std::max(0.0f, hp.fraction - 0.05f);
  else
    pos += push;
  r.position = pos;
  return r;
}

// Moves the capsule down by up to `distance` (swept) and, on contact, separates it upward until
// its surface is kSkin from the contact point. Separating straight up rather than along the
// contact normal keeps the horizontal position: a rounded bottom landing on a step's nose stays
// over the nose instead of being pushed back off it, which at walking pace would undo the few
// millimetres a tick carries it across. Never ends above `feet`.
MoveResult SweepDown(const Ctx& c, const glm::vec3& feet, float distance) {
  MoveResult r;
  r.position = feet;
  if (!(distance > 1e-7f)) return r;
  const glm::vec3 delta(0.0f, -distance, 0.0f);
  SweepHit h;
  if (!c.world.SweepCapsule(CapsuleAt(c, feet), delta, &h)) {
    r.position = feet + delta;
    return r;
  }
  r.hit = true;
  r.contact = h;
  const float travel = std::max(0.0f, h.fraction * distance - 1e-4f);
  glm::vec3 pos = feet + glm::vec3(0.0f, -travel, 0.0f);
  // Height above the bottom sphere's centre at which the contact point is kSkin from its surface.
  const glm::vec3 centre = pos + glm::vec3(0.0f, c.p.radius, 0.0f);
  const float dx = centre.x - h.point.x, dz = centre.z - h.point.z;
  const float reach = c.p.radius + kSkin;
  const float across2 = dx * dx + dz * dz;
  float lift = kSkin;
  if (across2 < reach * reach) {
    lift = std::sqrt(reach * reach - across2) - (centre.y - h.point.y);
  }
  lift = std::clamp(lift, 0.0f, travel);
  const glm::vec3 up(0.0f, lift, 0.0f);
  SweepHit hu;
  if (c.world.SweepCapsule(CapsuleAt(c, pos), up, &hu))
    pos += up * std::max(0.0f, hu.fraction - 0.05f);
  else
    pos += up;
  r.position = pos;
  return r;
}

struct Ground {
  bool found = false;
  glm::vec3 normal{0.0f, 1.0f, 0.0f};  // face normal of the supporting triangle, unit
  float contact_y = 0.0f;              // height of the supporting point, world metres
};

// Support under the capsule: a touching triangle whose face is walkable and whose closest point
// lies below the centre of the bottom sphere. Edges of walkable faces count, so a capsule whose
// rounded bottom rests on a step's nose is supported.
Ground ProbeGround(const Ctx& c, const glm::vec3& feet) {
  Ground g;
  Contact contacts[kMaxContacts];
  const int n = c.world.OverlapCapsule(CapsuleAt(c, feet, kGroundProbe), contacts, kMaxContacts);
  float best_depth = -1.0f;
  for (int i = 0; i < n; ++i) {
    const Contact& ct = contacts[i];
    if (ct.normal.y <= 0.0f || ct.point.y > feet.y + c.p.radius) continue;
    glm::vec3 face = c.world.TriangleNormal(ct.triangle);
    if (glm::dot(face, ct.normal) < 0.0f) face = -face;
    if (face.y < c.cos_slope) continue;
    // Deepest support wins; ties keep the first (contacts come in BVH order: deterministic).
    if (ct.depth > best_depth) {
      best_depth = ct.depth;
      g.found = true;
      g.normal = face;
      g.contact_y = ct.point.y;
    }
  }
  return g;
}

bool Walkable(const Ctx& c, const glm::vec3& n) {
  return n.y >= c.cos_slope;
}

struct SlideResult {
  glm::vec3 position;
  glm::vec3 planes[kMaxSlideIterations];  // normals clipped against, as used
  int plane_count = 0;
  bool blocked_by_wall = false;  // a non-walkable surface cut the motion short (grounded)
  bool landed = false;           // touched a walkable surface (airborne)
};

// Collide-and-slide. Grounded movement treats surfaces steeper than the slope limit as vertical
// walls so that sliding along them never lifts the player; airborne movement slides on the
// true surface normals.
SlideResult SlideMove(const Ctx& c, const glm::vec3& feet, glm::vec3 delta, bool grounded,
                      bool walls_only) {
  SlideResult s;
  s.position = feet;
  const glm::vec3 original = delta;
  for (int iter = 0; iter < kMaxSlideIterations; ++iter) {
    if (glm::dot(delta, delta) < 1e-14f) break;
    const MoveResult m = SweepMove(c, s.position, delta);
    const glm::vec3 moved = m.position - s.position;
    s.position = m.position;
    if (!m.hit) break;
    glm::vec3 n = m.contact.normal;
    const bool walkable = Walkable(c, n);
    if (!grounded && walkable) s.landed = true;
    if (grounded && (walls_only || !walkable)) {
      const glm::vec3 h = Horizontal(n);
      const float hl = glm::length(h);
      n = hl > 1e-4f ? h / hl : n;
      s.blocked_by_wall = true;
    }
    // What is left of the motion, then clipped against this plane and all earlier ones.
    float done = glm::dot(moved, delta) / glm::dot(delta, delta);
    done = std::clamp(done, 0.0f, 1.0f);
    glm::vec3 rest = ClipInto(delta * (1.0f - done), n);
    for (int k = 0; k < s.plane_count; ++k) {
      if (glm::dot(rest, s.planes[k]) < -1e-7f) {
        // Into an earlier plane too: follow the crease, or stop if it leads back.
        const glm::vec3 crease = glm::cross(s.planes[k], n);
        const float cl = glm::length(crease);
        rest = cl > 1e-6f ? crease * (glm::dot(rest, crease) / (cl * cl)) : glm::vec3(0.0f);
        for (int j = 0; j < s.plane_count; ++j)
          if (j != k && glm::dot(rest, s.planes[j]) < -1e-7f) rest = glm::vec3(0.0f);
        break;
      }
    }
    s.planes[s.plane_count++] = n;
    // Never turn back against the requested motion (avoids jitter in corners).
    if (glm::dot(rest, original) <= 0.0f) break;
    delta = rest;
  }
  return s;
}

// Pushes the capsule out of any geometry it overlaps or nearly touches (float drift, a bad
// start), so that it rests kSkin away from every surface.
glm::vec3 Depenetrate(const Ctx& c, glm::vec3 feet) {
  Contact contacts[kMaxContacts];
  constexpr float kReach = 0.5f * kSkin;
  for (int iter = 0; iter < 4; ++iter) {
    const int n = c.world.OverlapCapsule(CapsuleAt(c, feet, kReach), contacts, kMaxContacts);
    if (n == 0) break;
    int deepest = 0;
    for (int i = 1; i < n; ++i)
      if (contacts[i].depth > contacts[deepest].depth) deepest = i;
    // Bounded so a capsule deep inside a thin wall cannot be thrown through it.
    const float push = std::min(contacts[deepest].depth + kReach, c.p.radius);
    feet += contacts[deepest].normal * push;
  }
  return feet;
}

// Sweeps down by up to `distance` and settles on walkable support if there is any there.
Ground SnapDown(const Ctx& c, float distance, glm::vec3* feet) {
  SweepHit h;
  const glm::vec3 delta(0.0f, -distance, 0.0f);
  if (!c.world.SweepCapsule(CapsuleAt(c, *feet), delta, &h)) return Ground{};
  // Already resting within the skin: stay exactly where we are, so standing still is still.
  if (h.fraction * distance <= 2.0f * kSkin) return ProbeGround(c, *feet);
  const MoveResult down = SweepDown(c, *feet, distance);
  if (!down.hit) return Ground{};
  const Ground g = ProbeGround(c, down.position);
  if (g.found) *feet = down.position;
  return g;
}

struct StepState {
  glm::vec3 position;
  glm::vec3 velocity;
  glm::vec3 ground_normal;
  bool grounded;
};

void ClipVelocity(StepState* s, const SlideResult& r) {
  for (int k = 0; k < r.plane_count; ++k)
    s->velocity = ClipInto(s->velocity, r.planes[k]);
}

// One grounded sub-step: slide along the ground plane, try a step up when a wall blocks, then
// snap down to the ground or start falling.
void GroundStep(const Ctx& c, const glm::vec3& horizontal, StepState* s) {
  // Follow the ground plane while keeping the horizontal motion unchanged.
  glm::vec3 delta = horizontal;
  if (s->ground_normal.y > 1e-3f)
    delta.y = -glm::dot(s->ground_normal, horizontal) / s->ground_normal.y;
  const SlideResult a = SlideMove(c, s->position, delta, true, false);
  SlideResult chosen = a;
  const float want = glm::length(horizontal);
  const float got_a = glm::length(Horizontal(a.position - s->position));
  bool blocked = a.blocked_by_wall && got_a < want - 1e-5f;
  if (!blocked && want < 2.0f * kSkin && want > 1e-7f) {
    // At a crawl a tick can end short of a riser without touching it, and Depenetrate keeps the
    // capsule kSkin back from it, so the slide alone never reports the block: look ahead.
    SweepHit ahead;
    blocked = c.world.SweepCapsule(CapsuleAt(c, a.position), horizontal * (2.0f * kSkin / want),
                                   &ahead) &&
              !Walkable(c, ahead.normal);
  }
  if (blocked && c.p.step_height > 0.0f) {
    // Up, across (walls only: nothing is climbed by sliding), down.
    const MoveResult up = SweepMove(c, s->position, glm::vec3(0.0f, c.p.step_height, 0.0f));
    const float raised = up.position.y - s->position.y;
    if (raised > 1e-3f) {
      // Pressed against a riser the capsule stands kSkin back from it, so at a crawl a tick's
      // motion would not carry the bottom sphere over the nose: go across at least 2 kSkin.
      const float across_len = std::max(want, 2.0f * kSkin);
      const SlideResult across =
          SlideMove(c, up.position, horizontal * (across_len / std::max(want, 1e-9f)), true, true);
      const MoveResult down = SweepDown(c, across.position, raised + kSkin);
      const float got_b = glm::length(Horizontal(down.position - s->position));
      if (down.hit && down.position.y > s->position.y + 1e-3f && got_b > got_a + 1e-5f) {
        const Ground g = ProbeGround(c, down.position);
        // The support must be a tread no higher than step_height, not the nose of a taller
        // obstacle that the rounded bottom happens to rest on.
        if (g.found && g.contact_y <= s->position.y + c.p.step_height + kSkin) {
          chosen = across;
          chosen.position = down.position;
          s->ground_normal = g.normal;
        }
      }
    }
  }
  s->position = chosen.position;
  // Only walls slow a grounded player; walkable slopes are followed by the ground projection.
  for (int k = 0; k < chosen.plane_count; ++k) {
    const glm::vec3& n = chosen.planes[k];
    if (std::abs(n.y) < 1e-4f) s->velocity = ClipInto(s->velocity, n);
  }

  // Snap down to the ground (walking down stairs and ramps) or fall.
  glm::vec3 pos = s->position;
  const Ground g = SnapDown(c, c.p.snap_distance, &pos);
  s->position = pos;
  s->grounded = g.found;
  s->ground_normal = g.found ? g.normal : glm::vec3(0.0f, 1.0f, 0.0f);
}

void AirStep(const Ctx& c, const glm::vec3& delta, StepState* s) {
  const SlideResult r = SlideMove(c, s->position, delta, false, false);
  s->position = r.position;
  ClipVelocity(s, r);
  if (s->velocity.y <= 0.0f || r.landed) {
    glm::vec3 pos = s->position;
    const Ground g = SnapDown(c, kGroundProbe + kSkin, &pos);
    if (g.found) {
      s->position = pos;
      s->grounded = true;
      s->ground_normal = g.normal;
      s->velocity.y = 0.0f;
    }
  }
}

// Moves `v` toward `target` by at most `max_change` (m/s).
glm::vec3 Approach(const glm::vec3& v, const glm::vec3& target, float max_change) {
  const glm::vec3 d = target - v;
  const float len = glm::length(d);
  if (len <= max_change || len < 1e-9f) return target;
  return v + d * (max_change / len);
}

}  // namespace

glm::vec3 YawForward(float yaw) {
  if (!std::isfinite(yaw)) yaw = 0.0f;
  return glm::vec3(std::sin(yaw), 0.0f, std::cos(yaw));
}

void SimulateMove(const CollisionWorld& world, const MoveParams& params, const MoveInput& input,
                  MoveState* state) {
  if (state == nullptr) return;
  const MoveParams& p = params;
  if (!(p.tick_dt > 0.0f && p.tick_dt <= 1.0f) || !(p.radius > 0.0f) ||
      !(p.height >= 2.0f * p.radius) || !(p.max_speed >= 0.0f) || !std::isfinite(p.max_speed) ||
      !std::isfinite(p.gravity) || !(p.max_fall_speed >= 0.0f) ||
      !std::isfinite(p.max_fall_speed) || !(p.step_height >= 0.0f) || !(p.snap_distance >= 0.0f) ||
      !std::isfinite(p.max_slope_deg))
    return;
  // A corrupted state cannot be recovered meaningfully; keep its position but stop it.
  if (!Finite(state->position)) return;
  if (!Finite(state->velocity)) state->velocity = glm::vec3(0.0f);
  if (!Finite(state->ground_normal) || glm::length(state->ground_normal) < 0.5f)
    state->ground_normal = glm::vec3(0.0f, 1.0f, 0.0f);

  const float dt = p.tick_dt;
  // Every query of this tick stays within this box around the capsule, metres: across, a
  // tick's motion at the clamped speeds below plus the ground probe and the skin gaps; up, a
  // step; down, a snap after the fall. A query that reaches beyond it anyway (a push out of deep
  // penetration, a stair descent over many sub-steps) asks the whole world.
  const float margin = kGroundProbe + 8.0f * kSkin;
  const float across = p.max_speed * dt + margin + p.radius;
  const float fall = p.max_fall_speed * dt;
  const glm::vec3 low(across, fall + p.snap_distance + margin, across);
  const glm::vec3 high(across, std::max(fall, p.step_height) + margin, across);
  const CollisionRegion region(world, state->position - low,
                               state->position + glm::vec3(0.0f, p.height, 0.0f) + high);
  const Ctx c{region, p,
              std::cos(std::clamp(p.max_slope_deg, 0.0f, 89.0f) * 0.017453292519943295f)};

  const float yaw = std::isfinite(input.yaw) ? std::remainder(input.yaw, 6.283185307179586f) : 0.0f;
  glm::vec3 wish =
      YawForward(yaw) * SanitizeAxis(input.forward) + YawRight(yaw) * SanitizeAxis(input.right);
  const float wish_len = glm::length(wish);
  if (wish_len > 1.0f) wish /= wish_len;

  StepState s{state->position, state->velocity, state->ground_normal, state->grounded};
  s.position = Depenetrate(c, s.position);
  if (!s.grounded && s.velocity.y <= 0.0f) {
    glm::vec3 pos = s.position;
    const Ground g = SnapDown(c, kGroundProbe + kSkin, &pos);
    if (g.found) {
      s.position = pos;
      s.grounded = true;
      s.ground_normal = g.normal;
    }
  }

  // Velocity: ground acceleration doubles as friction (the horizontal velocity approaches the
  // wished one); in the air, input steers at air_accel and momentum is otherwise kept.
  glm::vec3 vh = Horizontal(s.velocity);
  const glm::vec3 target = wish * p.max_speed;
  if (s.grounded) {
    vh = Approach(vh, target, p.ground_accel * dt);
    s.velocity = vh;
  } else {
    if (wish_len > 1e-6f) vh = Approach(vh, target, p.air_accel * dt);
    s.velocity = glm::vec3(vh.x, s.velocity.y - p.gravity * dt, vh.z);
  }
  // Hard limits: no state, input or acceleration setting moves faster than these.
  const float hl = glm::length(Horizontal(s.velocity));
  if (hl > p.max_speed) {
    s.velocity.x *= p.max_speed / hl;
    s.velocity.z *= p.max_speed / hl;
  }
  s.velocity.y = std::clamp(s.velocity.y, -p.max_fall_speed, p.max_fall_speed);

  const glm::vec3 motion = s.velocity * dt;
  const float max_sub = kSubStepFraction * p.radius;
  int steps = static_cast<int>(std::ceil(glm::length(motion) / max_sub));
  steps = std::clamp(steps, 1, kMaxSubSteps);
  const float sub_dt = dt / static_cast<float>(steps);
  for (int i = 0; i < steps; ++i) {
    if (s.grounded) {
      s.velocity.y = 0.0f;
      GroundStep(c, Horizontal(s.velocity) * sub_dt, &s);
    } else {
      AirStep(c, s.velocity * sub_dt, &s);
    }
  }
  s.position = Depenetrate(c, s.position);
  if (s.grounded) s.velocity.y = 0.0f;

  state->position = s.position;
  state->velocity = s.velocity;
  state->ground_normal = s.ground_normal;
  state->grounded = s.grounded;
}

}  // namespace howl
