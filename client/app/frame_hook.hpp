// The seam between the client loop and a driver that runs it unattended (the check tool under
// tests/check): RunApp calls a FrameHook at fixed points of each frame and knows nothing of what
// drives it. Without a hook the loop plays as the player's input says, on the wall clock.
#pragma once

#include <optional>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "client/app/game_view.hpp"
#include "client/app/screens.hpp"

namespace howl {

class CollisionWorld;
class OrbitCamera;
struct NetworkGameConfig;

// What a frame does, decided before its update.
enum class FrameGate {
  kDraw,     // update and draw
  kAdvance,  // update the game, the animation and the camera, but draw nothing
  kStop,     // end the loop before the update; the exit code is ExitCode()
};

// How the loop goes on after a drawn frame.
enum class FrameEnd {
  kContinue,
  kLast,   // swap this frame, count it in the stats, then end the loop
  kAbort,  // end at once, before the swap and the stats; the exit code is ExitCode()
};

// What the hook may steer before the update. The command and the cursor arrive as the player's
// keys and mouse made them (the command's yaw is the camera's); the loop then aims the command
// along the ray through the cursor, unless `aim_point` is set.
struct FrameSteer {
  const GameView* view = nullptr;      // the game as its last update left it
  const GamePlayer* local = nullptr;   // the local player in *view; null until in the match
  glm::vec2 window_px{1.0f};           // framebuffer size, pixels
  float fov_deg = 60.0f;               // the camera's vertical field of view
  OrbitCamera* camera = nullptr;       // may be turned; the aim ray and the update use it as left
  PlayerCommand* command = nullptr;    // may be overridden
  glm::vec2* cursor_px = nullptr;      // window pixels, origin top-left; may be moved
  std::optional<glm::vec3> aim_point;  // world metres: set, the command aims here
};

class FrameHook {
 public:
  virtual ~FrameHook() = default;
  // True: every frame advances the game a fixed 1/60 s, so pictures do not depend on the
  // machine's speed, and the window opens without vsync, fullscreen or MSAA (software GL pays
  // dearly for MSAA).
  virtual bool FixedSteps() const { return false; }
  // Once, before the game starts. `world` is the level's and lives for the whole run; the hook
  // may add to the game's configuration (steering for the embedded bots) and set up the camera.
  virtual void Prepare(const CollisionWorld& /*world*/, NetworkGameConfig* /*config*/,
                       OrbitCamera* /*camera*/) {}
  // Before each update. `now_s`: platform seconds since the window opened; `dt_s`: the seconds
  // this frame advances the game by.
  virtual FrameGate Gate(const Game& /*game*/, double /*now_s*/, float /*dt_s*/) {
    return FrameGate::kDraw;
  }
  // Before each update, after Gate.
  virtual void Steer(FrameSteer* /*steer*/) {}
  // Each drawn frame, before AfterDraw: the top screen as drawn.
  virtual void Shown(const ShownScreen& /*shown*/) {}
  // After a drawn frame, with the scene and the HUD in the back buffer (`framebuffer_px`
  // pixels), before the swap.
  virtual FrameEnd AfterDraw(glm::ivec2 /*framebuffer_px*/) { return FrameEnd::kContinue; }
  // The process exit code once the loop has ended, however it ended.
  virtual int ExitCode() const { return 0; }
};

}  // namespace howl
