// howl-demo: plays a demo file headless and reports what happened in it: the level, the
// players, every finished round's scores (as the server's match log has them), and the
// animation's fidelity, each player animated on server ticks as a live client animates it.
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "client/anim/fidelity_report.hpp"
#include "client/anim/tick_animator.hpp"
#include "client/core/demo_replay.hpp"
#include "common/core/flag_parse.hpp"

namespace {

// Exit codes: 0 played, 2 the demo, level or a flag is unusable.
constexpr int kExitBadInput = 2;

const char* SourceText(howl::DemoSource source) {
  return source == howl::DemoSource::kServer ? "server" : "client";
}

// Each player's state on the ticks after `from` up to `to`, as the animator sampled them. Nine
// significant digits: a float read back is the float written, so a replay is exact.
void WriteStateLines(std::FILE* out, const howl::ClientSession& session, uint32_t from,
                     uint32_t to) {
  if (out == nullptr) return;
  howl::WorldView view;
  for (uint32_t t = from + 1; t <= to; ++t) {
    if (!session.SampleTick(t, &view)) continue;
    for (const howl::PlayerView& v : view.players) {
      std::fprintf(out,
                   "{\"tick\":%u,\"player\":%u,\"feet\":[%.9g,%.9g,%.9g],\"velocity\":[%.9g,"
                   "%.9g,%.9g],\"yaw\":%.9g,\"aim\":[%.9g,%.9g,%.9g]}\n",
                   t, v.id, v.position.x, v.position.y, v.position.z, v.velocity.x, v.velocity.y,
                   v.velocity.z, v.yaw, v.aim_point.x, v.aim_point.y, v.aim_point.z);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  std::string report = "text";
  std::string level_path;
  CLI::App app{"howl-demo: plays a howl demo headless and reports its rounds"};
  app.add_option("demo", path, "demo file (howl --record, howl-bot --record)")->required();
  app.add_option("--report", report, "report format")->check(CLI::IsMember({"text", "json"}));
  app.add_option("--level", level_path, "level file, instead of the installed one the demo names");
  std::string rig_path;
  app.add_option("--rig", rig_path,
                 "rig profile to animate the players with, instead of the one the demo names");
  std::string footfalls_path;
  app.add_option("--footfalls", footfalls_path, "write every footfall, a JSON line each");
  std::string states_path;
  app.add_option("--states", states_path,
                 "write every player's state on every animated tick, a JSON line each: what "
                 "the animation was given, to replay a tick in a test");
  if (const auto exit_code = howl::ParseFlags(app, argc, argv)) return *exit_code;

  howl::Demo demo;
  std::string error;
  if (!howl::LoadDemo(path, &demo, &error)) {
    std::fprintf(stderr, "howl-demo: %s\n", error.c_str());
    return kExitBadInput;
  }
  // A recording that did not finish (its writer was killed) plays to its last whole record.
  if (!demo.cut_short.empty()) {
    std::fprintf(stderr, "howl-demo: %s: %s; replaying what it holds\n", path.c_str(),
                 demo.cut_short.c_str());
  }
  howl::Level level;
  if (!howl::LoadDemoLevel(demo.header, level_path, &level, &error)) {
    std::fprintf(stderr, "howl-demo: %s\n", error.c_str());
    return kExitBadInput;
  }
  howl::CollisionWorld world;
  world.Build(level.positions, level.indices);

  if (rig_path.empty()) {
    rig_path = demo.header.rigs.empty() ? std::string("characters/wolf.rig.json")
                                        : demo.header.rigs.front();
    // The header names rigs relative to the installed assets.
    if (!std::filesystem::exists(rig_path)) rig_path = std::string(HOWL_ASSET_DIR) + "/" + rig_path;
  }
  howl::CharacterRig rig;
  if (!howl::CharacterRig::Load(rig_path, &rig, &error)) {
    std::fprintf(stderr, "howl-demo: %s\n", error.c_str());
    return kExitBadInput;
  }
  std::FILE* footfalls = nullptr;
  if (!footfalls_path.empty() && (footfalls = std::fopen(footfalls_path.c_str(), "w")) == nullptr) {
    std::fprintf(stderr, "howl-demo: %s: cannot create\n", footfalls_path.c_str());
    return kExitBadInput;
  }
  std::FILE* states = nullptr;
  if (!states_path.empty() && (states = std::fopen(states_path.c_str(), "w")) == nullptr) {
    std::fprintf(stderr, "howl-demo: %s: cannot create\n", states_path.c_str());
    return kExitBadInput;
  }
  howl::TickAnimator animator(&rig, &world);
  animator.RecordFootfalls(footfalls != nullptr);

  howl::DemoReplay replay(&demo, &world, &level);
  struct Round {
    int number = 0;
    std::vector<howl::RosterEntry> scores;
  };
  std::vector<Round> rounds;
  std::map<uint8_t, std::string> names;
  // Each player's match total, from the last score event: known whether or not a round ended.
  std::map<uint8_t, int> totals;
  const double step = 1.0 / demo.header.tick_rate;
  for (double t = 0.0;; t += step) {
    replay.SeekTo(std::min(t, replay.Duration()));
    howl::ClientSession& s = replay.session();
    for (const howl::RoundEvent& e : s.TakeRounds()) {
      if (e.phase == howl::RoundPhase::kIntermission) rounds.push_back({e.round, e.scores});
    }
    s.TakeShots();
    for (const howl::ScoreEvent& e : s.TakeScores())
      totals[e.player] = static_cast<int>(e.score);
    for (const auto& [id, name] : s.Names())
      names[id] = name;
    if (s.InMatch()) {
      // As live: the animation runs at the view's tick.
      const double view_tick =
          s.EstimatedServerTick(replay.Time()) - s.InterpolationDelay() * s.TickRate();
      const uint32_t before = animator.Tick();
      if (view_tick > 0.0) animator.Advance(s, static_cast<uint32_t>(view_tick));
      WriteStateLines(states, s, before, animator.Tick());
      howl::WriteFootfallLines(footfalls, animator.TakeFootfalls());
    }
    if (replay.Finished()) break;
  }
  // The ticks the view had not reached when the recording ended.
  const uint32_t before = animator.Tick();
  animator.Advance(replay.session(), replay.session().NewestSnapshotTick());
  WriteStateLines(states, replay.session(), before, animator.Tick());
  howl::WriteFootfallLines(footfalls, animator.TakeFootfalls());
  if (footfalls != nullptr) std::fclose(footfalls);
  if (states != nullptr) std::fclose(states);
  const std::vector<howl::PlayerFidelity> fidelity = animator.Fidelity();

  if (report == "json") {
    nlohmann::json out;
    out["demo"] = path;
    out["source"] = SourceText(demo.header.source);
    out["level"] = demo.header.level;
    out["tick_rate"] = demo.header.tick_rate;
    out["snapshot_rate"] = demo.header.snapshot_rate;
    out["duration_s"] = demo.DurationS();
    out["recorded_by"] = demo.header.player_name;
    out["rigs"] = demo.header.rigs;
    out["players"] = nlohmann::json::array();
    for (const auto& [id, name] : names)
      out["players"].push_back({{"id", id}, {"name", name}, {"score", totals[id]}});
    if (!demo.cut_short.empty()) out["cut_short"] = demo.cut_short;
    out["rounds"] = nlohmann::json::array();
    for (const Round& r : rounds) {
      nlohmann::json round;
      round["round"] = r.number;
      round["players"] = nlohmann::json::array();
      for (const howl::RosterEntry& e : r.scores)
        round["players"].push_back({{"id", e.id}, {"name", e.name}, {"round_score", e.score}});
      out["rounds"].push_back(round);
    }
    out["animation"] = howl::FidelityReport(fidelity);
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("%s demo by %s on %s, %.1f s, %zu players\n", SourceText(demo.header.source),
              demo.header.player_name.c_str(), demo.header.level.c_str(), demo.DurationS(),
              names.size());
  std::printf("animation: %s\n",
              howl::FidelitySummary(howl::FidelityReport(fidelity)["worst"]).c_str());
  std::string scores = "scores:";
  for (const auto& [id, name] : names)
    scores += " " + name + " " + std::to_string(totals[id]);
  std::printf("%s\n", scores.c_str());
  for (const Round& r : rounds) {
    std::string line = "round " + std::to_string(r.number) + ":";
    for (const howl::RosterEntry& e : r.scores)
      line += " " + e.name + " " + std::to_string(e.score);
    std::printf("%s\n", line.c_str());
  }
  return 0;
}
