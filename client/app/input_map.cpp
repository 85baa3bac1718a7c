#include "client/app/input_map.hpp"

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

}  // namespace howl
