#include "tests/check/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <queue>

#include <glm/geometric.hpp>

#include "common/sim/movement.hpp"
#include "common/world/collision.hpp"

namespace howl {

namespace {

// The route grid: one-metre cells with centres at -19 .. 19 on x and z, inside the arena's walls.
constexpr int kGridSide = 39;
constexpr float kGridOrigin = -19.0f;  // centre of cell 0, world metres
constexpr float kRouteRadius = 0.35f;  // metres, a little wider than the player's 0.3 m capsule
constexpr float kCellRadius = 0.45f;   // free room a cell centre needs, metres
// The sweep's lower sphere sits this far above the ground so the ground itself and anything
// lower (the first 0.2 m step) do not count; the route planner keeps to flat ground.
constexpr float kRouteLift = 0.5f;
constexpr float kClimbSpeed = 0.3f;      // fraction of the top speed on the steps (1.5 m/s)
constexpr float kStandTolerance = 0.1f;  // metres from the spot that counts as standing on it
constexpr float kPi = 3.14159265f;
// The tail scene: the player stands this many ticks (1/60 s frames, counted from when it reaches
// its spot, as the check mode counts frames), then turns a quarter turn to its left over
// kTailTurnTicks, and stands again.
constexpr int kTailRestTicks = 90;
constexpr int kTailTurnTicks = 24;
constexpr float kTailTurn = 1.5707963f;  // radians

glm::vec3 Flat(glm::vec3 v) {
  v.y = 0.0f;
  return v;
}

float YawOf(const glm::vec3& dir) {
  return std::atan2(dir.x, dir.z);
}

}  // namespace

bool ParseScene(const std::string& name, SceneKind* kind) {
  if (name == "none" || name.empty()) {
    *kind = SceneKind::kNone;
    return true;
  }
  if (name == "stairs") {
    *kind = SceneKind::kStairs;
    return true;
  }
  if (name == "aim") {
    *kind = SceneKind::kAim;
    return true;
  }
  if (name == "wall") {
    *kind = SceneKind::kWall;
    return true;
  }
  if (name == "blocked") {
    *kind = SceneKind::kBlocked;
    return true;
  }
  if (name == "tail") {
    *kind = SceneKind::kTail;
    return true;
  }
  return false;
}

SceneDirector::SceneDirector(SceneKind kind, const CollisionWorld& world, int actors)
    : world_(world) {
  if (kind == SceneKind::kNone) return;
  // The arena's stairs climb +z at x in [10, 14] with risers at z = 6.25, 6.6, 6.95, 7.3, 7.65
  // (0.2 m rises, 0.35 m runs); the 20 degree ramp climbs +z at x in [-14, -10], z in [3.9, 8].
  // A stand spot on the stairs sits just short of the riser above it (capsule radius 0.3 m plus
  // 4 cm), so an actor reaches it walking and never has to creep up a step slowly. Spots are
  // staggered so neighbours stand on different steps; the local player takes the middle.
  const glm::vec3 stairs_hub(12.0f, 0.0f, 4.0f), ramp_hub(-12.0f, 0.0f, 2.0f);
  spots_ = {
      {stairs_hub, {12.0f, 0.0f, 5.3f}, {12.0f, 0.0f, 6.96f}, 0.0f},  // step 2, 0.6 m up
      {stairs_hub, {10.8f, 0.0f, 5.3f}, {10.8f, 0.0f, 6.61f}, 0.0f},  // step 1, 0.4 m up
      {stairs_hub, {13.2f, 0.0f, 5.3f}, {13.2f, 0.0f, 7.31f}, 0.0f},  // step 3, 0.8 m up
      {ramp_hub, {-12.9f, 0.0f, 3.0f}, {-12.9f, 0.0f, 5.6f}, 0.0f},
      {ramp_hub, {-11.1f, 0.0f, 3.0f}, {-11.1f, 0.0f, 6.3f}, 0.0f},
  };
  camera_yaw_ = 1.0f;
  camera_pitch_ = 0.35f;
  camera_distance_ = 6.0f;
  if (kind == SceneKind::kAim) {
    // Three wolves in file on the flat ground in front of the stairs, facing +Z: the player in
    // the middle aims level, the bot behind it 40 degrees up, the one in front 40 degrees down;
    // the camera looks at them from their right and a little ahead.
    spots_ = {
        {stairs_hub, {12.0f, 0.0f, 3.7f}, {12.0f, 0.0f, 4.0f}, 0.0f, 0.0f},
        {stairs_hub, {12.0f, 0.0f, 2.3f}, {12.0f, 0.0f, 2.6f}, 0.0f, 0.698f},
        {stairs_hub, {12.0f, 0.0f, 5.0f}, {12.0f, 0.0f, 5.3f}, 0.0f, -0.698f},
    };
    camera_yaw_ = 2.0f;
    camera_pitch_ = 0.05f;
    camera_distance_ = 3.2f;
  }
  if (kind == SceneKind::kWall) {
    // The player alone, facing -Z along the arena's east wall (inner face x = 19.5) with the
    // wall 0.2 m beyond its capsule on the right: the side the camera's shoulder point is on.
    // The camera holds the usual play angle behind it.
    spots_ = {{stairs_hub, {18.2f, 0.0f, 1.3f}, {19.0f, 0.0f, 0.5f}, kPi, 0.0f}};
    camera_yaw_ = kPi;
    camera_pitch_ = 0.3f;
    camera_distance_ = 6.0f;
  }
  if (kind == SceneKind::kBlocked) {
    // The player alone, facing -Z 1.1 m in front of the pillar at (-6, -5) (x in [-6.4, -5.6]),
    // with target 9 at (-6, 2, -14) behind it. The gun, centred on the chest, is 0.15 m inside
    // the pillar's right edge; the camera's ray, from over the right shoulder, passes 0.15 m
    // clear of it: the crosshair sees the target, the gun's line to it is blocked. The camera
    // turns 3 degrees left so target 9 is the one nearest the view's centre.
    spots_ = {{ramp_hub, {-5.75f, 0.0f, -2.6f}, {-5.75f, 0.0f, -3.5f}, kPi, 0.0f}};
    camera_yaw_ = kPi + 0.055f;
    camera_pitch_ = 0.12f;
    camera_distance_ = 6.0f;
  }
  if (kind == SceneKind::kTail) {
    // The player alone on open ground in front of the stairs, facing +Z; the camera looks at its
    // right side, a little from above, so the tail's curve shows against the floor.
    spots_ = {{stairs_hub, {12.0f, 0.0f, 2.7f}, {12.0f, 0.0f, 3.0f}, 0.0f, 0.0f}};
    camera_yaw_ = 1.5707963f;
    camera_pitch_ = 0.35f;
    camera_distance_ = 2.7f;
    turn_on_spot_ = true;
  }
  spots_.resize(std::min(spots_.size(), static_cast<size_t>(std::max(actors, 0))));

  walkable_.assign(kGridSide * kGridSide, false);
  Contact contacts[1];
  for (int cell = 0; cell < kGridSide * kGridSide; ++cell) {
    const glm::vec3 c = CellCentre(cell);
    const Capsule capsule{c + glm::vec3(0.0f, kRouteLift + 0.05f, 0.0f),
                          c + glm::vec3(0.0f, 1.5f, 0.0f), kCellRadius};
    walkable_[cell] = world_.OverlapCapsule(capsule, contacts, 1) == 0;
  }
  fields_.push_back(Field(stairs_hub));
  fields_.push_back(Field(ramp_hub));
  for (const Spot& s : spots_)
    spot_field_.push_back(s.hub == stairs_hub ? 0 : 1);
}

glm::vec3 SceneDirector::CellCentre(int cell) const {
  return {kGridOrigin + static_cast<float>(cell % kGridSide), 0.0f,
          kGridOrigin + static_cast<float>(cell / kGridSide)};
}

int SceneDirector::CellAt(const glm::vec3& p) const {
  const int x = std::clamp(static_cast<int>(std::lround(p.x - kGridOrigin)), 0, kGridSide - 1);
  const int z = std::clamp(static_cast<int>(std::lround(p.z - kGridOrigin)), 0, kGridSide - 1);
  return z * kGridSide + x;
}

bool SceneDirector::Clear(const glm::vec3& from, const glm::vec3& to) const {
  const glm::vec3 a = Flat(from) + glm::vec3(0.0f, kRouteLift, 0.0f);
  const Capsule capsule{a, a + glm::vec3(0.0f, 1.0f, 0.0f), kRouteRadius};
  SweepHit hit;
  return !world_.SweepCapsule(capsule, Flat(to) - Flat(from), &hit);
}

std::vector<float> SceneDirector::Field(const glm::vec3& hub) const {
  std::vector<float> dist(walkable_.size(), -1.0f);
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const int start = CellAt(hub);
  dist[start] = 0.0f;
  open.push({0.0f, start});
  while (!open.empty()) {
    const auto [d, cell] = open.top();
    open.pop();
    if (d > dist[cell]) continue;
    const int cx = cell % kGridSide, cz = cell / kGridSide;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = cx + dx, nz = cz + dz;
        if ((dx == 0 && dz == 0) || nx < 0 || nz < 0 || nx >= kGridSide || nz >= kGridSide) {
          continue;
        }
        const int next = nz * kGridSide + nx;
        if (!walkable_[next]) continue;
        const float nd = d + ((dx != 0 && dz != 0) ? 1.41421356f : 1.0f);
        if (dist[next] >= 0.0f && dist[next] <= nd) continue;
        if (!Clear(CellCentre(cell), CellCentre(next))) continue;
        dist[next] = nd;
        open.push({nd, next});
      }
    }
  }
  return dist;
}

