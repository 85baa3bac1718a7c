#include "client/app/settings.hpp"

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

}  // namespace

std::string SettingsPath() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  if (xdg && *xdg) return std::string(xdg) + "/howl/config.json";
  const char* home = std::getenv("HOME");
  if (home && *home) return std::string(home) + "/.config/howl/config.json";
  return {};
}

bool LoadSettings(const std::string& path, Settings* s, std::string* error) {
  if (path.empty()) return true;
  std::ifstream in(path);
  if (!in) return true;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    Read(j, "mouse_sensitivity", &s->camera.sensitivity);
    Read(j, "edge_pan_speed", &s->camera.edge_pan_speed);
    Read(j, "fov_deg", &s->camera.fov_deg);
    Read(j, "invert_y", &s->camera.invert_y);
    Read(j, "fullscreen", &s->fullscreen);
    Read(j, "vsync", &s->vsync);
    if (auto k = j.find("keys"); k != j.end() && k->is_object()) {
      Read(*k, "forward", &s->keys.forward);
      Read(*k, "back", &s->keys.back);
      Read(*k, "left", &s->keys.left);
      Read(*k, "right", &s->keys.right);
      Read(*k, "scoreboard", &s->keys.scoreboard);
      Read(*k, "debug_view", &s->keys.debug_view);
      Read(*k, "net_graph", &s->keys.net_graph);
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
  j["keys"] = {{"forward", s.keys.forward},
               {"back", s.keys.back},
               {"left", s.keys.left},
               {"right", s.keys.right},
               {"scoreboard", s.keys.scoreboard},
               {"debug_view", s.keys.debug_view},
               {"net_graph", s.keys.net_graph}};
  std::ofstream out(path, std::ios::trunc);
  out << j.dump(2) << "\n";
  if (!out) {
    *error = path + ": cannot write";
    return false;
  }
  return true;
}

}  // namespace howl
