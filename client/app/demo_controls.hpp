// The player's controls while watching a demo: pause, speed (0.25x to 4x), seeking, and the
// camera: following one player (Tab picks the next) or free (F; WASD moves its focus across the
// arena, along the camera's facing, at walking pace).
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "client/app/game_view.hpp"

namespace howl {

struct InputState;
class NetworkGame;

class DemoControls {
 public:
  static constexpr double kSeekStep_s = 5.0;
  static constexpr float kFreeSpeed_mps = 6.0f;

  // This frame's keys; `camera_yaw` (radians) orients the free camera's moves.
  void Apply(const InputState& input, float camera_yaw, float dt_s, NetworkGame* game);
  // Where the camera looks from behind: the followed player's feet, or the free focus (world
  // metres). Follows the first player until Tab picks another; a followed player who left gives
  // way to the first one there.
  glm::vec3 Focus(const GameView& view);
  // The player the camera follows in `view` (as the last Focus() chose), or null when the
  // camera is free or nobody is there.
  const GamePlayer* Followed(const GameView& view) const;

 private:
  double speed_ = 1.0;
  bool paused_ = false;
  bool free_ = false;
  bool tab_ = false;  // Tab pressed this frame: Focus moves to the next player
  uint32_t followed_ = 0;
  bool following_any_ = false;
  glm::vec3 focus_{0.0f};
};

}  // namespace howl
