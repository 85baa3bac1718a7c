#include "client/app/offline_game.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "common/sim/hitscan.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl {

namespace {

constexpr double kRoundEndPause_s = 5.0;  // scoreboard time before targets reset
constexpr float kLaserLife_s = 0.3f;

const char* const kBotNames[] = {"Fenrir", "Akela",   "Ghost",  "Lobo", "Raksha", "Sköll",
                                 "Hati",   "Nymeria", "Blaidd", "Varg", "Ulf",    "Luna"};

float YawTo(const glm::vec3& from, const glm::vec3& to) {
  return std::atan2(to.x - from.x, to.z - from.z);  // matches YawForward: 0 faces +Z
}

}  // namespace

OfflineGame::OfflineGame(const Level& level, const CollisionWorld& world,
                         const OfflineGameConfig& config)
    : level_(level), world_(world), config_(config), rng_(config.seed) {
  const int count = 1 + std::max(config.bots, 0);
  for (const SpawnPoint& s : level.spawns)
    waypoints_.push_back(s.position);
  // Ground points below each target give the bots reasons to cross stairs and ramps.
  for (const TargetSpec& t : level.targets) {
    RayHit hit;
    if (world.Raycast(t.position, glm::vec3(0, -1, 0), 50.0f, &hit))
      waypoints_.push_back(hit.point);
  }
  if (waypoints_.empty()) waypoints_.push_back(glm::vec3(0.0f));
  for (int i = 0; i < count; ++i) {
    Actor a;
    const size_t spawn_index = level.spawns.empty() ? 0 : i % level.spawns.size();
    if (!level.spawns.empty()) {
      a.move.position = level.spawns[spawn_index].position;
      a.yaw = level.spawns[spawn_index].yaw;
    }
    // Players sharing a spawn stand a little apart.
    a.move.position +=
        YawRight(a.yaw) * (0.9f * static_cast<float>(i / std::max<size_t>(level.spawns.size(), 1)));
    a.waypoint = (static_cast<size_t>(i) * 3 + 1) % waypoints_.size();
    a.next_fire_s = 0.6 + 0.45 * i;
    actors_.push_back(a);
    GamePlayer p;
    p.id = static_cast<uint32_t>(i);
    p.name = i == 0 ? config.player_name : kBotNames[(i - 1) % std::size(kBotNames)];
    p.is_local = i == 0;
    view_.players.push_back(p);
  }
  for (const TargetSpec& t : level.targets)
    view_.targets.push_back({t.position, t.radius, false});
  view_.round.targets_left = static_cast<int>(view_.targets.size());
  view_.net.status = "offline match (no server)";
}

void OfflineGame::Update(const PlayerCommand& command, double dt_s) {
  if (command.fire) pending_fire_ = true;
  accumulator_s_ += std::min(dt_s, 0.25);
  PlayerCommand c = command;
  while (accumulator_s_ >= params_.tick_dt) {
    accumulator_s_ -= params_.tick_dt;
    c.fire = pending_fire_;
    pending_fire_ = false;
    Tick(c);
  }
  // Lasers age in real frame time so they fade smoothly.
  for (GameLaser& l : view_.lasers)
    l.age_s += static_cast<float>(dt_s);
  std::erase_if(view_.lasers, [](const GameLaser& l) { return l.age_s > kLaserLife_s; });
}

void OfflineGame::BotThink(size_t index, PlayerCommand* command) {
  Actor& a = actors_[index];
  glm::vec3 goal = waypoints_[a.waypoint];
  glm::vec3 flat = goal - a.move.position;
  flat.y = 0.0f;
  if (glm::length(flat) < 0.8f) {
    a.waypoint = std::uniform_int_distribution<size_t>(0, waypoints_.size() - 1)(rng_);
    goal = waypoints_[a.waypoint];
  }
  command->yaw = YawTo(a.move.position, goal);
  command->forward = 0.75f;
  command->right = 0.0f;
  command->fire = false;
  // Aim at the nearest inactive target; fall back to straight ahead.
  float best = 1e9f;
  command->aim_point = a.move.position + YawForward(command->yaw) * 10.0f + glm::vec3(0, 1.2f, 0);
  for (const GameTarget& t : view_.targets) {
    const float d = glm::length(t.position - a.move.position);
    if (!t.active && d < best) {
      best = d;
      command->aim_point = t.position;
    }
  }
  if (view_.time_s >= a.next_fire_s) {
    command->fire = true;
    a.next_fire_s = view_.time_s + config_.bot_fire_interval_s;
  }
}

void OfflineGame::Tick(const PlayerCommand& local) {
  view_.time_s += params_.tick_dt;
  for (size_t i = 0; i < view_.targets.size(); ++i) {
    view_.targets[i].position = TargetPositionAt(level_.targets[i], view_.time_s);
  }
  for (size_t i = 0; i < actors_.size(); ++i) {
    PlayerCommand c = local;
    if (i > 0) BotThink(i, &c);
    Actor& a = actors_[i];
    MoveInput in;
    in.forward = c.forward;
    in.right = c.right;
    in.yaw = c.yaw;
    SimulateMove(world_, params_, in, &a.move);
    // Fell out of the arena: back to a spawn.
    if (a.move.position.y < level_.bounds_min.y - 10.0f && !level_.spawns.empty()) {
      a.move = MoveState{};
      a.move.position = level_.spawns[i % level_.spawns.size()].position;
    }
    a.yaw = c.yaw;
    GamePlayer& p = view_.players[i];
    p.feet = a.move.position;
    p.velocity = a.move.velocity;
    p.yaw = a.yaw;
    p.aim_point = c.aim_point;
    if (c.fire) Fire(i, c.aim_point);
  }
  if (view_.round.phase == GameRound::Phase::kEnded) {
    end_countdown_s_ -= params_.tick_dt;
    view_.round.countdown_s = static_cast<float>(std::max(end_countdown_s_, 0.0));
    if (end_countdown_s_ <= 0.0) {
      for (GameTarget& t : view_.targets)
        t.active = false;
      view_.round.phase = GameRound::Phase::kPlaying;
      view_.round.number += 1;
      view_.round.targets_left = static_cast<int>(view_.targets.size());
      view_.round.countdown_s = 0.0f;
    }
  }
}

void OfflineGame::Fire(size_t shooter, const glm::vec3& aim_point) {
  const GamePlayer& p = view_.players[shooter];
  const glm::vec3 origin = MuzzlePosition(p.feet, p.yaw);
  std::vector<ShotTarget> targets;
  for (const GameTarget& t : view_.targets)
    targets.push_back({t.position, t.radius});
  std::vector<ShotPlayer> players;
  for (const GamePlayer& o : view_.players) {
    if (o.id != p.id) players.push_back({static_cast<uint8_t>(o.id), o.feet});
  }
  ShotResult result;
  if (!ResolveShot(world_, params_, origin, aim_point, targets, players, &result)) return;
  view_.lasers.push_back({p.id, origin, result.end, 0.0f, result.hit != HitKind::kNothing});
  if (result.hit == HitKind::kTarget && result.index < view_.targets.size() &&
      view_.round.phase == GameRound::Phase::kPlaying) {
    GameTarget& t = view_.targets[result.index];
    if (!t.active) {
      t.active = true;
      view_.players[shooter].score += 1;
      view_.round.targets_left -= 1;
      if (view_.round.targets_left <= 0) {
        view_.round.phase = GameRound::Phase::kEnded;
        end_countdown_s_ = kRoundEndPause_s;
      }
    }
  }
}

}  // namespace howl
