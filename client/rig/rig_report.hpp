// How `howl-rig check` tells what it measured: a text table, a JSON report and a per-frame CSV.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "client/rig/rig_metrics.hpp"
#include "client/rig/scripted_walk.hpp"

namespace howl {

// The files a check ran on.
struct CheckInputs {
  std::string profile_path;
  std::string model_path;
  std::string level_path;
};

// Per leg and overall: stances, slide, penetration, foot angle on ramps; then roll, aim, grip,
// non-finite frames and each bar with PASS / FAIL / n/a.
std::string FormatReportText(const CheckInputs& inputs, const RigMetrics& m,
                             const std::vector<Bar>& bars);

// The same as JSON (fields and units in README.md, "howl-rig").
nlohmann::ordered_json ReportJson(const CheckInputs& inputs, const RigMetrics& m,
                                  const std::vector<Bar>& bars);

// One row per frame: time, root, roll, aim, grip, and per leg the foot, contact, deepest
// penetration and foot-to-ground angle. Returns false with *error naming `path` when it cannot
// be written.
bool WriteWalkCsv(const std::string& path, const RigShape& shape, std::span<const WalkFrame> frames,
                  const std::vector<std::vector<LegFrameMeasure>>& per_frame, std::string* error);

}  // namespace howl
