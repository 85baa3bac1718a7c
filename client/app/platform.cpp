#include "client/app/platform.hpp"

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

#include <glm/vec2.hpp>

namespace howl {

namespace {

std::string g_glfw_error;  // last message from GLFW's error callback

void OnGlfwError(int code, const char* description) {
  g_glfw_error = "GLFW error " + std::to_string(code) + ": " + description;
}

}  // namespace

Platform::~Platform() {
  Close();
}

bool Platform::Open(const WindowConfig& config, std::string* error) {
  glfwSetErrorCallback(OnGlfwError);
  if (!glfwInit()) {
    *error = "cannot initialise GLFW (is there a display? run under xvfb-run for headless): " +
             g_glfw_error;
    return false;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, config.samples);
  windowed_w_ = config.width;
  windowed_h_ = config.height;
  GLFWmonitor* monitor = nullptr;
  int w = config.width, h = config.height;
  if (config.fullscreen) {
    monitor = glfwGetPrimaryMonitor();
    if (monitor) {
      const GLFWvidmode* mode = glfwGetVideoMode(monitor);
      w = mode->width;
      h = mode->height;
    }
  }
  window_ = glfwCreateWindow(w, h, config.title.c_str(), monitor, nullptr);
  if (!window_) {
    // Some software GL visuals offer no multisampling; a plain framebuffer still works.
    glfwWindowHint(GLFW_SAMPLES, 0);
    window_ = glfwCreateWindow(w, h, config.title.c_str(), monitor, nullptr);
  }
  if (!window_) {
    *error = "cannot create a window with an OpenGL 3.3 core context: " + g_glfw_error;
    glfwTerminate();
    return false;
  }
  fullscreen_ = monitor != nullptr;
  glfwMakeContextCurrent(window_);
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, OnKey);
  glfwSetMouseButtonCallback(window_, OnMouseButton);
  glfwSetScrollCallback(window_, OnScroll);
  SetVsync(config.vsync);
  return true;
}

void Platform::Close() {
  if (!window_) return;
  ImGuiShutdown();
  glfwDestroyWindow(window_);
  window_ = nullptr;
  glfwTerminate();
}

void Platform::PollEvents() {
  pending_.key_pressed.fill(false);
  pending_.mouse_pressed.fill(false);
  pending_.scroll = 0.0f;
  pending_.last_key_pressed = -1;
  glfwPollEvents();
  double x = 0.0, y = 0.0;
  glfwGetCursorPos(window_, &x, &y);
  pending_.mouse_px = glm::vec2(static_cast<float>(x), static_cast<float>(y));
  pending_.cursor_in_window = glfwGetWindowAttrib(window_, GLFW_HOVERED) != 0 &&
                              glfwGetWindowAttrib(window_, GLFW_FOCUSED) != 0;
  input_ = pending_;
}

void Platform::SwapBuffers() {
  glfwSwapBuffers(window_);
}
bool Platform::ShouldClose() const {
  return glfwWindowShouldClose(window_) != 0;
}
void Platform::RequestClose() {
  glfwSetWindowShouldClose(window_, GLFW_TRUE);
}

void Platform::SetVsync(bool on) {
  vsync_ = on;
  glfwSwapInterval(on ? 1 : 0);
}

void Platform::SetFullscreen(bool on) {
  if (on == fullscreen_ || !window_) return;
  if (on) {
    GLFWmonitor* monitor = glfwGetPrimaryMonitor();
    if (!monitor) return;
    glfwGetWindowPos(window_, &windowed_x_, &windowed_y_);
    glfwGetWindowSize(window_, &windowed_w_, &windowed_h_);
    const GLFWvidmode* mode = glfwGetVideoMode(monitor);
    glfwSetWindowMonitor(window_, monitor, 0, 0, mode->width, mode->height, mode->refreshRate);
  } else {
    glfwSetWindowMonitor(window_, nullptr, windowed_x_, windowed_y_, windowed_w_, windowed_h_, 0);
  }
  fullscreen_ = on;
  SetVsync(vsync_);  // some drivers reset the swap interval on a mode change
}

glm::ivec2 Platform::FramebufferSize() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return {w, h};
}

double Platform::TimeS() const {
  return glfwGetTime();
}

void Platform::ImGuiInit() {
  // Installed after our callbacks so the backend chains to them.
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  imgui_ = true;
}

void Platform::ImGuiShutdown() {
  if (!imgui_) return;
  ImGui_ImplGlfw_Shutdown();
  imgui_ = false;
}

void Platform::ImGuiNewFrame() {
  ImGui_ImplGlfw_NewFrame();
}

std::string Platform::KeyName(int key) {
  switch (key) {
    case kKeySpace:
      return "Space";
    case kKeyEscape:
      return "Esc";
    case kKeyEnter:
      return "Enter";
    case kKeyTab:
      return "Tab";
    case kKeyLeftShift:
      return "LShift";
    case GLFW_KEY_RIGHT_SHIFT:
      return "RShift";
    case GLFW_KEY_LEFT_CONTROL:
      return "LCtrl";
    case GLFW_KEY_UP:
      return "Up";
    case GLFW_KEY_DOWN:
      return "Down";
    case GLFW_KEY_LEFT:
      return "Left";
    case GLFW_KEY_RIGHT:
      return "Right";
    default:
      break;
  }
  if (key >= GLFW_KEY_F1 && key <= GLFW_KEY_F25) return "F" + std::to_string(key - GLFW_KEY_F1 + 1);
  if (key > 32 && key < 127) return std::string(1, static_cast<char>(key));
  return "key " + std::to_string(key);
}

void Platform::OnKey(GLFWwindow* window, int key, int /*scancode*/, int action, int /*mods*/) {
  auto* self = static_cast<Platform*>(glfwGetWindowUserPointer(window));
  if (!self || key < 0 || key >= kKeyCount) return;
  if (action == GLFW_PRESS) {
    self->pending_.key_down[key] = true;
    self->pending_.key_pressed[key] = true;
    self->pending_.last_key_pressed = key;
  } else if (action == GLFW_RELEASE) {
    self->pending_.key_down[key] = false;
  }
}

void Platform::OnMouseButton(GLFWwindow* window, int button, int action, int /*mods*/) {
  auto* self = static_cast<Platform*>(glfwGetWindowUserPointer(window));
  if (!self || button < 0 || button >= kMouseButtonCount) return;
  if (action == GLFW_PRESS) {
    self->pending_.mouse_down[button] = true;
    self->pending_.mouse_pressed[button] = true;
  } else if (action == GLFW_RELEASE) {
    self->pending_.mouse_down[button] = false;
  }
}

void Platform::OnScroll(GLFWwindow* window, double /*dx*/, double dy) {
  auto* self = static_cast<Platform*>(glfwGetWindowUserPointer(window));
  if (self) self->pending_.scroll += static_cast<float>(dy);
}

}  // namespace howl
