#include "client/anim/fidelity_report.hpp"

#include <algorithm>

namespace howl {
namespace {

constexpr double kDegPerRad = 57.29577951308232;

}  // namespace

nlohmann::json FidelityJson(const PlayerFidelity& player) {
  const RigMetrics& m = player.metrics;
  nlohmann::json j;
  j["id"] = player.id;
  j["name"] = player.name;
  j["ticks"] = player.ticks;
  j["stances"] = m.overall.stances;
  j["slide_max_mm"] = m.overall.max_slide_m * 1000.0;
  j["penetration_max_mm"] = m.overall.max_penetration_m * 1000.0;
  if (m.overall.max_penetration_frame >= 0) {
    const glm::vec3& root = m.overall.max_penetration_root;
    j["penetration_max_at"] = {{"tick", m.overall.max_penetration_frame},
                               {"where", m.overall.max_penetration_where},
                               {"feet", {root.x, root.y, root.z}}};
  }
  j["roll_max_deg"] = m.max_roll_rad * kDegPerRad;
  j["aim_max_deg"] = m.max_aim_rad * kDegPerRad;
  // Where the grip was within the support arm's reach; beyond it the hand lets go by design.
  j["grip_max_mm"] = m.max_grip_reachable_m * 1000.0;
  j["non_finite_ticks"] = m.non_finite_frames;
  return j;
}

nlohmann::json FidelityReport(std::span<const PlayerFidelity> players) {
  nlohmann::json out;
  out["players"] = nlohmann::json::array();
  nlohmann::json worst = {{"players", players.size()},
                          {"ticks", 0},
                          {"stances", 0},
                          {"slide_max_mm", 0.0},
                          {"penetration_max_mm", 0.0},
                          {"roll_max_deg", 0.0},
                          {"aim_max_deg", 0.0},
                          {"grip_max_mm", 0.0},
                          {"non_finite_ticks", 0}};
  for (const PlayerFidelity& p : players) {
    const nlohmann::json j = FidelityJson(p);
    out["players"].push_back(j);
    for (const char* sum : {"ticks", "stances", "non_finite_ticks"})
      worst[sum] = worst[sum].get<uint64_t>() + j[sum].get<uint64_t>();
    for (const char* max :
         {"slide_max_mm", "penetration_max_mm", "roll_max_deg", "aim_max_deg", "grip_max_mm"})
      worst[max] = std::max(worst[max].get<double>(), j[max].get<double>());
  }
  out["worst"] = worst;
  return out;
}

std::string FidelitySummary(const nlohmann::json& w) {
  char line[256];
  std::snprintf(line, sizeof(line),
                "%d players, %d ticks: slide %.2f mm, penetration %.1f mm, roll %.3f deg, aim "
                "%.3f deg, grip %.2f mm, %d non-finite ticks",
                w["players"].get<int>(), w["ticks"].get<int>(), w["slide_max_mm"].get<double>(),
                w["penetration_max_mm"].get<double>(), w["roll_max_deg"].get<double>(),
                w["aim_max_deg"].get<double>(), w["grip_max_mm"].get<double>(),
                w["non_finite_ticks"].get<int>());
  return line;
}

void WriteFootfallLines(std::FILE* out, std::span<const Footfall> footfalls) {
  if (out == nullptr) return;
  for (const Footfall& f : footfalls) {
    // Six decimals: micrometres, finer than any comparison of footfalls needs.
    std::fprintf(out, "{\"player\":%u,\"leg\":%u,\"tick\":%u,\"x\":%.6f,\"y\":%.6f,\"z\":%.6f}\n",
                 f.player, f.leg, f.tick, f.position.x, f.position.y, f.position.z);
  }
}

}  // namespace howl
