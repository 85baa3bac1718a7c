#include "client/bot/brain.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "common/sim/hitscan.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kDeg = kPi / 180.0f;
// Seconds the wobble takes to forget where it was: a slow sway, not a per-tick tremor.
constexpr float kWobbleCorrelation_s = 0.5f;
// Seconds a chosen target may stay out of the muzzle's sight before the bot gives it up.
constexpr float kLoseSight_s = 0.5f;
// A bot without a target sweeps its view this far either side of its walk, radians, once in
// this many seconds.
constexpr float kScanHalfAngle = 70.0f * kDeg;
constexpr float kScanPeriod_s = 5.0f;
// Metres ahead of the gun's pivot the bot aims at when it has no target.
constexpr float kIdleAimDistance = 20.0f;

float YawTowards(const glm::vec3& dir) {
  return std::atan2(dir.x, dir.z);
}

float WrapAngle(float a) {
  return std::remainder(a, 2.0f * kPi);
}

float Lerp(float a, float b, float t) {
  return a + (b - a) * t;
}

// Moves `angle` toward `goal` (radians): a fraction of the gap each tick, at most `max_step`.
float TurnToward(float angle, float goal, float fraction, float max_step) {
  const float gap = WrapAngle(goal - angle);
  return angle + std::clamp(gap * fraction, -max_step, max_step);
}

glm::vec3 AimDirection(float yaw, float pitch) {
  return glm::vec3(std::sin(yaw) * std::cos(pitch), std::sin(pitch),
                   std::cos(yaw) * std::cos(pitch));
}

}  // namespace

BotSkill BotSkill::FromLevel(float skill) {
  const float s = std::isfinite(skill) ? std::clamp(skill, 0.0f, 1.0f) : kDefaultBotSkill;
  // Each figure at skill 0, 0.5 and 1, piecewise linear between. The middle column sets the
  // default bots' pace: three of them clear the ten targets in one to two minutes.
  struct Row {
    float at0, at_half, at1;
    float At(float x) const {
      return x < 0.5f ? Lerp(at0, at_half, 2.0f * x) : Lerp(at_half, at1, 2.0f * x - 1.0f);
    }
  };
  constexpr Row kReaction_s{1.6f, 0.8f, 0.18f};
  constexpr Row kTurnRate_deg_per_s{60.0f, 180.0f, 720.0f};
  constexpr Row kAimGain_per_s{3.0f, 6.0f, 20.0f};
  constexpr Row kAcquireError_deg{15.0f, 8.0f, 1.0f};
  constexpr Row kErrorDecay_s{2.5f, 1.3f, 0.15f};
  constexpr Row kErrorFloor_deg{5.5f, 2.4f, 0.15f};
  constexpr Row kShotInterval_s{6.0f, 3.5f, 0.1f};
  constexpr Row kSettle_radii{3.0f, 1.8f, 1.0f};
  constexpr Row kNearestChance{0.3f, 0.6f, 0.9f};
  constexpr Row kViewHalfAngle_deg{40.0f, 55.0f, 70.0f};
  BotSkill k;
  k.reaction_s = kReaction_s.At(s);
  k.turn_rate = kTurnRate_deg_per_s.At(s) * kDeg;
  k.aim_gain = kAimGain_per_s.At(s);
  k.acquire_error = kAcquireError_deg.At(s) * kDeg;
  k.error_decay_s = kErrorDecay_s.At(s);
  k.error_floor = kErrorFloor_deg.At(s) * kDeg;
  k.shot_interval_s = kShotInterval_s.At(s);
  k.settle = kSettle_radii.At(s);
  k.nearest_chance = kNearestChance.At(s);
  k.view_half_angle = kViewHalfAngle_deg.At(s) * kDeg;
  return k;
}

BotBrain::BotBrain(const CollisionWorld* world, const Level* level, uint32_t seed, float skill)
    : world_(world), level_(level), skill_(BotSkill::FromLevel(skill)), rng_(seed) {}

float BotBrain::Uniform() {
  // 24 bits of the generator's output, so the value is the same with every standard library.
  return static_cast<float>(rng_() >> 8) * (1.0f / 16777216.0f);
}

float BotBrain::Normal() {
  // Box-Muller; 1 - u keeps the logarithm's argument in (0, 1].
  const float u = 1.0f - Uniform();
  const float v = Uniform();
  return std::sqrt(-2.0f * std::log(u)) * std::cos(2.0f * kPi * v);
}

