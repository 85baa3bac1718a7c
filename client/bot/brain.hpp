// A bot's decisions for one tick: where to walk, where to aim, whether to fire.
#pragma once

#include <cstdint>
#include <random>

#include <glm/vec3.hpp>

#include "client/core/session.hpp"

namespace howl {

class CollisionWorld;
struct Level;

struct BotCommand {
  float forward = 0.0f;  // [-1, 1] relative to yaw
  float right = 0.0f;
  float yaw = 0.0f;  // radians
  glm::vec3 aim_point{0.0f};
  bool fire = false;
};

class BotBrain {
 public:
  BotBrain() = default;
  BotBrain(const CollisionWorld* world, const Level* level, uint32_t seed);

  // `view` is the session's sample for this tick (local player first), `self` the predicted
  // movement state, `dt` the tick length in seconds.
  BotCommand Think(const WorldView& view, const MoveState& self, bool can_fire, float dt);

 private:
  void PickGoal(const glm::vec3& from);

  const CollisionWorld* world_ = nullptr;
  const Level* level_ = nullptr;
  std::mt19937 rng_;
  glm::vec3 goal_{0.0f};
  bool has_goal_ = false;
  float goal_time_ = 0.0f;        // seconds spent on the current goal
  glm::vec3 progress_pos_{0.0f};  // where we were at the last progress check
  float progress_timer_ = 0.0f;
  float wander_time_ = 0.0f;  // seconds left walking in a random direction after being stuck
  float wander_yaw_ = 0.0f;
  int target_ = -1;  // target index being shot at
  float yaw_ = 0.0f;
};

}  // namespace howl
