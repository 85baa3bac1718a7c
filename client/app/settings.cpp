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

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// At most 24 characters of the value as written, for a warning.
std::string Shown(const nlohmann::json& value) {
  const std::string shown = value.dump();
  return shown.size() > 24 ? shown.substr(0, 21) + "..." : shown;
}

// A value of the wrong type keeps the setting as it is, with one warning naming the key: one bad
// line never costs the others.
void ReadBool(const nlohmann::json& j, const std::string& path, const char* key, bool* value,
              std::vector<std::string>* warnings) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return;
  if (!it->is_boolean()) {
    warnings->push_back(path + ": " + key + " " + Shown(*it) + " is not true or false; keeping " +
                        (*value ? "true" : "false"));
    return;
  }
  *value = it->get<bool>();
}

// A number outside [lo, hi] (or too large to be finite) is clamped into it, with one warning
// naming the key and the range; a value that is not a number keeps the setting, with a warning.
void ReadClamped(const nlohmann::json& j, const std::string& path, const char* key, float lo,
                 float hi, float* value, std::vector<std::string>* warnings) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return;
  if (!it->is_number()) {
    warnings->push_back(path + ": " + key + " " + Shown(*it) + " is not a number; keeping " +
                        Number(*value));
    return;
  }
  const double v = it->get<double>();
  // Judged as the float the setting holds: 0.05 is in 0.05f..20 though the two doubles differ.
  const float f = static_cast<float>(v);
  if (std::isfinite(f) && f >= lo && f <= hi) {
    *value = f;
    return;
  }
  const float clamped = std::isnan(v) ? *value : v < double(lo) ? lo : hi;
  warnings->push_back(path + ": " + key + " " + Shown(*it) + " is outside " + Number(lo) + ".." +
                      Number(hi) + "; using " + Number(clamped));
  *value = clamped;
}

// A key binding outside GLFW's key codes would never fire: the default binding stays.
void ReadKey(const nlohmann::json& j, const std::string& path, const char* key, int* value,
             std::vector<std::string>* warnings) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return;
  const double v = it->is_number() ? it->get<double>() : -1.0;
  if (v >= kMinKeyCode && v <= kMaxKeyCode && v == std::floor(v)) {
    *value = static_cast<int>(v);
    return;
  }
  warnings->push_back(path + ": keys." + key + " " + Shown(*it) + " is not a key code in " +
                      std::to_string(kMinKeyCode) + ".." + std::to_string(kMaxKeyCode) +
                      "; keeping " + std::to_string(*value));
}

// Settings are saved to four decimals: what a slider or a hand edit means, without the float's
// binary noise (0.8f is 0.800000011920929 as a double).
double Rounded(float v) {
  return std::round(static_cast<double>(v) * 1e4) / 1e4;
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
    if (!j.is_object()) {
      warnings->push_back(path + ": not a JSON object of settings; using the defaults");
      return true;
    }
    ReadClamped(j, path, "mouse_sensitivity", kMinSensitivity, kMaxSensitivity,
                &s->camera.sensitivity, warnings);
    ReadClamped(j, path, "edge_pan_speed", 0.0f, kMaxEdgePanSpeed, &s->camera.edge_pan_speed,
                warnings);
    ReadClamped(j, path, "fov_deg", kMinFovDeg, kMaxFovDeg, &s->camera.fov_deg, warnings);
    ReadBool(j, path, "invert_y", &s->camera.invert_y, warnings);
    ReadBool(j, path, "fullscreen", &s->fullscreen, warnings);
    ReadBool(j, path, "vsync", &s->vsync, warnings);
    ReadClamped(j, path, "volume", kMinVolume, kMaxVolume, &s->volume, warnings);
    ReadBool(j, path, "mute", &s->mute, warnings);
    if (auto k = j.find("keys"); k != j.end() && !k->is_null() && !k->is_object()) {
      warnings->push_back(path + ": keys " + Shown(*k) +
                          " is not an object of key codes; keeping every binding");
    } else if (k != j.end() && k->is_object()) {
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
  j["mouse_sensitivity"] = Rounded(s.camera.sensitivity);
  j["edge_pan_speed"] = Rounded(s.camera.edge_pan_speed);
  j["fov_deg"] = Rounded(s.camera.fov_deg);
  j["invert_y"] = s.camera.invert_y;
  j["fullscreen"] = s.fullscreen;
  j["vsync"] = s.vsync;
  j["volume"] = Rounded(s.volume);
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