glm::vec3 SceneDirector::NextRoutePoint(const glm::vec3& feet,
                                        const std::vector<float>& field) const {
  // Start from the best nearby cell the actor can walk straight to.
  int cell = -1;
  float best = std::numeric_limits<float>::max();
  const int here = CellAt(feet);
  for (int dz = -2; dz <= 2; ++dz) {
    for (int dx = -2; dx <= 2; ++dx) {
      const int x = here % kGridSide + dx, z = here / kGridSide + dz;
      if (x < 0 || z < 0 || x >= kGridSide || z >= kGridSide) continue;
      const int c = z * kGridSide + x;
      if (field[c] < 0.0f) continue;
      const float score = field[c] + glm::length(Flat(CellCentre(c) - feet));
      if (score < best && Clear(feet, CellCentre(c))) {
        best = score;
        cell = c;
      }
    }
  }
  if (cell < 0) return CellCentre(here);  // boxed in: the movement code slides us out
  // Down the field a few cells, aiming at the farthest one in straight reach.
  glm::vec3 aim = CellCentre(cell);
  for (int step = 0; step < 8 && field[cell] > 0.0f; ++step) {
    int next = -1;
    const int cx = cell % kGridSide, cz = cell / kGridSide;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = cx + dx, z = cz + dz;
        if (x < 0 || z < 0 || x >= kGridSide || z >= kGridSide) continue;
        const int c = z * kGridSide + x;
        if (field[c] >= 0.0f && field[c] < field[next < 0 ? cell : next]) next = c;
      }
    }
    if (next < 0) break;
    cell = next;
    if (!Clear(feet, CellCentre(cell))) break;
    aim = CellCentre(cell);
  }
  return aim;
}

