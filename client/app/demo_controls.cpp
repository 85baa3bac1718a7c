#include "client/app/demo_controls.hpp"

#include <algorithm>
#include <cmath>

#include <GLFW/glfw3.h>

#include "client/app/network_game.hpp"
#include "client/app/platform.hpp"

namespace howl {

void DemoControls::Apply(const InputState& input, float camera_yaw, float dt_s, NetworkGame* game) {
  if (input.KeyPressed(GLFW_KEY_SPACE)) paused_ = !paused_;
  if (input.KeyPressed(GLFW_KEY_LEFT_BRACKET)) speed_ = std::max(0.25, speed_ / 2.0);
  if (input.KeyPressed(GLFW_KEY_RIGHT_BRACKET)) speed_ = std::min(4.0, speed_ * 2.0);
  game->SetPlayback(speed_, paused_);
  if (input.KeyPressed(GLFW_KEY_LEFT)) game->SeekDemo(game->DemoTime() - kSeekStep_s);
  if (input.KeyPressed(GLFW_KEY_RIGHT)) game->SeekDemo(game->DemoTime() + kSeekStep_s);
  if (input.KeyPressed(GLFW_KEY_HOME)) game->SeekDemo(0.0);
  if (input.KeyPressed(GLFW_KEY_F)) free_ = !free_;
  tab_ = input.KeyPressed(GLFW_KEY_TAB);
  if (tab_) free_ = false;
  if (!free_) return;
  // The camera looks along -forward from behind the focus; yaw 0 faces +Z.
  const glm::vec3 forward(std::sin(camera_yaw), 0.0f, std::cos(camera_yaw));
  const glm::vec3 right(-forward.z, 0.0f, forward.x);
  glm::vec3 move(0.0f);
  if (input.KeyDown(GLFW_KEY_W)) move += forward;
  if (input.KeyDown(GLFW_KEY_S)) move -= forward;
  if (input.KeyDown(GLFW_KEY_D)) move += right;
  if (input.KeyDown(GLFW_KEY_A)) move -= right;
  focus_ += move * kFreeSpeed_mps * dt_s;
}

const GamePlayer* DemoControls::Followed(const GameView& view) const {
  if (free_ || !following_any_) return nullptr;
  for (const GamePlayer& p : view.players) {
    if (p.id == followed_) return &p;
  }
  return nullptr;
}

glm::vec3 DemoControls::Focus(const GameView& view) {
  if (view.players.empty()) return focus_;
  auto at = std::find_if(view.players.begin(), view.players.end(),
                         [&](const GamePlayer& p) { return p.id == followed_; });
  if (!following_any_ || at == view.players.end()) {
    at = view.players.begin();
    following_any_ = true;
  } else if (tab_) {
    at = std::next(at) == view.players.end() ? view.players.begin() : std::next(at);
  }
  tab_ = false;
  followed_ = at->id;
  if (!free_) focus_ = at->feet;
  return focus_;
}

}  // namespace howl
