// CharacterAnimator: one frame of a character's pose from its root motion and aim, through the
// gait, tail and aim chains.
#include "common/anim/character.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "common/anim/bone_math.hpp"
#include "common/anim/fabrik.hpp"
#include "common/core/finite.hpp"
#include "common/sim/gun_pose.hpp"
#include "common/world/collision.hpp"

namespace howl {
namespace {

enum EndMode { kEndInherit = 0, kEndRest = 1, kEndExplicit = 2 };

// Planes the inner joints of a leg stay in front of: the ground it stands on and up to two
// faces of the level its bones would pass into.
constexpr int kMaxLegPlanes = 3;
// Most joints of a chain whose solve without the level is kept to fall back on, and how far
// (metres) a planted foot held off the level may fall short of its target.
constexpr size_t kMaxHeldChain = 6;
constexpr float kMaxHeldMiss = 0.0005f;

// FABRIK passes that keep the inner joints of p[0..m) at least `clearance` in front of each of
// planes[0..count) (unit normal xyz, offset w), each pushed out along the normals as it is
// placed: a knee or hock the plain solve folded into the ground or a wall comes back out while
// the end still reaches `target`. Positions, target and planes in one space (the animator's
// character space), metres. Returns the passes run.
int SolveAbovePlanes(glm::vec3* p, size_t m, const float* lengths, const glm::vec3& target,
                     const glm::vec4* planes, int count, float clearance, float tolerance,
                     int iterations) {
  auto push = [&](glm::vec3& q) {
    for (int k = 0; k < count; ++k) {
      const glm::vec3 n(planes[k]);
      const float under = clearance - (glm::dot(n, q) + planes[k].w);
      if (under > 0.0f) q += n * under;
    }
  };
  auto toward = [](const glm::vec3& from, const glm::vec3& to, float len) {
    const glm::vec3 d = to - from;
    const float l = glm::length(d);
    return l > 1e-9f ? from + d * (len / l) : to;
  };
  int it = 0;
  while (it < iterations) {
    ++it;
    p[m - 1] = target;
    for (size_t i = m - 1; i-- > 1;) {
      p[i] = toward(p[i + 1], p[i], lengths[i]);
      push(p[i]);
    }
    for (size_t i = 1; i < m; ++i) {
      p[i] = toward(p[i - 1], p[i], lengths[i - 1]);
      if (i + 1 < m) push(p[i]);
    }
    if (glm::length(p[m - 1] - target) <= tolerance) break;
  }
  return it;
}

// The first face of the level that the chain p[0..m) (character space, metres) passes through,
// walking its bones from the root (`from_root`) or from the end back to the root: the face's
// plane (character space, as SolveAbovePlanes takes) facing the side the walk came from.
bool FirstCrossing(const CollisionWorld& world, const glm::mat4& character_to_world,
                   const glm::vec3* p, size_t m, bool from_root, glm::vec4* plane) {
  for (size_t k = 0; k + 1 < m; ++k) {
    const size_t i = from_root ? k : m - 1 - k;
    const size_t j = from_root ? k + 1 : m - 2 - k;
    const glm::vec3 a(character_to_world * glm::vec4(p[i], 1.0f));
    const glm::vec3 b(character_to_world * glm::vec4(p[j], 1.0f));
    const glm::vec3 d = b - a;
    const float len = glm::length(d);
    RayHit hit;
    if (len < 1e-6f || !world.Raycast(a, d / len, len, &hit)) continue;
    // The character space is the world turned about +Y and moved: normals turn back by the
    // transpose of the rotation.
    const glm::vec3 n = glm::transpose(glm::mat3(character_to_world)) * hit.normal;
    const glm::vec3 q = p[i] + (p[j] - p[i]) * (hit.distance / len);
    *plane = glm::vec4(n, -glm::dot(n, q));
    return true;
  }
  return false;
}

float PlaneDistance(const glm::vec4& plane, const glm::vec3& q) {
  return glm::dot(glm::vec3(plane), q) + plane.w;
}

// A plane (character space) that the chain p[0..m) must keep its inner joints in front of so
// its bones stay out of the level, with its root p[0] and `target` in front of it: the first
// face crossed from the root, else the first crossed from the end, else (the chain wraps round
// a solid's edge, root and end on different faces) the plane through that edge that leans
// toward neither. False when the chain is clear or no such plane exists (the end itself is
// inside, or past a thin solid).
bool CrossingPlane(const CollisionWorld& world, const glm::mat4& character_to_world,
                   const glm::vec3* p, size_t m, const glm::vec3& target, glm::vec4* plane) {
  glm::vec4 a, b;
  if (!FirstCrossing(world, character_to_world, p, m, true, &a)) return false;
  if (PlaneDistance(a, target) >= 0.0f) {
    *plane = a;
    return true;
  }
  if (!FirstCrossing(world, character_to_world, p, m, false, &b)) return false;
  if (PlaneDistance(b, p[0]) >= 0.0f) {
    *plane = b;
    return true;
  }
  const glm::vec3 na(a), nb(b);
  const glm::vec3 edge = glm::cross(na, nb);
  const float s2 = glm::dot(edge, edge);
  if (s2 < 1e-6f) return false;
  // A point on both planes (n . x = -w for each).
  const float c = glm::dot(na, nb);
  const glm::vec3 e = (na * (-a.w + b.w * c) + nb * (-b.w + a.w * c)) / (1.0f - c * c);
  glm::vec3 n = glm::cross(edge, target - p[0]);
  const float len = glm::length(n);
  if (len < 1e-6f) return false;
  n /= len;
  if (glm::dot(n, na + nb) < 0.0f) n = -n;
  // Only a plane leaning between the two faces touches the solid along the edge alone.
  if (glm::dot(n, na) < 0.0f || glm::dot(n, nb) < 0.0f) return false;
  *plane = glm::vec4(n, -glm::dot(n, e));
  return PlaneDistance(*plane, p[0]) >= 0.0f && PlaneDistance(*plane, target) >= 0.0f;
}

}  // namespace

using bone_math::BasisRotation;
using bone_math::BoneRotation;
using bone_math::FromTo;
using bone_math::ReferenceNormal;
using bone_math::Translation;

CharacterAnimator::CharacterAnimator(const CharacterRig* rig) : rig_(rig) {
  const int n = rig->skeleton().JointCount();
  joint_character_.assign(rig->rest_character().begin(), rig->rest_character().end());
  joint_world_ = joint_character_;
  skinning_.resize(n);
  computed_.assign(n, 0);
  size_t points = 0, longest = 0;
  for (const ChainRuntime* c : rig->chains()) {
    points += c->joints.size();
    longest = std::max(longest, c->joints.size());
  }
  scratch_.resize(longest);
  debug_.points.resize(points);
  debug_.chains.resize(rig->chains().size());
  uint32_t first = 0;
  for (size_t i = 0; i < rig->chains().size(); ++i) {
    const ChainRuntime* c = rig->chains()[i];
    debug_.chains[i].name = c->name;
    debug_.chains[i].first_point = first;
    debug_.chains[i].point_count = static_cast<uint32_t>(c->joints.size());
    debug_.chains[i].has_pole = c->use_pole;
    first += static_cast<uint32_t>(c->joints.size());
  }
  debug_.feet.resize(rig->legs().size());
  feet_.resize(rig->legs().size());
  for (size_t j = 0; j < skinning_.size(); ++j) {
    skinning_[j] = joint_world_[j] * rig->skeleton().inverse_bind[j];
  }
}

void CharacterAnimator::Reset() {
  gait_initialized_ = false;
  tail_state_ = TailState{};
  body_offset_ = 0.0f;
  support_held_ = true;
}

const glm::mat4& CharacterAnimator::Global(int joint) {
  if (!computed_[joint]) {
    const int parent = rig_->skeleton().parents[joint];
    const glm::mat4& local = rig_->skeleton().rest_local[joint];
    joint_character_[joint] =
        parent >= 0 ? Global(parent) * local : rig_->profile().model_to_character * local;
    computed_[joint] = 1;
  }
  return joint_character_[joint];
}

void CharacterAnimator::SolveChain(const ChainRuntime& c, const glm::vec3& target, int end_mode,
                                   const glm::mat3* end_rotation, uint32_t debug_index,
                                   const glm::vec4* floor, float floor_clearance,
                                   const CollisionWorld* world, bool end_fixed) {
  const size_t m = c.joints.size();
  const int parent = rig_->skeleton().parents[c.joints[0]];
  // Start from the rest pose under the current parent, so every frame solves from the same
  // configuration and nothing accumulates.
  glm::vec3* p = scratch_.data();
  {
    glm::mat4 g = parent >= 0 ? Global(parent) : rig_->profile().model_to_character;
    for (size_t i = 0; i < m; ++i) {
      g = g * rig_->skeleton().rest_local[c.joints[i]];
      p[i] = Translation(g);
    }
  }
  FabrikJob job;
  job.positions = std::span<glm::vec3>(p, m);
  job.lengths = c.lengths;
  job.target = target;
  job.use_pole = c.use_pole;
  job.pole = p[0] + c.pole_offset;
  job.bend_signs = c.bend_signs;
  job.tolerance = c.tolerance;
  job.max_iterations = c.max_iterations;
  job.Run();
  debug_.ik_iterations += job.iterations;
  glm::vec4 planes[kMaxLegPlanes];
  int plane_count = 0;
  if (floor) {
    planes[plane_count++] = *floor;
    const glm::vec3 n(*floor);
    for (size_t i = 1; i + 1 < m; ++i) {
      if (glm::dot(n, p[i]) + floor->w < floor_clearance - 1e-4f) {
        debug_.ik_iterations +=
            SolveAbovePlanes(p, m, c.lengths.data(), target, planes, plane_count, floor_clearance,
                             c.tolerance, c.max_iterations);
        break;
      }
    }
  }
  // The ground plane is only the ground under the foot: a wall beside the leg, or a box's edge
  // it swings past, is found along the bones and held off as another plane, then the next.
  const int ground_planes = plane_count;
  if (world && m > 2 && plane_count < kMaxLegPlanes &&
      CrossingPlane(*world, character_to_world_, p, m, target, &planes[plane_count])) {
    glm::vec3 unheld[kMaxHeldChain];
    const bool keep = m <= kMaxHeldChain;
    if (keep) std::copy(p, p + m, unheld);
    do {
      ++plane_count;
      debug_.ik_iterations += SolveAbovePlanes(p, m, c.lengths.data(), target, planes, plane_count,
                                               floor_clearance, c.tolerance, c.max_iterations);
    } while (plane_count < kMaxLegPlanes &&
             CrossingPlane(*world, character_to_world_, p, m, target, &planes[plane_count]));
    // Held off by the clearance a fixed end (a planted foot) falls short (a leg wedged against
    // a wall or round a corner): touching the level instead, and where even that misses, as
    // solved without the level, so the foot does not slide.
    if (end_fixed && keep && glm::length(p[m - 1] - target) > kMaxHeldMiss) {
      for (int k = ground_planes; k < plane_count; ++k)
        planes[k].w += floor_clearance;
      std::copy(unheld, unheld + m, p);
      debug_.ik_iterations += SolveAbovePlanes(p, m, c.lengths.data(), target, planes, plane_count,
                                               floor_clearance, c.tolerance, c.max_iterations);
      if (glm::length(p[m - 1] - target) > kMaxHeldMiss) std::copy(unheld, unheld + m, p);
    }
  }

  PoseChain(c, p, end_mode, end_rotation);

  ChainDebug& dbg = debug_.chains[debug_index];
  dbg.target = glm::vec3(character_to_world_ * glm::vec4(target, 1.0f));
  dbg.pole = glm::vec3(character_to_world_ * glm::vec4(job.pole, 1.0f));
  for (size_t i = 0; i < m; ++i) {
    debug_.points[dbg.first_point + i] = glm::vec3(character_to_world_ * glm::vec4(p[i], 1.0f));
  }
}

bool CharacterAnimator::FreeEndStop(const CollisionWorld& world, uint32_t debug_index,
                                    float clearance, glm::vec3* stop) const {
  const ChainDebug& d = debug_.chains[debug_index];
  // The first bone from the root that enters the level (not one from a root inside it: that is
  // the body's doing): the end goes to where it entered, the clearance back along it.
  for (uint32_t k = 0; k + 1 < d.point_count; ++k) {
    const glm::vec3 a = debug_.points[d.first_point + k];
    const glm::vec3 b = debug_.points[d.first_point + k + 1];
    const float len = glm::length(b - a);
    RayHit hit;
    if (len < 1e-6f || !world.Raycast(a, (b - a) / len, len, &hit)) continue;
    if (k == 0 && world.PointDepth(a, clearance) > 0.0f) return false;
    *stop = a + (b - a) * (std::max(0.0f, hit.distance - clearance) / len);
    return true;
  }
  return false;
}

void CharacterAnimator::PoseChain(const ChainRuntime& c, const glm::vec3* p, int end_mode,
                                  const glm::mat3* end_rotation) {
  const size_t m = c.joints.size();
  const int parent = rig_->skeleton().parents[c.joints[0]];
  const std::span<const glm::mat3> rest_inv = rig_->rest_linear_inverse();
  glm::mat3 delta = parent >= 0 ? glm::mat3(Global(parent)) * rest_inv[parent] : glm::mat3(1.0f);
  for (size_t i = 0; i < m; ++i) {
    const int joint = c.joints[i];
    if (i + 1 < m) {
      const glm::vec3 d = p[i + 1] - p[i];
      const float len = glm::length(d);
      if (len > 1e-7f) delta = BoneRotation(delta, c.rest_dirs[i], c.rest_normals[i], d / len);
    } else if (end_mode == kEndRest) {
      delta = glm::mat3(1.0f);
    } else if (end_mode == kEndExplicit) {
      delta = *end_rotation;
    }
    const glm::mat3 linear = delta * glm::mat3(rig_->rest_character()[joint]);
    glm::mat4& out = joint_character_[joint];
    out = glm::mat4(linear);
    out[3] = glm::vec4(p[i], 1.0f);
    computed_[joint] = 1;
  }
}

float CharacterAnimator::PoseTurn(const LookProfile& look, const glm::vec3& aim, float base_share) {
  // Turn from the chain end's rest position under the current body (the eye for the look).
  const int first_parent = rig_->skeleton().parents[look.joints.front()];
  glm::mat4 g = first_parent >= 0 ? Global(first_parent) : rig_->profile().model_to_character;
  for (int j : look.joints)
    g = g * rig_->skeleton().rest_local[j];
  const glm::vec3 eye = Translation(g);
  const glm::vec3 to = aim - eye;
  const float horizontal = std::sqrt(to.x * to.x + to.z * to.z);
  float yaw = std::atan2(to.x, to.z);
  float pitch = std::atan2(to.y, horizontal);
  if (!(horizontal > 1e-4f || std::abs(to.y) > 1e-4f)) yaw = pitch = 0.0f;
  yaw = std::clamp(yaw, -look.max_yaw, look.max_yaw);
  pitch = std::clamp(pitch, -look.max_pitch, look.max_pitch);
  const glm::quat total =
      glm::angleAxis(yaw, glm::vec3(0, 1, 0)) * glm::angleAxis(-pitch, glm::vec3(1, 0, 0));
  float share = 0.0f;
  for (size_t k = 0; k < look.joints.size(); ++k) {
    const int j = look.joints[k];
    share += look.weights[k];
    const int parent = rig_->skeleton().parents[j];
    const glm::mat4 parent_g = parent >= 0 ? Global(parent) : rig_->profile().model_to_character;
    const glm::vec3 pos = Translation(parent_g * rig_->skeleton().rest_local[j]);
    // The joint keeps its rest orientation relative to the character, turned by its share; a
    // chain above a turned spine starts from the spine's share, so it never turns back.
    const float turned = base_share + (1.0f - base_share) * share;
    const glm::mat3 linear = glm::mat3_cast(glm::slerp(glm::quat(1, 0, 0, 0), total, turned)) *
                             glm::mat3(rig_->rest_character()[j]);
    glm::mat4& out = joint_character_[j];
    out = glm::mat4(linear);
    out[3] = glm::vec4(pos, 1.0f);
    computed_[j] = 1;
  }
  return share;
}

void CharacterAnimator::PoseGunArms(const AnimateInput& in, const glm::mat4& world_to_character) {
  const CharacterRig& rig = *rig_;
  const RigProfile& prof = rig.profile();
  const ChainRuntime* arm = rig.aim_arm();
  const uint32_t arm_index = static_cast<uint32_t>(rig.legs().size());
  // The gun first, where the simulation has it; then the hand that holds it.
  const GunPose gun = ComputeGunPose(in.root_position, in.yaw, in.aim_point);
  const glm::mat3 to_character_linear(world_to_character);
  const glm::vec3 muzzle = glm::vec3(world_to_character * glm::vec4(gun.muzzle, 1.0f));
  const glm::vec3 forward = glm::normalize(to_character_linear * gun.forward);
  const glm::vec3 gun_up = glm::normalize(to_character_linear * gun.up);

  const SocketProfile& mz = prof.muzzle;
  const int hand = arm->joints.back();
  const glm::mat4& rest_hand = rig.rest_character()[hand];
  const glm::mat4& rest_mz = rig.rest_character()[mz.joint];
  const glm::vec3 rest_forward = glm::normalize(glm::mat3(rest_mz) * mz.forward);
  const glm::vec3 rest_offset =
      glm::vec3(rest_mz * glm::vec4(mz.offset, 1.0f)) - Translation(rest_hand);
  const glm::vec3 up(0, 1, 0);
  glm::vec3 rest_up = up - rest_forward * glm::dot(up, rest_forward);
  rest_up = glm::length(rest_up) > 1e-4f ? glm::normalize(rest_up) : glm::vec3(0, 0, 1);
  // Rotation taking the gun's rest frame onto the simulation's gun.
  const glm::mat3 hand_rot = BasisRotation(rest_forward, rest_up, forward, gun_up);
  const glm::vec3 hand_target = muzzle - hand_rot * rest_offset;
  SolveChain(*arm, hand_target, kEndExplicit, &hand_rot, arm_index);
  // The hand holds the gun where the gun is, even where the arm falls short of it.
  glm::mat4& h = joint_character_[hand];
  debug_.aim_hand_gap_m = glm::length(Translation(h) - hand_target);
  h = glm::mat4(hand_rot * glm::mat3(rest_hand));
  h[3] = glm::vec4(hand_target, 1.0f);

  const ChainRuntime* support = rig.support_arm();
  if (!support) return;
  const SocketProfile& grip = prof.support_grip;
  const glm::vec3 target = glm::vec3(Global(grip.joint) * glm::vec4(grip.offset, 1.0f));
  const int parent = rig.skeleton().parents[support->joints.front()];
  const glm::mat4 parent_g = parent >= 0 ? Global(parent) : prof.model_to_character;
  const glm::vec3 root = Translation(parent_g * rig.skeleton().rest_local[support->joints.front()]);
  // A hand that cannot reach lets go and hangs at rest, as a person's would, rather than
  // stretching; it takes hold again once the grip is comfortably within reach.
  const float distance = glm::length(target - root);
  if (support_held_ && distance > support->length * 0.999f) support_held_ = false;
  if (!support_held_ && distance < support->length * 0.97f) support_held_ = true;
  if (!support_held_) return;
  SolveChain(*support, target, kEndInherit, nullptr, arm_index + 1);
  debug_.support_held = true;
  debug_.grip_error_m = glm::length(Translation(joint_character_[support->joints.back()]) - target);
}

bool CharacterAnimator::Update(const AnimateInput& in) {
  if (!in.Validate()) return false;
  const CharacterRig& rig = *rig_;
  const RigProfile& prof = rig.profile();
  debug_.ik_iterations = 0;
  debug_.support_held = false;
  debug_.grip_error_m = 0.0f;
  debug_.aim_hand_gap_m = 0.0f;

  GaitJob gait;
  gait.profile = &prof.gait;
  gait.legs = rig.gait_legs();
  gait.feet = feet_;
  gait.body_offset = &body_offset_;
  gait.initialized = &gait_initialized_;
  gait.root = in.root_position;
  gait.yaw = in.yaw;
  gait.velocity = in.velocity;
  gait.dt = in.dt;
  gait.world = in.world;
  if (!gait.Run()) return false;

  character_to_world_ =
      glm::translate(glm::mat4(1.0f), in.root_position + glm::vec3(0.0f, body_offset_, 0.0f)) *
      glm::rotate(glm::mat4(1.0f), in.yaw, glm::vec3(0, 1, 0));
  const glm::mat4 world_to_character = glm::inverse(character_to_world_);
  auto to_character = [&](const glm::vec3& w) {
    return glm::vec3(world_to_character * glm::vec4(w, 1.0f));
  };
  std::fill(computed_.begin(), computed_.end(), 0);
  const glm::vec3 aim = to_character(in.aim_point);

  // The spine takes its share of the aim before the arms, carrying the shoulders round; the
  // head turns the rest of the way.
  float spine_share = 0.0f;
  if (prof.has_spine && in.aim) spine_share = PoseTurn(prof.spine, aim, 0.0f);
  if (prof.has_look) {
    PoseTurn(prof.look, in.aim ? aim : glm::vec3(0.0f, 1.5f, 10.0f), spine_share);
  }

  uint32_t chain_index = 0;
  for (size_t i = 0; i < rig.legs().size(); ++i) {
    // The foot turns to the ground under it (its toe, a child, turns with it).
    const glm::mat3 tilt = FootTilt(feet_[i].normal, in.yaw, prof.gait.foot_max_tilt);
    // The ground the foot stands on (or, swinging, the higher of the ground it left and the ground
    // it lands on, so a knee swinging forward over a step clears its nose), as a plane the knee
    // and hock stay above.
    const FootState& f = feet_[i];
    const GaitLeg& leg = rig.gait_legs()[i];
    glm::vec3 ground = f.position - glm::vec3(0.0f, leg.home.y, 0.0f);
    glm::vec3 normal = f.normal;
    if (f.phase == FootPhase::kSwing) {
      ground.y = std::max(f.swing_from.y, f.swing_to.y) - leg.home.y;
      normal = glm::vec3(0.0f, 1.0f, 0.0f);
    }
    const glm::vec3 n_char = glm::mat3(world_to_character) * normal;
    const glm::vec3 ground_char = to_character(ground);
    const glm::vec4 floor(n_char, -glm::dot(n_char, ground_char));
    const bool planted = f.phase == FootPhase::kPlanted;
    SolveChain(rig.legs()[i], to_character(f.position), kEndExplicit, &tilt, chain_index, &floor,
               prof.gait.swing_clearance, in.world, planted);
    glm::vec3 stop;
    if (!planted && in.world && FreeEndStop(*in.world, chain_index, leg.home.y, &stop)) {
      // A foot in the air whose leg still passes into the level (its end beyond a step's
      // corner, which the inner joints were held off): it stops short of the face.
      SolveChain(rig.legs()[i], to_character(stop), kEndExplicit, &tilt, chain_index, &floor,
                 prof.gait.swing_clearance, in.world, false);
    }
    ++chain_index;
  }

  chain_index = static_cast<uint32_t>(rig.legs().size());
  if (rig.aim_arm() && in.aim && prof.has_muzzle) PoseGunArms(in, world_to_character);
  chain_index += (rig.aim_arm() ? 1 : 0) + (rig.support_arm() ? 1 : 0);

  if (const ChainRuntime* tail = rig.tail()) {
    // The tail's particles live in the world; the body carries their rest shape: the character's
    // placement times the tail parent's turn from its rest (rest character space -> world).
    const int parent = rig.skeleton().parents[tail->joints.front()];
    glm::mat4 body = character_to_world_;
    if (parent >= 0) body = body * Global(parent) * glm::inverse(rig.rest_character()[parent]);
    const size_t m = tail->joints.size();
    glm::vec3 rest[kMaxTailJoints];
    for (size_t i = 0; i < m; ++i)
      rest[i] = Translation(rig.rest_character()[tail->joints[i]]);
    glm::vec3* p = scratch_.data();
    TailJob job;
    job.profile = &prof.tail;
    job.state = &tail_state_;
    job.rest = std::span<const glm::vec3>(rest, m);
    job.body = body;
    job.world = in.world;
    job.floor_height = in.root_position.y;
    job.dt = in.dt;
    job.out = std::span<glm::vec3>(p, m);
    if (job.Run()) {
      ChainDebug& dbg = debug_.chains[chain_index];
      // The debug target: where the rest shape puts the tip, world metres.
      dbg.target = glm::vec3(body * glm::vec4(rest[m - 1], 1.0f));
      for (size_t i = 0; i < m; ++i) {
        debug_.points[dbg.first_point + i] = p[i];
        p[i] = to_character(p[i]);
      }
      PoseChain(*tail, p, kEndInherit, nullptr);
    }
    ++chain_index;
  }

  for (int j : rig.skeleton().order)
    Global(j);
  const std::vector<glm::mat4>& inverse_bind = rig.skeleton().inverse_bind;
  for (size_t j = 0; j < joint_character_.size(); ++j) {
    joint_world_[j] = character_to_world_ * joint_character_[j];
    skinning_[j] = joint_world_[j] * inverse_bind[j];
  }
  for (size_t i = 0; i < rig.legs().size(); ++i) {
    debug_.feet[i] = Translation(joint_world_[rig.legs()[i].joints.back()]);
  }

  if (prof.has_muzzle) {
    const SocketProfile& mz = prof.muzzle;
    const glm::mat4& g = joint_world_[mz.joint];
    const glm::vec3 pos = glm::vec3(g * glm::vec4(mz.offset, 1.0f));
    const glm::vec3 fwd = glm::normalize(glm::mat3(g) * mz.forward);
    glm::vec3 right = glm::cross(glm::vec3(0, 1, 0), fwd);
    right = glm::length(right) > 1e-4f ? glm::normalize(right) : glm::vec3(1, 0, 0);
    const glm::vec3 up = glm::cross(fwd, right);
    muzzle_world_ =
        glm::mat4(glm::vec4(right, 0), glm::vec4(up, 0), glm::vec4(fwd, 0), glm::vec4(pos, 1));
    // Against the simulation's barrel, which the shot follows: an aim point beyond the mount's
    // limits (behind the player, under its feet) is clamped there by design, not an error.
    const GunPose gun = ComputeGunPose(in.root_position, in.yaw, in.aim_point);
    debug_.aim_error_rad = std::acos(std::clamp(glm::dot(fwd, gun.forward), -1.0f, 1.0f));
  }
  return true;
}

float MaxRollError(const CharacterRig& rig, std::span<const glm::mat4> pose) {
  const std::span<const glm::mat3> rest_inv = rig.rest_linear_inverse();
  float worst = 0.0f;
  for (const ChainRuntime* c : rig.chains()) {
    const int root_parent = rig.skeleton().parents[c->joints.front()];
    for (size_t i = 0; i + 1 < c->joints.size(); ++i) {
      const int j = c->joints[i];
      const int parent = i == 0 ? root_parent : c->joints[i - 1];
      const glm::mat3 delta = glm::mat3(pose[j]) * rest_inv[j];
      const glm::mat3 parent_delta =
          parent >= 0 ? glm::mat3(pose[parent]) * rest_inv[parent] : glm::mat3(1.0f);
      const glm::vec3 d = glm::vec3(pose[c->joints[i + 1]][3]) - glm::vec3(pose[j][3]);
      if (glm::length(d) < 1e-6f) continue;
      const glm::vec3 dir = glm::normalize(d);
      const glm::vec3 carried = parent_delta * c->rest_normals[i];
      const glm::vec3 wanted = carried - dir * glm::dot(carried, dir);
      if (glm::length(wanted) < 1e-3f) continue;
      const glm::vec3 actual = glm::normalize(delta * c->rest_normals[i]);
      const float cosine = std::clamp(glm::dot(actual, glm::normalize(wanted)), -1.0f, 1.0f);
      worst = std::max(worst, std::acos(cosine));
    }
  }
  return worst;
}

}  // namespace howl
