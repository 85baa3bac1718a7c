// The check mode: a FrameHook that runs the client loop unattended for the screenshot tests.
// Fixed 1/60 s steps; frames count from when the local player is in the match (and a staged
// scene stands), and until then only advance the game; after the last counted frame it writes
// the picture and ends the loop. Exit code 0, or 1 when the game fails, the picture cannot be
// written, or the match (or the scene, or a round's end) is not ready within 30 s (120 s for a
// round's end) on both the game's clock and the wall clock (the frames are then counted anyway).
// A game that ends once its frames count is no failure: the loop shows the connection screen.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include <glm/vec2.hpp>

#include "client/app/frame_hook.hpp"
#include "tests/check/scene.hpp"

namespace howl {

struct CheckOptions {
  int frames = 1;          // counted frames to render, > 0
  std::string screenshot;  // PNG of the last frame; empty for none
  // The local player aims at the inactive target nearest the view's centre and shoots it
  // shortly before the last frame.
  bool script_fire = false;
  // The local player walks forward (along the camera's facing) from counted frame `first` to
  // before `second`; {0, 0}: it stands.
  std::pair<int, int> script_walk{0, 0};
  // The counted frame, from the end, the scripted shot fires on: 1 the last, 6 the sixth from the
  // end; 0 aims the same way and never fires.
  int fire_lead = 6;
  // A staged scene: the local player and the embedded bots walk to set spots before the frames
  // count; the camera holds the scene's angle.
  SceneKind scene = SceneKind::kNone;
  // Frames count from the first intermission: the embedded bots clear a round first, within
  // kRoundTimeout_s.
  bool after_round_end = false;
  int bots = 0;  // embedded bots in the match (the scene's actors are the player and these)
  // A folder: each time the top screen changes (the game itself included), its picture once
  // it has settled, as N-NAME.png, with a line giving its window and buttons. Empty: none.
  std::string screen_shots;
};

class CheckMode : public FrameHook {
 public:
  explicit CheckMode(const CheckOptions& options);
  ~CheckMode() override;

  bool FixedSteps() const override { return true; }
  void Prepare(const CollisionWorld& world, NetworkGameConfig* config,
               OrbitCamera* camera) override;
  FrameGate Gate(const Game& game, double now_s, float dt_s) override;
  void Steer(FrameSteer* steer) override;
  void Shown(const ShownScreen& shown) override;
  FrameEnd AfterDraw(glm::ivec2 framebuffer_px) override;
  int ExitCode() const override { return failed_ || ready_timed_out_ ? 1 : 0; }

 private:
  void ScriptFire(FrameSteer* steer);

  CheckOptions options_;
  std::unique_ptr<SceneDirector> scene_;
  bool started_ = false;
  double ready_deadline_s_ = 0.0;  // platform seconds
  double game_clock_s_ = 0.0;      // seconds of game time the loop has advanced
  bool counting_ = false;
  int counted_ = 0;  // counted frames drawn so far
  bool ready_timed_out_ = false;
  bool failed_ = false;        // the game failed or the picture could not be written
  int script_target_ = -1;     // index into the view's targets the scripted shot aims at
  glm::vec2 cursor_px_{0.0f};  // the crosshair of the frame being drawn, window pixels
  ShownScreen shown_;          // the top screen of the frame being drawn
  std::string shown_key_;      // its name and detail
  int shown_frames_ = 0;       // drawn frames it has been on top
  int screen_shots_ = 0;       // pictures written to options_.screen_shots
};

}  // namespace howl
