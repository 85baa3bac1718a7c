// A local match without a server: the player plus scripted bots walking between waypoints with
// the shared movement code and shooting at targets with the shared hit-scan. Used when the
// network session is not available, and as a deterministic scene for screenshots.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "client/app/game_view.hpp"
#include "common/sim/movement.hpp"

namespace howl {

struct Level;
class CollisionWorld;

struct OfflineGameConfig {
  std::string player_name = "player";
  int bots = 3;
  double bot_fire_interval_s = 1.4;  // seconds between a bot's shots
  uint32_t seed = 7;
};

class OfflineGame : public Game {
 public:
  OfflineGame(const Level& level, const CollisionWorld& world, const OfflineGameConfig& config);
  void Update(const PlayerCommand& command, double dt_s) override;
  const GameView& view() const override { return view_; }

 private:
  struct Actor {
    MoveState move;
    float yaw = 0.0f;
    size_t waypoint = 0;
    double next_fire_s = 0.0;
  };
  void Tick(const PlayerCommand& command);
  void Fire(size_t shooter, const glm::vec3& aim_point);
  void BotThink(size_t index, PlayerCommand* command);

  const Level& level_;
  const CollisionWorld& world_;
  OfflineGameConfig config_;
  MoveParams params_;
  std::vector<Actor> actors_;         // 0 is the local player
  std::vector<glm::vec3> waypoints_;  // feet positions bots walk between
  GameView view_;
  double accumulator_s_ = 0.0;
  double end_countdown_s_ = 0.0;
  bool pending_fire_ = false;
  std::mt19937 rng_;
};

}  // namespace howl
