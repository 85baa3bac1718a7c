#include "client/rig/rig_report.hpp"

#include <cstdio>
#include <fstream>

namespace howl {
namespace {

constexpr float kDegPerRad = 57.2957795f;

std::string Format(const char* fmt, auto... args) {
  char line[512];
  std::snprintf(line, sizeof line, fmt, args...);
  return line;
}

// `where` names the deepest point; the overall row names its leg too.
std::string LegRow(const LegMetrics& l, const std::string& where) {
  const std::string deepest =
      l.max_penetration_frame < 0 ? "-" : Format("%s @%d", where.c_str(), l.max_penetration_frame);
  return Format("  %-14s %7d %9.3f %7d %10.2f  %-44s %11d %9.2f %7d\n", l.name.c_str(), l.stances,
                l.max_slide_m * 1e3f, l.max_slide_frame, l.max_penetration_m * 1e3f,
                deepest.c_str(), l.ramp_planted_frames, l.max_ramp_foot_angle_rad * kDegPerRad,
                l.max_ramp_foot_angle_frame);
}

nlohmann::ordered_json LegJson(const LegMetrics& l) {
  nlohmann::ordered_json j;
  j["name"] = l.name;
  j["stances"] = l.stances;
  j["max_slide_mm"] = l.max_slide_m * 1e3f;
  j["max_slide_frame"] = l.max_slide_frame;
  j["max_penetration_mm"] = l.max_penetration_m * 1e3f;
  j["max_penetration_frame"] = l.max_penetration_frame;
  j["max_penetration_where"] = l.max_penetration_where;
  j["ramp_planted_frames"] = l.ramp_planted_frames;
  j["max_ramp_foot_angle_deg"] = l.max_ramp_foot_angle_rad * kDegPerRad;
  j["max_ramp_foot_angle_frame"] = l.max_ramp_foot_angle_frame;
  return j;
}

}  // namespace

std::string FormatReportText(const CheckInputs& in, const RigMetrics& m,
                             const std::vector<Bar>& bars) {
  std::string s;
  s += Format("rig %s (model %s)\nlevel %s, %d frames\n\n", in.profile_path.c_str(),
              in.model_path.c_str(), in.level_path.c_str(), m.frames);
  s += Format("  %-14s %7s %9s %7s %10s  %-44s %11s %9s %7s\n", "leg", "stances", "slide_mm",
              "@frame", "penetr_mm", "deepest (joint @frame)", "ramp_frames", "foot_deg", "@frame");
  for (const LegMetrics& l : m.legs)
    s += LegRow(l, l.max_penetration_where);
  s += LegRow(m.overall, m.max_penetration_leg < 0 ? ""
                                                   : m.legs[m.max_penetration_leg].name + " " +
                                                         m.overall.max_penetration_where);
  s += "\n";
  s += Format("  roll error     %.5f deg (frame %d)\n", m.max_roll_rad * kDegPerRad,
              m.max_roll_frame);
  if (m.has_aim) {
    s += Format("  aim error      %.4f deg over %d aiming frames (frame %d)\n",
                m.max_aim_rad * kDegPerRad, m.aiming_frames, m.max_aim_frame);
  } else {
    s += "  aim error      n/a (no muzzle)\n";
  }
  if (m.has_support_arm) {
    s += Format(
        "  grip error     %.2f mm where reachable (%d of %d held frames, frame %d); %.2f mm over "
        "all held frames\n",
        m.max_grip_reachable_m * 1e3f, m.reachable_frames, m.held_frames,
        m.max_grip_reachable_frame, m.max_grip_m * 1e3f);
  } else {
    s += "  grip error     n/a (no support arm)\n";
  }
  s += Format("  non-finite     %d frames\n\nbars:\n", m.non_finite_frames);
  for (const Bar& b : bars) {
    if (!b.applies) {
      s += Format("  %-11s n/a\n", b.name.c_str());
      continue;
    }
    s += Format(
        "  %-11s %-4s %10.4f %s (limit %s %g)%s\n", b.name.c_str(), b.pass ? "PASS" : "FAIL",
        b.value, b.unit.c_str(), b.inclusive ? "<=" : "<", b.limit,
        b.name == "grip" ? Format(", over %d reachable frames", m.reachable_frames).c_str() : "");
  }
  return s;
}

nlohmann::ordered_json ReportJson(const CheckInputs& in, const RigMetrics& m,
                                  const std::vector<Bar>& bars) {
  nlohmann::ordered_json j;
  j["profile"] = in.profile_path;
  j["model"] = in.model_path;
  j["level"] = in.level_path;
  j["frames"] = m.frames;
  bool pass = true;
  nlohmann::ordered_json failed = nlohmann::ordered_json::array();
  for (const Bar& b : bars) {
    if (!b.pass) failed.push_back(b.name);
    pass = pass && b.pass;
  }
  j["pass"] = pass;
  j["failed"] = failed;
  nlohmann::ordered_json legs = nlohmann::ordered_json::array();
  for (const LegMetrics& l : m.legs)
    legs.push_back(LegJson(l));
  j["legs"] = legs;
  nlohmann::ordered_json overall = LegJson(m.overall);
  overall["max_penetration_leg"] =
      m.max_penetration_leg < 0 ? "" : m.legs[m.max_penetration_leg].name;
  j["overall"] = overall;
  j["roll"] = {{"max_deg", m.max_roll_rad * kDegPerRad}, {"frame", m.max_roll_frame}};
  if (m.has_aim) {
    j["aim"] = {{"aiming_frames", m.aiming_frames},
                {"max_deg", m.max_aim_rad * kDegPerRad},
                {"frame", m.max_aim_frame}};
  } else {
    j["aim"] = nullptr;
  }
  if (m.has_support_arm) {
    j["grip"] = {{"held_frames", m.held_frames},
                 {"max_mm", m.max_grip_m * 1e3f},
                 {"reachable_frames", m.reachable_frames},
                 {"max_reachable_mm", m.max_grip_reachable_m * 1e3f},
                 {"frame", m.max_grip_reachable_frame}};
  } else {
    j["grip"] = nullptr;
  }
  j["non_finite_frames"] = m.non_finite_frames;
  nlohmann::ordered_json bar_list = nlohmann::ordered_json::array();
  for (const Bar& b : bars) {
    bar_list.push_back({{"name", b.name},
                        {"value", b.value},
                        {"limit", b.limit},
                        {"unit", b.unit},
                        {"inclusive", b.inclusive},
                        {"applies", b.applies},
                        {"pass", b.pass}});
  }
  j["bars"] = bar_list;
  return j;
}

bool WriteWalkCsv(const std::string& path, const RigShape& shape, std::span<const WalkFrame> frames,
                  const std::vector<std::vector<LegFrameMeasure>>& per_frame, std::string* error) {
  std::ofstream csv(path);
  if (!csv) {
    if (error) *error = path + ": cannot write the CSV";
    return false;
  }
  csv << "frame,time_s,dt,root_x,root_y,root_z,ground_y,pelvis_y,roll_error_deg,aim_error_deg,"
         "support_held,grip_error_mm,grip_reach_m,finite";
  for (size_t i = 0; i < shape.legs.size(); ++i) {
    csv << ",foot" << i << "_x,foot" << i << "_y,foot" << i << "_z,contact" << i << ",penetration"
        << i << "_mm,on_ramp" << i << ",foot_angle" << i << "_deg";
  }
  csv << "\n";
  for (size_t fi = 0; fi < frames.size(); ++fi) {
    const WalkFrame& f = frames[fi];
    csv << Format("%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.6f,%.6f,%d,%.4f,%.5f,%d", f.frame,
                  f.time_s, f.dt, f.root.x, f.root.y, f.root.z, f.ground_y, f.pelvis_y,
                  f.roll_error_rad * kDegPerRad, f.aim_error_rad * kDegPerRad,
                  f.support_held ? 1 : 0, f.grip_error_m * 1e3f, f.grip_reach_m, f.finite ? 1 : 0);
    for (size_t i = 0; i < shape.legs.size(); ++i) {
      const bool have = i < f.legs.size() && !f.legs[i].joints.empty();
      const glm::vec3 foot = have ? f.legs[i].joints.back() : glm::vec3(0.0f);
      const LegFrameMeasure lm =
          fi < per_frame.size() && i < per_frame[fi].size() ? per_frame[fi][i] : LegFrameMeasure{};
      csv << Format(",%.5f,%.5f,%.5f,%d,%.3f,%d,%.4f", foot.x, foot.y, foot.z,
                    have && f.legs[i].planted ? 1 : 0, lm.depth_m * 1e3f, lm.on_ramp ? 1 : 0,
                    lm.foot_angle_rad * kDegPerRad);
    }
    csv << "\n";
  }
  csv.flush();
  if (!csv) {
    if (error) *error = path + ": writing the CSV failed";
    return false;
  }
  return true;
}

}  // namespace howl
