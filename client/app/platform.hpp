// The platform layer: one window with a GL 3.3 core context, and the input it received. The only
// file that talks to GLFW (besides the ImGui GLFW backend it starts). Game code sees InputState.
#pragma once

#include <array>
#include <string>

#include <glm/vec2.hpp>

struct GLFWwindow;

namespace howl {

// Key codes. Printable keys are their upper-case ASCII code; the rest follow GLFW's numbering so
// the platform passes codes through unchanged and a config file stays readable.
enum Key : int {
  kKeySpace = 32,
  kKeyA = 65,
  kKeyD = 68,
  kKeyE = 69,
  kKeyQ = 81,
  kKeyS = 83,
  kKeyW = 87,
  kKeyEscape = 256,
  kKeyEnter = 257,
  kKeyTab = 258,
  kKeyF1 = 290,
  kKeyF2 = 291,
  kKeyF3 = 292,
  kKeyLeftShift = 340,
};
inline constexpr int kKeyCount = 349;  // one past the highest code (GLFW_KEY_MENU)

enum MouseButton : int { kMouseLeft = 0, kMouseRight = 1, kMouseMiddle = 2 };
inline constexpr int kMouseButtonCount = 3;

// Input gathered since the previous PollEvents(). Positions are window pixels, origin top-left.
struct InputState {
  std::array<bool, kKeyCount> key_down{};
  std::array<bool, kKeyCount> key_pressed{};  // went down during this frame
  std::array<bool, kMouseButtonCount> mouse_down{};
  std::array<bool, kMouseButtonCount> mouse_pressed{};
  glm::vec2 mouse_px{0.0f};
  float scroll = 0.0f;            // wheel notches this frame, + away from the user
  bool cursor_in_window = false;  // false: edge panning must not run
  int last_key_pressed = -1;      // for key rebinding; -1 when none this frame
  bool KeyDown(int key) const { return key >= 0 && key < kKeyCount && key_down[key]; }
  bool KeyPressed(int key) const { return key >= 0 && key < kKeyCount && key_pressed[key]; }
};

struct WindowConfig {
  int width = 1280;  // window pixels
  int height = 720;
  std::string title = "howl";
  bool fullscreen = false;
  bool vsync = true;
  int samples = 4;  // MSAA samples; 0 for none
};

class Platform {
 public:
  Platform() = default;
  Platform(const Platform&) = delete;
  Platform& operator=(const Platform&) = delete;
  ~Platform();

  // Opens the window and makes its GL 3.3 core context current; false with *error on failure
  // (no display, no GL 3.3).
  bool Open(const WindowConfig& config, std::string* error);
  void Close();

  // Gathers events; input() then holds this frame's state.
  void PollEvents();
  void SwapBuffers();
  bool ShouldClose() const;
  void RequestClose();

  void SetVsync(bool on);
  void SetFullscreen(bool on);
  bool Fullscreen() const { return fullscreen_; }

  const InputState& input() const { return input_; }
  glm::ivec2 FramebufferSize() const;  // pixels
  double TimeS() const;                // seconds since Open()

  // Starts/stops/begins a frame of Dear ImGui's GLFW backend for this window.
  void ImGuiInit();
  void ImGuiShutdown();
  void ImGuiNewFrame();

  // A printable name of a key code ("W", "Space", "F1") for the settings menu.
  static std::string KeyName(int key);

 private:
  static void OnKey(GLFWwindow* window, int key, int scancode, int action, int mods);
  static void OnMouseButton(GLFWwindow* window, int button, int action, int mods);
  static void OnScroll(GLFWwindow* window, double dx, double dy);

  GLFWwindow* window_ = nullptr;
  InputState input_;
  InputState pending_;  // filled by callbacks between polls
  bool fullscreen_ = false;
  bool vsync_ = true;
  bool imgui_ = false;
  int windowed_x_ = 100, windowed_y_ = 100, windowed_w_ = 1280, windowed_h_ = 720;
};

}  // namespace howl
