// Player settings, saved as JSON under the user's config directory
// ($XDG_CONFIG_HOME/howl/config.json, else ~/.config/howl/config.json).
#pragma once

#include <string>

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
};

struct Settings {
  CameraSettings camera;
  KeyBindings keys;
  bool fullscreen = false;
  bool vsync = true;
};

// The config file's path; empty when neither XDG_CONFIG_HOME nor HOME is set.
std::string SettingsPath();

// Reads `path` into *settings; fields missing from the file keep their values. Returns false with
// *error (naming the file) when the file exists but cannot be parsed; a missing file is not an
// error.
bool LoadSettings(const std::string& path, Settings* settings, std::string* error);
// Writes *settings to `path`, creating its directory; false with *error on failure.
bool SaveSettings(const std::string& path, const Settings& settings, std::string* error);

}  // namespace howl
