// howl-rig: for people bringing their own model. `skeleton` prints a model's joint tree in
// character space to write a rig profile from; `check` walks a rig over the arena and measures
// it against the gait bars. Exit codes: 0 every bar met, 1 a bar missed, 2 bad input (a file or
// a flag).
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "client/rig/rig_metrics.hpp"
#include "client/rig/rig_report.hpp"
#include "client/rig/scripted_walk.hpp"
#include "client/rig/skeleton_listing.hpp"
#include "common/anim/character.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace {

constexpr int kExitBarsMissed = 1;
constexpr int kExitBadInput = 2;

int BadInput(const std::string& message) {
  std::fprintf(stderr, "howl-rig: %s\n", message.c_str());
  return kExitBadInput;
}

// "X,Y,Z" -> vector; false on anything else.
bool ParseVec3(const std::string& text, glm::vec3* out) {
  std::istringstream in(text);
  char c1 = 0, c2 = 0;
  float x, y, z;
  if (!(in >> x >> c1 >> y >> c2 >> z) || c1 != ',' || c2 != ',') return false;
  in >> std::ws;
  if (!in.eof()) return false;
  *out = glm::vec3(x, y, z);
  return true;
}

struct CheckFlags {
  std::string profile;
  std::string level = std::string(HOWL_ASSET_DIR) + "/levels/arena.gltf";
  std::string csv;
  std::string report;
};

int RunCheck(const CheckFlags& flags) {
  std::string error;
  howl::CharacterRig rig;
  if (!howl::CharacterRig::Load(flags.profile, &rig, &error)) return BadInput(error);
  howl::Level level;
  if (!howl::LoadLevel(flags.level, &level, &error)) return BadInput(error);
  if (!flags.csv.empty() && !std::ofstream(flags.csv)) {
    return BadInput(flags.csv + ": cannot write the CSV");
  }
  howl::CollisionWorld world;
  world.Build(level.positions, level.indices);

  const howl::ScriptedWalk walk = howl::ArenaWalkScript();
  std::vector<howl::WalkFrame> frames;
  if (!howl::RunScriptedWalk(rig, world, walk, &frames, &error)) {
    return BadInput(flags.profile + ": " + error);
  }
  const howl::RigShape shape = howl::ShapeOf(rig);
  std::vector<std::vector<howl::LegFrameMeasure>> per_frame;
  const howl::RigMetrics metrics = howl::MeasureWalk(shape, world, frames, &per_frame);
  const std::vector<howl::Bar> bars = howl::EvaluateBars(metrics);
  if (!flags.csv.empty() && !howl::WriteWalkCsv(flags.csv, shape, frames, per_frame, &error)) {
    return BadInput(error);
  }

  const howl::CheckInputs inputs{flags.profile, rig.profile().model_path, flags.level};
  if (flags.report == "json") {
    std::printf("%s\n", howl::ReportJson(inputs, metrics, bars).dump(2).c_str());
  } else {
    std::fputs(howl::FormatReportText(inputs, metrics, bars).c_str(), stdout);
  }
  std::string missed;
  for (const howl::Bar& b : bars) {
    if (!b.pass) missed += (missed.empty() ? "" : ", ") + b.name;
  }
  if (missed.empty()) return 0;
  std::fprintf(stderr, "howl-rig: %s misses: %s\n", flags.profile.c_str(), missed.c_str());
  return kExitBarsMissed;
}

struct SkeletonFlags {
  std::string model;
  std::string up = "0,1,0";
  std::string forward = "0,0,1";
  float metres_per_unit = 1.0f;
};

int RunSkeleton(const SkeletonFlags& flags) {
  glm::vec3 up, forward;
  if (!ParseVec3(flags.up, &up)) return BadInput("--up: '" + flags.up + "' is not X,Y,Z");
  if (!ParseVec3(flags.forward, &forward)) {
    return BadInput("--forward: '" + flags.forward + "' is not X,Y,Z");
  }
  glm::mat4 model_to_character;
  std::string why;
  if (!howl::ModelToCharacter(up, forward, glm::vec3(0.0f), flags.metres_per_unit,
                              &model_to_character, &why)) {
    return BadInput("--up/--forward/--metres-per-unit: " + why);
  }
  howl::SkinnedModel model;
  std::string error;
  if (!howl::LoadSkinnedModel(flags.model, &model, &error)) return BadInput(error);
  std::printf("model %s; model space: up %s, forward %s, %g metres per unit\n", flags.model.c_str(),
              flags.up.c_str(), flags.forward.c_str(), flags.metres_per_unit);
  std::printf("rest positions in character space (+Y up, +Z forward, metres):\n");
  std::fputs(howl::FormatSkeleton(model.skeleton, model_to_character).c_str(), stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"howl-rig: check a rig profile, or print a model's joint tree to write one"};
  app.require_subcommand(1);

  CheckFlags check;
  CLI::App* check_cmd = app.add_subcommand(
      "check", "walk the rig over the arena (10,000 frames at 60 Hz) and measure the gait bars");
  check_cmd->add_option("PROFILE", check.profile, "rig profile (.rig.json)")->required();
  check_cmd->add_option("--level", check.level, "level glTF to walk over");
  check_cmd->add_option("--csv", check.csv, "write one row per frame to this file");
  check_cmd->add_option("--report", check.report, "print the report as JSON instead of a table")
      ->check(CLI::IsMember({"json"}));

  SkeletonFlags skeleton;
  CLI::App* skeleton_cmd =
      app.add_subcommand("skeleton", "print the joint tree with rest positions in character space");
  skeleton_cmd->add_option("MODEL", skeleton.model, "skinned glTF model (.gltf or .glb)")
      ->required();
  skeleton_cmd->add_option("--up", skeleton.up, "the model's up axis, X,Y,Z (default 0,1,0)");
  skeleton_cmd->add_option("--forward", skeleton.forward,
                           "the model's forward axis, X,Y,Z (default 0,0,1)");
  skeleton_cmd
      ->add_option("--metres-per-unit", skeleton.metres_per_unit,
                   "metres per model unit (default 1)")
      ->check(CLI::PositiveNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help and version exit 0; every other parse error is a bad flag.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "howl-rig: %s\n", e.what());
    return kExitBadInput;
  }
  if (check_cmd->parsed()) return RunCheck(check);
  return RunSkeleton(skeleton);
}