void BotBrain::PickGoal(const WorldView& view, const glm::vec3& from) {
  // Goals are under the targets still to hit and at the spawn points: walking to them crosses
  // the stairs, ramps, platform and ledge of the arena, and toward what is left to shoot.
  const size_t n_targets = level_->targets.size();
  const size_t n = n_targets + level_->spawns.size();
  if (n == 0) return;
  for (int attempt = 0; attempt < 8; ++attempt) {
    const size_t pick = std::uniform_int_distribution<size_t>(0, n - 1)(rng_);
    if (pick < n_targets && pick < view.targets.size() && view.targets[pick].active) continue;
    goal_ = pick < n_targets ? level_->targets[pick].position
                             : level_->spawns[pick - n_targets].position;
    const glm::vec3 d = goal_ - from;
    if (d.x * d.x + d.z * d.z > 9.0f) break;
  }
  has_goal_ = true;
  goal_time_ = 0.0f;
}

float BotBrain::TargetRadius(size_t target) const {
  return target < level_->targets.size() ? level_->targets[target].radius
                                         : TargetSpec::kDefaultTargetRadius;
}

bool BotBrain::MuzzleSees(const WorldView& view, size_t target, const glm::vec3& feet) const {
  // The muzzle as it will be once the bot faces the target and aims at it.
  const glm::vec3 t = view.targets[target].position;
  const glm::vec3 muzzle = ComputeGunPose(feet, YawTowards(t - feet), t).muzzle;
  const glm::vec3 d = t - muzzle;
  const float dist = glm::length(d);
  if (dist < 1e-3f || dist >= kShotRange) return false;
  RayHit hit;
  return !world_->Raycast(muzzle, d / dist, dist - TargetRadius(target), &hit);
}

int BotBrain::ChooseTarget(const WorldView& view, const glm::vec3& feet, float dt) {
  if (target_ >= 0 && static_cast<size_t>(target_) < view.targets.size() &&
      !view.targets[static_cast<size_t>(target_)].active) {
    unseen_s_ = MuzzleSees(view, static_cast<size_t>(target_), feet) ? 0.0f : unseen_s_ + dt;
    if (unseen_s_ < kLoseSight_s) return target_;
  }
  // Candidates: inactive, in the muzzle's sight, and within the view around the aim's yaw.
  int nearest = -1;
  float nearest_dist = kShotRange;
  int candidates[32];
  int n = 0;
  for (size_t i = 0; i < view.targets.size(); ++i) {
    if (view.targets[i].active) continue;
    const glm::vec3 d = view.targets[i].position - feet;
    if (std::fabs(WrapAngle(YawTowards(d) - aim_yaw_)) > skill_.view_half_angle) continue;
    if (!MuzzleSees(view, i, feet)) continue;
    if (n < 32) candidates[n++] = static_cast<int>(i);
    const float dist = glm::length(d);
    if (dist < nearest_dist) {
      nearest = static_cast<int>(i);
      nearest_dist = dist;
    }
  }
  int pick = nearest;
  if (n > 1 && Uniform() >= skill_.nearest_chance) {
    // Another one in view: the one under the eye is not always the nearest.
    const int other = std::min(static_cast<int>(Uniform() * static_cast<float>(n - 1)), n - 2);
    pick = candidates[other] == nearest ? candidates[n - 1] : candidates[other];
  }
  if (pick != target_ && pick >= 0) {
    // A new target costs a reaction and a fresh error, however good the last aim was.
    reaction_left_s_ = skill_.reaction_s * Lerp(0.75f, 1.35f, Uniform());
    acquire_yaw_ = skill_.acquire_error * Normal();
    acquire_pitch_ = skill_.acquire_error * Normal();
  }
  target_ = pick;
  unseen_s_ = 0.0f;
  return target_;
}

