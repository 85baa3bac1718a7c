// The client's game loop: platform, game (local match or remote session), animation, camera,
// renderer and HUD, in update-then-draw order.
#pragma once

#include <string>

#include "client/app/scene.hpp"

namespace howl {

struct AppOptions {
  std::string connect;  // HOST:PORT; empty starts a local match
  std::string name = "player";
  int bots = 3;
  double bot_fire_interval_s = 2.5;  // seconds between an embedded bot's shots
  std::string level_path;
  std::string character_path;
  std::string shader_dir;
  int frames = 0;            // > 0: render this many frames, then exit
  std::string screenshot;    // PNG written after the last frame
  bool stats = false;        // print CPU ms per frame split by phase at exit
  bool script_fire = false;  // the local player shoots a target shortly before the last frame
  int width = 1280, height = 720;
  bool fullscreen = false;  // overrides the saved setting when set
  bool debug_view = false;  // start with the IK debug view (F1) on
  // A staged check-mode scene: the local player and the embedded bots walk to set spots before
  // the --frames count starts.
  SceneKind scene = SceneKind::kNone;
};

// Returns the process exit code.
int RunApp(const AppOptions& options);

}  // namespace howl
