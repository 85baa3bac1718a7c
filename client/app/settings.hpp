// Player settings, saved as JSON under the user's config directory
// ($XDG_CONFIG_HOME/howl/config.json, else ~/.config/howl/config.json).
#pragma once

#include <string>
#include <vector>

#include "client/app/camera.hpp"
#include "client/app/platform.hpp"

namespace howl {

struct KeyBindings {
  int forward = kKeyW;
  int back = kKeyS;
  int left = kKeyA;
  int right = kKeyD;
  int scoreboard = kKeyTab;
  int debug_view = kKeyF1;
  int net_graph = kKeyF2;
  int fidelity = kKeyF3;
  int swap_shoulder = kKeyQ;
};

struct Settings {
  CameraSettings camera;
  KeyBindings keys;
  bool fullscreen = false;
  bool vsync = true;
  float volume = 0.8f;  // master gain of every sound, kMinVolume..kMaxVolume
  bool mute = false;    // silences every sound, keeping `volume` for when it is unmuted
};

// What the config file may set. Outside these, the view breaks (a field of view near 0 or 180
// degrees) or a control stops working.
inline constexpr float kMinFovDeg = 40.0f, kMaxFovDeg = 110.0f;
inline constexpr float kMinSensitivity = 0.05f, kMaxSensitivity = 20.0f;
inline constexpr float kMaxEdgePanSpeed = 10.0f;              // radians/s
inline constexpr float kMinVolume = 0.0f, kMaxVolume = 1.0f;  // master gain (1: as recorded)
inline constexpr int kMinKeyCode = 32, kMaxKeyCode = 348;     // GLFW's printable .. last key

// The config file's path; empty when neither XDG_CONFIG_HOME nor HOME is set.
std::string SettingsPath();

// Reads `path` into *settings; fields missing from the file keep their values, values out of
// range are clamped with one warning each in *warnings. Returns false with *error (naming the
// file) when the file exists but cannot be parsed; a missing file is not an error.
bool LoadSettings(const std::string& path, Settings* settings, std::string* error,
                  std::vector<std::string>* warnings);
// Writes *settings to `path`, creating its directory; false with *error on failure.
bool SaveSettings(const std::string& path, const Settings& settings, std::string* error);

}  // namespace howl
