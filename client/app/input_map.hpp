// The player's keys and mouse, read through the settings' bindings: this frame's PlayerCommand
// and the keys that toggle the menu, the IK debug view and the net graph.
#pragma once

#include "client/app/game_view.hpp"
#include "client/app/platform.hpp"
#include "client/app/settings.hpp"

namespace howl {

// Toggle keys pressed this frame.
struct ToggleKeys {
  bool menu = false;           // Esc
  bool debug_view = false;     // keys.debug_view (F1)
  bool net_graph = false;      // keys.net_graph (F2)
  bool swap_shoulder = false;  // keys.swap_shoulder (Q)
  bool fidelity = false;       // keys.fidelity (F3)
};

ToggleKeys MapToggleKeys(const InputState& input, const KeyBindings& keys);

// The command from the movement keys and the left button. `camera_yaw` (radians about +Y) is
// the facing the keys move along. `keys_live` is false while the menu is open or a key binding
// waits for a key: the command then only faces. `mouse_free` is false while a menu owns the
// mouse: no fire. The aim point is left for the caller (it needs the camera's ray).
PlayerCommand MapCommand(const InputState& input, const KeyBindings& keys, float camera_yaw,
                         bool keys_live, bool mouse_free);

// Turns the body to `body_yaw` (radians) with the keys still moving along the camera: the
// movement axes are rotated into the new facing, so the world direction of travel is kept.
void FaceBody(float body_yaw, PlayerCommand* command);

}  // namespace howl
