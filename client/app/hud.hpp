// The HUD and menus on Dear ImGui: crosshair, hit marker, "+1" over an activated target, score,
// targets left, round state, event feed, round-end banner, name tags, scoreboard, net graph, the
// Esc menu and settings. Reads plain data, returns what the player
// chose; it never changes the game itself.
#pragma once

#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "client/anim/tick_animator.hpp"
#include "client/app/game_view.hpp"
#include "client/app/match_feedback.hpp"
#include "client/app/screens.hpp"
#include "client/app/settings.hpp"

namespace howl {

class Platform;

struct NameTag {
  glm::vec2 pixel{0.0f};  // window pixels, where the tag's bottom centre goes
  std::string text;
  bool is_local = false;
};

// A "+1" placed on screen this frame.
struct ScorePopupPx {
  glm::vec2 pixel{0.0f};  // window pixels, the target's centre projected
  float age_s = 0.0f;     // seconds since the point (ScorePopup::age_s)
};

struct FrameTimes {
  float net_ms = 0.0f, simulation_ms = 0.0f, animation_ms = 0.0f, render_ms = 0.0f;
  float frame_ms = 0.0f;  // wall time of the whole frame
};

struct HudInput {
  const GameView* game = nullptr;
  std::vector<NameTag> tags;
  glm::vec2 cursor_px{0.0f};
  // The gun's line to the aim point is blocked: the shot lands at `blocked_px`, not under the
  // crosshair.
  bool shot_blocked = false;
  glm::vec2 blocked_px{0.0f};
  // The hit marker, the event feed and the round banner; null shows none of them.
  const MatchFeedback* feedback = nullptr;
  // Watching a demo: the player the camera follows, whose name and score the status panel
  // shows in place of the (absent) local player's; null otherwise.
  const GamePlayer* followed = nullptr;
  std::vector<ScorePopupPx> popups;  // feedback's popups in front of the eye
  bool show_scoreboard = false;      // binding held
  bool debug_view = false;
  // The top screen (ScreenStack::Top): the HUD draws the menu and Settings itself; any screen
  // has the mouse, so no crosshair shows under one.
  Screen screen = Screen::kNone;
  FrameTimes times;
  // The other players' live animation fidelity (the F3 overlay); null: none to show.
  const std::vector<PlayerFidelity>* fidelity = nullptr;
};

struct HudActions {
  bool resume = false;  // close the menu
  bool disconnect = false;
  bool quit = false;
  bool find_games = false;        // open the Find games screen
  bool open_settings = false;     // from the menu
  bool close_settings = false;    // Settings' Back
  bool settings_changed = false;  // apply (fullscreen, vsync) and save
  // The menu or Settings as drawn this frame (Screen::kNone when neither was).
  ShownScreen shown;
};

class Hud {
 public:
  ~Hud();
  bool Init(Platform* platform, std::string* error);
  void Shutdown();
  // One ImGui frame: builds every window from `in` and returns the menu's choices.
  HudActions Build(const HudInput& in, Settings* settings);
  // Draws the built frame over the scene.
  void Render();

  // Settings closed by Esc: a key binding waiting for a key is abandoned.
  void CancelRebinding() { rebinding_ = nullptr; }
  void ToggleNetGraph() { net_graph_ = !net_graph_; }
  void ToggleFidelity() { fidelity_ = !fidelity_; }
  bool FidelityShown() const { return fidelity_; }
  // True while ImGui wants the mouse (a menu window under the cursor).
  bool WantsMouse() const;
  // True while a settings key binding waits for a key; the game should not act on keys.
  bool CapturingKey() const { return rebinding_ != nullptr; }
  // Feeds the key pressed this frame to a pending rebinding.
  void OfferKey(int key);

 private:
  void BuildMenu(HudActions* actions);
  void BuildSettings(HudActions* actions, Settings* settings);
  void BuildNetGraph(const HudInput& in);
  void BuildFidelity(const std::vector<PlayerFidelity>& players);
  void BuildFeed(const MatchFeedback& feedback);
  // Returns the banner's bottom edge, window pixels.
  float BuildRoundBanner(const GameView& game, const MatchFeedback* feedback);

  Platform* platform_ = nullptr;
  bool initialised_ = false;
  bool net_graph_ = false;
  bool fidelity_ = false;
  float net_graph_height_px_ = 0.0f;  // the net graph window's height last frame, pixels
  float banner_height_px_ = 0.0f;     // the round banner's height last frame, pixels
  int* rebinding_ = nullptr;          // the binding waiting for a key press
  std::vector<float> frame_ms_history_;
  std::vector<float> ping_history_;
};

}  // namespace howl
