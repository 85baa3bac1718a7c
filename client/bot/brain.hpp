// A bot's decisions for one tick: where to walk, where to aim, whether to fire.
#pragma once

#include <cstdint>
#include <random>

#include <glm/vec3.hpp>

#include "client/core/session.hpp"

namespace howl {

class CollisionWorld;
struct Level;

// The skill level the bots play at unless told otherwise: a round of three such bots (and an
// idle player) lasts one to two minutes, so a human finds targets left to hit.
inline constexpr float kDefaultBotSkill = 0.5f;

// How a bot of one skill level (0 to 1) sees, turns and shoots. Aim errors are angles of the
// aim direction from the gun's pivot, in yaw and pitch, radians.
struct BotSkill {
  float reaction_s = 0.0f;       // seconds from choosing a target to the first shot at it
  float turn_rate = 0.0f;        // radians per second, the most the aim turns in yaw or pitch
  float aim_gain = 0.0f;         // per second: the aim closes this fraction of its gap each second
  float acquire_error = 0.0f;    // radians, standard deviation per axis, drawn on choosing
  float error_decay_s = 0.0f;    // seconds for the drawn error to fall by a factor of e
  float error_floor = 0.0f;      // radians, standard deviation per axis of the steady wobble
  float shot_interval_s = 0.0f;  // mean seconds between own shots; the server cooldown also holds
  float settle = 0.0f;           // fires once the aim is this many target radii from its goal
  float nearest_chance = 0.0f;   // chance of choosing the nearest visible target, not another
  float view_half_angle = 0.0f;  // radians either side of the aim a target is noticed in

  // `skill` is clamped to [0, 1] (not finite: the default); 1 reacts in under 0.2 s and hits
  // about nine shots in ten.
  static BotSkill FromLevel(float skill);
};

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
  // All the brain's choices (goals, targets, aim errors) come from `seed`.
  BotBrain(const CollisionWorld* world, const Level* level, uint32_t seed,
           float skill = kDefaultBotSkill);

  // `view` is the session's sample for this tick (local player first), `self` the predicted
  // movement state, `can_fire` whether a shot this tick would go out, `dt` the tick length in
  // seconds. The command's aim point is where the bot really aims, error included, so the
  // server's shot and the client's own hit-scan follow the same ray.
  BotCommand Think(const WorldView& view, const MoveState& self, bool can_fire, float dt);

 private:
  void PickGoal(const WorldView& view, const glm::vec3& from);
  // The inactive target the bot turns to: keeps the current one while it can be shot at,
  // else chooses among those in view; -1 for none.
  int ChooseTarget(const WorldView& view, const glm::vec3& feet, float dt);
  bool MuzzleSees(const WorldView& view, size_t target, const glm::vec3& feet) const;
  float TargetRadius(size_t target) const;
  float Uniform();  // [0, 1)
  float Normal();   // standard normal

  const CollisionWorld* world_ = nullptr;
  const Level* level_ = nullptr;
  BotSkill skill_;
  std::mt19937 rng_;
  glm::vec3 goal_{0.0f};
  bool has_goal_ = false;
  float goal_time_ = 0.0f;        // seconds spent on the current goal
  glm::vec3 progress_pos_{0.0f};  // where we were at the last progress check
  float progress_timer_ = 0.0f;
  float wander_time_ = 0.0f;  // seconds left walking in a random direction after being stuck
  float wander_yaw_ = 0.0f;

  int target_ = -1;               // target index being aimed at
  float unseen_s_ = 0.0f;         // seconds the muzzle has not seen the target
  float reaction_left_s_ = 0.0f;  // seconds before the first shot at the target may go
  float next_shot_s_ = 0.0f;      // seconds before the next shot may go
  // The aim error, radians in yaw and pitch: drawn on choosing a target and decaying (acquire),
  // plus a wobble that wanders about zero with the skill's floor as its spread.
  float acquire_yaw_ = 0.0f, acquire_pitch_ = 0.0f;
  float wobble_yaw_ = 0.0f, wobble_pitch_ = 0.0f;
  float aim_yaw_ = 0.0f;     // radians, the body's facing and the aim's yaw (they turn together)
  float aim_pitch_ = 0.0f;   // radians, up positive, of the aim direction from the gun's pivot
  float scan_phase_ = 0.0f;  // radians, of the side-to-side sweep while no target is chosen
  bool aim_started_ = false;
};

}  // namespace howl