BotCommand BotBrain::Think(const WorldView& view, const MoveState& self, bool can_fire, float dt) {
  BotCommand cmd;
  const glm::vec3 pos = self.position;
  if (!has_goal_) {
    PickGoal(view, pos);
    progress_pos_ = pos;
  }

  // Walking: toward the goal; if no progress for 1.5 s, wander a random way for a second.
  goal_time_ += dt;
  progress_timer_ += dt;
  if (progress_timer_ > 1.5f) {
    const glm::vec3 moved = pos - progress_pos_;
    if (moved.x * moved.x + moved.z * moved.z < 0.25f && wander_time_ <= 0.0f) {
      wander_time_ = 1.0f;
      wander_yaw_ =
          std::uniform_real_distribution<float>(0.0f, 2.0f * std::numbers::pi_v<float>)(rng_);
    }
    progress_pos_ = pos;
    progress_timer_ = 0.0f;
  }
  glm::vec3 to_goal = goal_ - pos;
  to_goal.y = 0.0f;
  if (glm::length(to_goal) < 1.5f || goal_time_ > 20.0f) {
    PickGoal(view, pos);
    to_goal = goal_ - pos;
    to_goal.y = 0.0f;
  }
  glm::vec3 walk_dir = glm::length(to_goal) > 1e-3f ? glm::normalize(to_goal) : glm::vec3(0.0f);
  if (wander_time_ > 0.0f) {
    wander_time_ -= dt;
    walk_dir = YawForward(wander_yaw_);
  }

  if (!aim_started_) {
    aim_yaw_ = glm::length(walk_dir) > 0.0f ? YawTowards(walk_dir) : 0.0f;
    scan_phase_ = 2.0f * kPi * Uniform();
    aim_started_ = true;
  }
  // The aim error evolves every tick, target or not, so the random sequence does not depend on
  // what the bot sees.
  const float wobble_keep = 1.0f - dt / kWobbleCorrelation_s;
  const float wobble_kick = skill_.error_floor * std::sqrt(2.0f * dt / kWobbleCorrelation_s);
  wobble_yaw_ = wobble_yaw_ * wobble_keep + wobble_kick * Normal();
  wobble_pitch_ = wobble_pitch_ * wobble_keep + wobble_kick * Normal();
  const float acquire_keep = std::exp(-dt / skill_.error_decay_s);
  acquire_yaw_ *= acquire_keep;
  acquire_pitch_ *= acquire_keep;
  reaction_left_s_ = std::max(0.0f, reaction_left_s_ - dt);
  next_shot_s_ = std::max(0.0f, next_shot_s_ - dt);

  // Where the aim turns to: the chosen target's centre off by the error, or along the walk.
  const int target = ChooseTarget(view, pos, dt);
  // Without one it looks along its walk, sweeping from side to side to find the next.
  scan_phase_ += dt * 2.0f * kPi / kScanPeriod_s;
  float goal_yaw = (glm::length(walk_dir) > 0.0f ? YawTowards(walk_dir) : aim_yaw_) +
                   kScanHalfAngle * std::sin(scan_phase_);
  float goal_pitch = 0.0f;
  float aim_distance = kIdleAimDistance;
  float target_radius_rad = 0.0f;  // the target's angular radius seen from the pivot
  if (target >= 0) {
    const glm::vec3 t = view.targets[static_cast<size_t>(target)].position;
    const glm::vec3 pivot = ComputeGunPose(pos, aim_yaw_, pos).pivot;
    const glm::vec3 d = t - pivot;
    const float horizontal = std::sqrt(d.x * d.x + d.z * d.z);
    aim_distance = std::max(glm::length(d), 0.5f);
    target_radius_rad = std::atan2(TargetRadius(static_cast<size_t>(target)), aim_distance);
    goal_yaw = YawTowards(d) + acquire_yaw_ + wobble_yaw_;
    goal_pitch = std::atan2(d.y, horizontal) + acquire_pitch_ + wobble_pitch_;
  }
  const float fraction = std::min(1.0f, skill_.aim_gain * dt);
  const float max_step = skill_.turn_rate * dt;
  aim_yaw_ = WrapAngle(TurnToward(aim_yaw_, goal_yaw, fraction, max_step));
  aim_pitch_ = std::clamp(TurnToward(aim_pitch_, goal_pitch, fraction, max_step),
                          -kPlayerGunMount.max_pitch, kPlayerGunMount.max_pitch);

  // The aim point lies along the aim direction at the target's distance: a real point, so the
  // server's ray from the muzzle and the client's own hit-scan are the same ray.
  const glm::vec3 pivot = ComputeGunPose(pos, aim_yaw_, pos).pivot;
  cmd.aim_point = pivot + AimDirection(aim_yaw_, aim_pitch_) * aim_distance;
  cmd.yaw = aim_yaw_;

  if (target >= 0 && unseen_s_ == 0.0f && reaction_left_s_ <= 0.0f && next_shot_s_ <= 0.0f &&
      can_fire) {
    // The bot fires once its aim has settled on where it thinks the target is; it does not
    // know its own error.
    const float gap = std::hypot(WrapAngle(goal_yaw - aim_yaw_), goal_pitch - aim_pitch_);
    if (gap <= skill_.settle * target_radius_rad) {
      cmd.fire = true;
      next_shot_s_ = skill_.shot_interval_s * Lerp(0.75f, 1.25f, Uniform());
    }
  }
  cmd.forward = glm::dot(walk_dir, YawForward(aim_yaw_));
  cmd.right = glm::dot(walk_dir, YawRight(aim_yaw_));
  return cmd;
}

}  // namespace howl
