#include "client/app/settings.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

namespace howl {

namespace {

template <typename T>
void Read(const nlohmann::json& j, const char* key, T* value) {
  auto it = j.find(key);
  if (it != j.end() && !it->is_null()) *value = it->get<T>();
}

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// A number outside [lo, hi] (or not a number at all, such as a huge value that overflowed) is
// clamped into it, with one warning naming the key and the range.
template <typename T>
void ReadClamped(const nlohmann::json& j, const std::string& path, const char* key, T lo, T hi,
                 T* value, std::vector<std::string>* warnings) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return;
  const double v = it->get<double>();
  T clamped = *value;
  if (std::isfinite(v)) clamped = static_cast<T>(std::clamp(v, double(lo), double(hi)));
  if (!std::isfinite(v) || static_cast<double>(clamped) != v) {
    const std::string shown = it->dump();
    warnings->push_back(path + ": " + key + " " + (shown.size() > 24 ? "(too long)" : shown) +
                        " is outside " + Number(lo) + ".." + Number(hi) + "; using " +
                        Number(clamped));
  }
  *value = clamped;
}

// A key binding outside GLFW's key codes would never fire: the default binding stays.
void ReadKey(const nlohmann::json& j, const std::string& path, const char* key, int* value,
             std::vector<std::string>* warnings) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return;
  const double v = it->get<double>();
  if (v >= kMinKeyCode && v <= kMaxKeyCode && v == std::floor(v)) {
    *value = static_cast<int>(v);
    return;
  }
  warnings->push_back(path + ": keys." + key + " " + it->dump().substr(0, 24) +
                      " is not a key code in " + std::to_string(kMinKeyCode) + ".." +
                      std::to_string(kMaxKeyCode) + "; keeping " + std::to_string(*value));
}

}  // namespace

std::string SettingsPath() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  if (xdg && *xdg) return std::string(xdg) + "/howl/config.json";
  const char* home = std::getenv("HOME");
  if (home && *home) return std::string(home) + "/.config/howl/config.json";
  return {};
}

bool LoadSettings(const std::string& path, Settings* s, std::string* error,
                  std::vector<std::string>* warnings) {
  if (path.empty()) return true;
  std::ifstream in(path);
  if (!in) return true;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    ReadClamped(j, path, "mouse_sensitivity", kMinSensitivity, kMaxSensitivity,
                &s->camera.sensitivity, warnings);
    ReadClamped(j, path, "edge_pan_speed", 0.0f, kMaxEdgePanSpeed, &s->camera.edge_pan_speed,
                warnings);
    ReadClamped(j, path, "fov_deg", kMinFovDeg, kMaxFovDeg, &s->camera.fov_deg, warnings);
    Read(j, "invert_y", &s->camera.invert_y);
    Read(j, "fullscreen", &s->fullscreen);
    Read(j, "vsync", &s->vsync);
    ReadClamped(j, path, "volume", kMinVolume, kMaxVolume, &s->volume, warnings);
    Read(j, "mute", &s->mute);
    if (auto k = j.find("keys"); k != j.end() && k->is_object()) {
      ReadKey(*k, path, "forward", &s->keys.forward, warnings);
      ReadKey(*k, path, "back", &s->keys.back, warnings);
      ReadKey(*k, path, "left", &s->keys.left, warnings);
      ReadKey(*k, path, "right", &s->keys.right, warnings);
      ReadKey(*k, path, "scoreboard", &s->keys.scoreboard, warnings);
      ReadKey(*k, path, "debug_view", &s->keys.debug_view, warnings);
      ReadKey(*k, path, "net_graph", &s->keys.net_graph, warnings);
      ReadKey(*k, path, "swap_shoulder", &s->keys.swap_shoulder, warnings);
      ReadKey(*k, path, "fidelity", &s->keys.fidelity, warnings);
    }
  } catch (const nlohmann::json::exception& e) {
    *error = path + ": " + e.what();
    return false;
  }
  return true;
}

bool SaveSettings(const std::string& path, const Settings& s, std::string* error) {
  if (path.empty()) {
    *error = "no config directory (neither XDG_CONFIG_HOME nor HOME is set)";
    return false;
  }
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  if (ec) {
    *error = path + ": cannot create directory: " + ec.message();
    return false;
  }
  nlohmann::json j;
  j["mouse_sensitivity"] = s.camera.sensitivity;
  j["edge_pan_speed"] = s.camera.edge_pan_speed;
  j["fov_deg"] = s.camera.fov_deg;
  j["invert_y"] = s.camera.invert_y;
  j["fullscreen"] = s.fullscreen;
  j["vsync"] = s.vsync;
  j["volume"] = s.volume;
  j["mute"] = s.mute;
  j["keys"] = {{"forward", s.keys.forward},
               {"back", s.keys.back},
               {"left", s.keys.left},
               {"right", s.keys.right},
               {"scoreboard", s.keys.scoreboard},
               {"debug_view", s.keys.debug_view},
               {"net_graph", s.keys.net_graph},
               {"swap_shoulder", s.keys.swap_shoulder},
               {"fidelity", s.keys.fidelity}};
  std::ofstream out(path, std::ios::trunc);
  out << j.dump(2) << "\n";
  if (!out) {
    *error = path + ": cannot write";
    return false;
  }
  return true;
}

}  // namespace howl
