#include "client/bot/brain.hpp"

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "common/sim/hitscan.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl {
namespace {

float YawTowards(const glm::vec3& dir) {
  return std::atan2(dir.x, dir.z);
}

}  // namespace

BotBrain::BotBrain(const CollisionWorld* world, const Level* level, uint32_t seed)
    : world_(world), level_(level), rng_(seed) {}

void BotBrain::PickGoal(const glm::vec3& from) {
  // Goals are under the targets and at the spawn points: walking to them crosses the stairs,
  // ramps, platform and ledge of the arena.
  const size_t n_targets = level_->targets.size();
  const size_t n = n_targets + level_->spawns.size();
  if (n == 0) return;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const size_t pick = std::uniform_int_distribution<size_t>(0, n - 1)(rng_);
    goal_ = pick < n_targets ? level_->targets[pick].position
                             : level_->spawns[pick - n_targets].position;
    const glm::vec3 d = goal_ - from;
    if (d.x * d.x + d.z * d.z > 9.0f) break;
  }
  has_goal_ = true;
  goal_time_ = 0.0f;
}

BotCommand BotBrain::Think(const WorldView& view, const MoveState& self, bool can_fire, float dt) {
  BotCommand cmd;
  const glm::vec3 pos = self.position;
  if (!has_goal_) {
    PickGoal(pos);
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
    PickGoal(pos);
    to_goal = goal_ - pos;
    to_goal.y = 0.0f;
  }
  glm::vec3 walk_dir = glm::length(to_goal) > 1e-3f ? glm::normalize(to_goal) : glm::vec3(0.0f);
  if (wander_time_ > 0.0f) {
    wander_time_ -= dt;
    walk_dir = YawForward(wander_yaw_);
  }

  // Aiming: the nearest inactive target the muzzle can see.
  int best = -1;
  float best_dist = kShotRange;
  for (size_t i = 0; i < view.targets.size(); ++i) {
    if (view.targets[i].active) continue;
    // The muzzle as it will be once the bot faces the target and aims at it.
    const glm::vec3 t = view.targets[i].position;
    const glm::vec3 muzzle = ComputeGunPose(pos, YawTowards(t - pos), t).muzzle;
    const glm::vec3 d = t - muzzle;
    const float dist = glm::length(d);
    if (dist < 1e-3f || dist >= best_dist) continue;
    RayHit hit;
    const float radius =
        i < level_->targets.size() ? level_->targets[i].radius : TargetSpec::kDefaultTargetRadius;
    if (world_->Raycast(muzzle, d / dist, dist - radius, &hit)) continue;
    best = static_cast<int>(i);
    best_dist = dist;
  }
  if (best >= 0) {
    const glm::vec3 target_pos = view.targets[static_cast<size_t>(best)].position;
    // Aim at the target where this client shows it: the server rewinds the world to that view
    // (lag compensation), so no lead is needed.
    target_ = best;
    cmd.aim_point = target_pos;
    const glm::vec3 look = cmd.aim_point - pos;
    yaw_ = YawTowards(look);
    // Fire only once the muzzle, which swings with yaw, is known to see the target.
    cmd.fire = can_fire;
  } else {
    target_ = -1;
    if (glm::length(walk_dir) > 0.0f) yaw_ = YawTowards(walk_dir);
    cmd.aim_point = ComputeGunPose(pos, yaw_, pos).pivot + YawForward(yaw_) * 20.0f;
  }
  cmd.yaw = yaw_;
  cmd.forward = glm::dot(walk_dir, YawForward(yaw_));
  cmd.right = glm::dot(walk_dir, YawRight(yaw_));
  return cmd;
}

}  // namespace howl
