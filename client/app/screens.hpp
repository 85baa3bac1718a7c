// The client's screens and the order they stack in. Esc closes the top screen; with none open
// it opens the menu over the game. The connection screen is the bottom of the stack once a game
// has ended (nothing to go back to), so Esc leaves it where it is.
#pragma once

#include <string>
#include <vector>

#include <glm/vec2.hpp>

namespace howl {

enum class Screen {
  kNone,        // the game, no screen over it
  kMenu,        // the Esc menu
  kSettings,    // opened from the menu
  kFindGames,   // from the menu, the connection screen or --find-games
  kConnection,  // the game ended: connection lost, server shut down, left, refused
};

// The name the client's log line and the check mode's screenshots use.
inline const char* ScreenName(Screen screen) {
  switch (screen) {
    case Screen::kNone:
      return "game";
    case Screen::kMenu:
      return "menu";
    case Screen::kSettings:
      return "settings";
    case Screen::kFindGames:
      return "find-games";
    case Screen::kConnection:
      return "connection";
  }
  return "";
}

// Which screens are open, bottom first; only the top one is drawn and takes input.
class ScreenStack {
 public:
  Screen Top() const { return stack_.empty() ? Screen::kNone : stack_.back(); }
  bool Empty() const { return stack_.empty(); }
  void Push(Screen s) {
    if (Top() != s) stack_.push_back(s);
  }
  // Closes the top screen, unless it is the connection screen at the bottom.
  void Pop() {
    if (!stack_.empty() && stack_.back() != Screen::kConnection) stack_.pop_back();
  }
  // Leaves `s` alone at the bottom (kNone: no screen).
  void Reset(Screen s) {
    stack_.clear();
    if (s != Screen::kNone) stack_.push_back(s);
  }

 private:
  std::vector<Screen> stack_;
};

// A button of the top screen, window pixels (origin top-left).
struct ShownButton {
  std::string label;
  glm::vec2 pos_px{0.0f};
  glm::vec2 size_px{0.0f};
};

// A window drawn this frame (HUD panels and screens alike), window pixels (origin top-left).
struct ShownWindow {
  std::string name;  // its ImGui name, "##" ids included
  glm::vec2 pos_px{0.0f};
  glm::vec2 size_px{0.0f};
};

// The top screen as drawn this frame, for the check mode: its window in window pixels (origin
// top-left; zero size for kNone) and whether its content overflows the window (it would need
// scrolling to reach all of it).
struct ShownScreen {
  Screen screen = Screen::kNone;
  std::string detail;  // kConnection: which end ("lost", "shut-down", ...)
  glm::vec2 pos_px{0.0f};
  glm::vec2 size_px{0.0f};
  bool overflows = false;
  std::vector<ShownButton> buttons;
  // Every top-level window drawn this frame, in the order drawn (the last is on top).
  std::vector<ShownWindow> windows;
};

// Dear ImGui's Button, with the button's place recorded in *shown under `name` (null: the
// label).
bool ScreenButton(const char* label, float width_px, ShownScreen* shown,
                  const char* name = nullptr);
// Records the current ImGui window as the screen `screen` in *shown.
void RecordScreen(Screen screen, ShownScreen* shown);
// Records in shown->windows the top-level windows of the frame ImGui::Render just ended, in
// the order they were drawn.
void RecordWindows(ShownScreen* shown);

}  // namespace howl