bool SceneDirector::HasSlot(int slot) const {
  return slot >= 0 && slot < static_cast<int>(spots_.size());
}

SceneMove SceneDirector::Steer(int slot, const glm::vec3& feet) {
  SceneMove move;
  if (!HasSlot(slot)) return move;
  if (actors_.size() <= static_cast<size_t>(slot)) actors_.resize(static_cast<size_t>(slot) + 1);
  Actor& actor = actors_[static_cast<size_t>(slot)];
  actor.seen = true;
  actor.feet = feet;
  const Spot& spot = spots_[static_cast<size_t>(slot)];
  const std::vector<float>& field = fields_[static_cast<size_t>(spot_field_[slot])];

  glm::vec3 goal(0.0f);
  float speed = 1.0f;
  move.yaw = spot.yaw;
  move.aim_pitch = spot.aim_pitch;
  switch (actor.phase) {
    case Phase::kRoute:
      if (glm::length(Flat(spot.hub - feet)) < 0.8f || Clear(feet, spot.approach)) {
        actor.phase = Phase::kApproach;
      } else {
        goal = NextRoutePoint(feet, field);
        break;
      }
      [[fallthrough]];
    case Phase::kApproach: {
      const float d = glm::length(Flat(spot.approach - feet));
      if (d >= 0.15f) {
        goal = spot.approach;
        speed = std::clamp(d, 0.25f, 1.0f);  // slow down within the last metre
        break;
      }
      actor.phase = Phase::kClimb;
      [[fallthrough]];
    }
    case Phase::kClimb: {
      const float d = glm::length(Flat(spot.stand - feet));
      if (d >= kStandTolerance) {
        goal = spot.stand;
        speed = std::min(kClimbSpeed, std::max(2.0f * d, 0.15f));
        break;
      }
      actor.phase = Phase::kStand;
      [[fallthrough]];
    }
    case Phase::kStand:
      if (glm::length(Flat(spot.stand - feet)) > 0.3f) actor.phase = Phase::kClimb;
      if (turn_on_spot_) {
        const float u = std::clamp(static_cast<float>(actor.stand_ticks - kTailRestTicks) /
                                       static_cast<float>(kTailTurnTicks),
                                   0.0f, 1.0f);
        // Eased in and out, as a player's mouse would turn it.
        move.yaw += kTailTurn * u * u * (3.0f - 2.0f * u);
        ++actor.stand_ticks;
      }
      return move;  // facing up the steps, no walk
  }
  const glm::vec3 to_goal = Flat(goal - feet);
  const float len = glm::length(to_goal);
  if (len < 1e-4f) return move;
  move.walk = to_goal / len * speed;
  // On the way the actor faces where it walks; on the steps it faces up them.
  if (actor.phase == Phase::kRoute || actor.phase == Phase::kApproach) move.yaw = YawOf(to_goal);
  move.forward = glm::dot(move.walk, YawForward(move.yaw));
  move.right = glm::dot(move.walk, YawRight(move.yaw));
  return move;
}

bool SceneDirector::Staged() const {
  if (spots_.empty() || actors_.size() < spots_.size()) return false;
  for (const Actor& a : actors_) {
    if (!a.seen || a.phase != Phase::kStand) return false;
  }
  return true;
}

std::string SceneDirector::Describe() const {
  static const char* kPhase[] = {"on its way", "approaching", "climbing", "standing"};
  std::string out;
  char line[128];
  for (size_t i = 0; i < spots_.size(); ++i) {
    if (i >= actors_.size() || !actors_[i].seen) {
      std::snprintf(line, sizeof line, "%s%zu: not in the match", out.empty() ? "" : "; ", i);
    } else {
      const Actor& a = actors_[i];
      std::snprintf(line, sizeof line, "%s%zu: %s at (%.2f, %.2f, %.2f), %.2f m from its spot",
                    out.empty() ? "" : "; ", i, kPhase[static_cast<int>(a.phase)], a.feet.x,
                    a.feet.y, a.feet.z, glm::length(Flat(spots_[i].stand - a.feet)));
    }
    out += line;
  }
  return out;
}

}  // namespace howl
