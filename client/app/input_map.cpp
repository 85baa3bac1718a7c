#include "client/app/input_map.hpp"

#include <cmath>

#include "common/sim/movement.hpp"

namespace howl {

namespace {

float Axis(const InputState& input, int positive, int negative) {
  return (input.KeyDown(positive) ? 1.0f : 0.0f) - (input.KeyDown(negative) ? 1.0f : 0.0f);
}

}  // namespace

ToggleKeys MapToggleKeys(const InputState& input, const KeyBindings& keys) {
  ToggleKeys t;
  t.menu = input.KeyPressed(kKeyEscape);
  t.debug_view = input.KeyPressed(keys.debug_view);
  t.net_graph = input.KeyPressed(keys.net_graph);
  t.swap_shoulder = input.KeyPressed(keys.swap_shoulder);
  t.fidelity = input.KeyPressed(keys.fidelity);
  return t;
}

PlayerCommand MapCommand(const InputState& input, const KeyBindings& keys, float camera_yaw,
                         bool keys_live, bool mouse_free) {
  PlayerCommand command;
  command.yaw = camera_yaw;
  if (keys_live) {
    command.forward = Axis(input, keys.forward, keys.back);
    command.right = Axis(input, keys.right, keys.left);
    command.fire = input.mouse_pressed[kMouseLeft] && mouse_free;
  }
  return command;
}

void FaceBody(float body_yaw, PlayerCommand* command) {
  glm::vec3 wish =
      YawForward(command->yaw) * command->forward + YawRight(command->yaw) * command->right;
  // The movement code takes each axis in -1..1: a diagonal is made unit before it is turned, so
  // no axis is cut off.
  const float len = std::sqrt(wish.x * wish.x + wish.z * wish.z);
  if (len > 1.0f) wish /= len;
  command->forward = wish.x * YawForward(body_yaw).x + wish.z * YawForward(body_yaw).z;
  command->right = wish.x * YawRight(body_yaw).x + wish.z * YawRight(body_yaw).z;
  command->yaw = body_yaw;
}

}  // namespace howl
