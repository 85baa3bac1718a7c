// howl-bot: headless bot clients (many in one process, each its own ENet host) for tests, load
// and soak. They walk the arena, choose an inactive target in sight, turn to it and fire, as
// well as --bot-skill lets them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "client/anim/fidelity_report.hpp"
#include "client/anim/tick_animator.hpp"
#include "client/bot/bot_player.hpp"
#include "client/core/session.hpp"
#include "common/core/flag_parse.hpp"
#include "common/core/log.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace {

double NowSeconds() {
  using Clock = std::chrono::steady_clock;
  static const Clock::time_point start = Clock::now();
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// After --duration the bots hold fire and play on until the server has answered every shot they
// fired, so the report and the server's log count the same shots; at most this long, seconds.
constexpr double kDrainTimeout_s = 3.0;
// ...and at least this long, so the events the server sent after a shot's answer (its score) are
// in too.
constexpr double kDrainMinimum_s = 0.25;
// The loop's sleep between steps: well under the shortest tick (240 Hz).
constexpr double kStep_s = 0.002;

// SIGINT or SIGTERM: end as --duration does (hold fire, drain, report), so a caller that does
// not know how long to play still gets the report.
volatile std::sig_atomic_t g_stop_requested = 0;

void RequestStop(int) {
  g_stop_requested = 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string connect = "127.0.0.1:7777";
  int count = 1;
  double duration = 10.0;
  uint32_t seed = 1;
  std::string report;
  std::string level_path = std::string(HOWL_ASSET_DIR) + "/levels/arena.gltf";
  std::string name_prefix = "bot";
  int protocol_version = howl::kProtocolVersion;
  bool quiet = false;
  bool idle = false;
  float skill = howl::kDefaultBotSkill;

  CLI::App app{"howl-bot: headless bot clients for howl"};
  app.add_option("--connect", connect, "server address HOST:PORT");
  app.add_option("--count", count, "number of bots in this process")->check(CLI::Range(1, 256));
  app.add_option("--duration", duration, "seconds to play, then leave")
      ->check(CLI::Range(0.1, 86400.0));
  app.add_option("--seed", seed, "random seed for the bots' choices");
  app.add_option("--report", report, "print a report at exit")->check(CLI::IsMember({"json"}));
  app.add_option("--level", level_path, "level file, for line of sight and prediction");
  app.add_option("--name", name_prefix, "name prefix; bots are PREFIX-0, PREFIX-1, ...");
  app.add_option("--protocol-version", protocol_version,
                 "protocol version to announce (tests use a wrong one to check refusal)")
      ->check(CLI::Range(0, 65535));
  app.add_flag("--quiet", quiet, "no event lines on stderr");
  double connect_timeout = 10.0;
  app.add_option("--connect-timeout", connect_timeout, "seconds to wait for the server to answer")
      ->check(CLI::Range(0.5, 600.0));
  app.add_flag("--idle", idle, "stand still and never fire (to measure idle bandwidth)");
  app.add_option("--bot-skill", skill,
                 "0 to 1: reaction time, aim error, turn rate and target choice (1: the best)")
      ->check(CLI::Range(0.0f, 1.0f));
  std::string record_path;
  app.add_option("--record", record_path,
                 "write the first bot's connection to this demo file (play it with howl-demo)");
  bool animate = false;
  app.add_flag("--animate", animate,
               "animate every player each bot sees, on server ticks, and report the fidelity");
  std::string rig_path = std::string(HOWL_ASSET_DIR) + "/characters/wolf.rig.json";
  app.add_option("--rig", rig_path, "rig profile the players are animated with (--animate)");
  std::string footfalls_path;
  app.add_option("--footfalls", footfalls_path,
                 "with --animate: write the first bot's footfalls of the others, a JSON line each");
  if (const auto exit_code = howl::ParseFlags(app, argc, argv)) return *exit_code;

  howl::Level level;
  std::string error;
  if (!howl::LoadLevel(level_path, &level, &error)) {
    std::fprintf(stderr, "howl-bot: %s\n", error.c_str());
    return 1;
  }
  howl::CollisionWorld world;
  world.Build(level.positions, level.indices);

  howl::CharacterRig rig;
  std::FILE* footfalls = nullptr;
  if (animate) {
    if (!howl::CharacterRig::Load(rig_path, &rig, &error)) {
      std::fprintf(stderr, "howl-bot: %s\n", error.c_str());
      return 1;
    }
    if (!footfalls_path.empty()) {
      footfalls = std::fopen(footfalls_path.c_str(), "w");
      if (footfalls == nullptr) {
        std::fprintf(stderr, "howl-bot: %s: cannot create\n", footfalls_path.c_str());
        return 1;
      }
    }
  }

  howl::ConnectOptions options;
  options.hello_version = static_cast<uint16_t>(protocol_version);
  options.connect_timeout_s = connect_timeout;
  options.bot = true;
  if (protocol_version != howl::kProtocolVersion) {
    options.connect_data =
        (uint32_t{howl::kProtocolMagic} << 16) | static_cast<uint16_t>(protocol_version);
  }

  howl::BotOptions bot_options;
  bot_options.idle = idle;
  bot_options.skill = skill;
  options.measure_hit_agreement = true;
  std::vector<std::unique_ptr<howl::BotPlayer>> bots;
  std::vector<std::unique_ptr<howl::TickAnimator>> animators;
  for (int i = 0; i < count; ++i) {
    auto bot = std::make_unique<howl::BotPlayer>(
        &world, &level, seed * 7919u + static_cast<uint32_t>(i), bot_options);
    const std::string name = name_prefix + "-" + std::to_string(i);
    if (i == 0 && !record_path.empty()) {
      bot->session().RecordTo(std::make_unique<howl::DemoRecorder>(
          record_path, std::vector<std::string>{howl::DemoRigName(rig_path)}));
    }
    if (!bot->session().Connect(connect, name, options, NowSeconds(), &error)) {
      std::fprintf(stderr, "howl-bot: %s\n", error.c_str());
      return 1;
    }
    bots.push_back(std::move(bot));
    if (animate) {
      animators.push_back(std::make_unique<howl::TickAnimator>(&rig, &world));
      animators.back()->RecordFootfalls(i == 0 && footfalls != nullptr);
    }
  }

  std::signal(SIGINT, RequestStop);
  std::signal(SIGTERM, RequestStop);
  const double start = NowSeconds();
  bool draining = false;
  double drain_deadline = 0.0;
  for (;;) {
    const double now = NowSeconds();
    if (!draining && (now - start >= duration || g_stop_requested)) {
      draining = true;
      drain_deadline = now + kDrainTimeout_s;
      for (auto& bot : bots)
        bot->HoldFire();
    }
    bool answered = true;
    bool any_alive = false;
    for (auto& bot : bots) {
      howl::ClientSession& s = bot->session();
      const howl::ConnectionState before = s.State();
      bot->Step(now);
      if (s.State() != before && !quiet) {
        std::string line = s.Name() + " " + howl::StateText(s.State());
        if (s.State() == howl::ConnectionState::kRefused) {
          line += std::string(": ") + howl::ReasonText(s.Reason());
        } else if (s.State() == howl::ConnectionState::kTimedOut && !bot->Failure().empty()) {
          line += ": " + bot->Failure() + " at " + connect;
        }
        howl::LogLine("bot", line, stderr);
      }
      if (animate && s.InMatch()) {
        howl::TickAnimator& anim = *animators[static_cast<size_t>(&bot - bots.data())];
        // The ticks the view has reached: the animation runs where the player's eye is.
        const double view_tick = s.EstimatedServerTick(now) - s.InterpolationDelay() * s.TickRate();
        if (view_tick > 0.0) anim.Advance(s, static_cast<uint32_t>(view_tick));
        howl::WriteFootfallLines(footfalls, anim.TakeFootfalls());
      }
      any_alive = any_alive || (!bot->Lost() && !bot->MatchOver());
      if (!bot->Lost() && s.InMatch() && !s.ShotsAnswered()) answered = false;
      for (const howl::ScoreEvent& e : s.TakeScores()) {
        if (e.player == s.PlayerId() && !quiet) {
          howl::LogLine("bot",
                        s.Name() + " scored " +
                            level.targets[e.target % level.targets.size()].name +
                            " total=" + std::to_string(e.score),
                        stderr);
        }
      }
      for (const howl::RoundEvent& e : s.TakeRounds()) {
        if (!quiet && &bot == &bots.front()) {
          howl::LogLine("bot",
                        std::string("round ") + std::to_string(e.round) +
                            (e.phase == howl::RoundPhase::kPlaying ? " started" : " ended"),
                        stderr);
        }
      }
      s.TakeShots();
    }
    // Nothing left to do once every bot has failed.
    if (!any_alive) break;
    if (draining && ((answered && now >= drain_deadline - kDrainTimeout_s + kDrainMinimum_s) ||
                     now >= drain_deadline)) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(kStep_s));
  }
  const double elapsed = std::min(NowSeconds() - start, std::max(duration, 1e-3));

  // Final state is read before leaving, so "connected" means connected through the whole run.
  nlohmann::json out;
  out["bots"] = nlohmann::json::array();
  bool all_ok = true;
  uint64_t total_score = 0, total_shots = 0, total_hits = 0, total_snapshots = 0;
  double total_in = 0, total_out = 0, total_payload = 0;
  uint64_t view_hits = 0, view_confirmed = 0, underruns = 0, reconciliations = 0;
  double error_sum = 0.0, error_max = 0.0;
  uint64_t beams_checked = 0, beams_off = 0;
  double beam_error_max = 0.0;
  uint64_t unanswered = 0;
  std::vector<howl::PlayerFidelity> all_fidelity;
  for (auto& bot : bots) {
    howl::ClientSession& s = bot->session();
    s.Poll(NowSeconds());
    // A bot whose match the server ended as planned stayed connected as long as there was one.
    const bool connected =
        bot->EverConnected() && !bot->Lost() && (s.InMatch() || bot->MatchOver());
    if (!connected) all_ok = false;
    if (connected && !s.ShotsAnswered()) ++unanswered;
    const howl::SessionStats& st = s.Stats();
    nlohmann::json b;
    b["name"] = s.Name();
    b["skill"] = skill;
    b["id"] = s.PlayerId();
    b["connected"] = connected;
    b["match_over"] = bot->MatchOver();
    if (!connected) {
      b["failure"] = bot->Failure().empty() ? howl::StateText(s.State()) : bot->Failure();
    }
    b["shots_answered"] = s.ShotsAnswered();
    b["score"] = s.Score();
    b["shots"] = st.shots_server;
    b["shots_sent"] = st.shots_fired;
    b["hits"] = st.hits_server;
    b["rtt_ms"] = s.RttMs();
    b["bytes_in_per_s"] = static_cast<double>(st.bytes_in) / elapsed;
    b["bytes_out_per_s"] = static_cast<double>(st.bytes_out) / elapsed;
    b["snapshots"] = st.snapshots;
    b["interpolation_underruns"] = st.interpolation_underruns;
    b["snapshot_payload_bytes_per_s"] = static_cast<double>(st.snapshot_payload_bytes) / elapsed;
    b["snapshots_without_baseline"] = st.snapshots_without_baseline;
    b["client_view_hits"] = st.client_view_hits;
    b["client_view_hits_confirmed"] = st.client_view_hits_confirmed;
    b["prediction_error_mean_m"] =
        st.reconciliations > 0 ? st.prediction_error_sum / st.reconciliations : 0.0;
    b["prediction_error_max_m"] = st.prediction_error_max;
    b["beam_origins_checked"] = st.beam_origins_checked;
    b["beam_origins_off_by_more_than_1cm"] = st.beam_origins_off;
    b["beam_origin_error_max_m"] = st.beam_origin_error_max;
    if (animate) {
      const std::vector<howl::PlayerFidelity> fidelity =
          animators[static_cast<size_t>(&bot - bots.data())]->Fidelity();
      b["animation"] = howl::FidelityReport(fidelity);
      all_fidelity.insert(all_fidelity.end(), fidelity.begin(), fidelity.end());
    }
    out["bots"].push_back(b);
    total_score += s.Score();
    total_shots += st.shots_server;
    total_hits += st.hits_server;
    total_snapshots += st.snapshots;
    total_in += static_cast<double>(st.bytes_in) / elapsed;
    total_out += static_cast<double>(st.bytes_out) / elapsed;
    total_payload += static_cast<double>(st.snapshot_payload_bytes) / elapsed;
    view_hits += st.client_view_hits;
    view_confirmed += st.client_view_hits_confirmed;
    underruns += st.interpolation_underruns;
    reconciliations += st.reconciliations;
    error_sum += st.prediction_error_sum;
    error_max = std::max(error_max, st.prediction_error_max);
    beams_checked += st.beam_origins_checked;
    beams_off += st.beam_origins_off;
    beam_error_max = std::max(beam_error_max, st.beam_origin_error_max);
  }
  const double n = static_cast<double>(bots.size());
  out["totals"] = {
      {"bots", bots.size()},
      {"connected", all_ok},
      {"score", total_score},
      {"shots", total_shots},
      {"hits", total_hits},
      {"snapshots", total_snapshots},
      {"bytes_in_per_s_mean", total_in / n},
      {"bytes_out_per_s_mean", total_out / n},
      {"snapshot_payload_bytes_per_s_mean", total_payload / n},
      {"client_view_hits", view_hits},
      {"client_view_hits_confirmed", view_confirmed},
      // null when no shot hit on a bot's own view: there is nothing to agree on.
      {"hit_agreement", view_hits > 0 ? nlohmann::json(static_cast<double>(view_confirmed) /
                                                       static_cast<double>(view_hits))
                                      : nlohmann::json(nullptr)},
      {"bots_with_unanswered_shots", unanswered},
      {"interpolation_underruns_per_min", static_cast<double>(underruns) / n / (elapsed / 60.0)},
      {"prediction_error_mean_m",
       reconciliations > 0 ? error_sum / static_cast<double>(reconciliations) : 0.0},
      {"prediction_error_max_m", error_max},
      // Each own laser's start (the predicted gun) against the server's ray origin.
      {"beam_origins_checked", beams_checked},
      {"beam_origins_off_by_more_than_1cm", beams_off},
      {"beam_origin_error_max_m", beam_error_max},
      {"duration_s", elapsed}};
  if (animate) out["totals"]["animation"] = howl::FidelityReport(all_fidelity)["worst"];
  if (footfalls != nullptr) std::fclose(footfalls);
  for (auto& bot : bots)
    bot->session().Disconnect();
  // Let the disconnects be acknowledged together rather than one bot at a time.
  const double leave_deadline = NowSeconds() + 0.2;
  while (NowSeconds() < leave_deadline) {
    for (auto& bot : bots)
      bot->session().Poll(NowSeconds());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!record_path.empty()) {
    std::string demo_error;
    if (!bots.front()->session().FinishRecording(&demo_error)) {
      std::fprintf(stderr, "howl-bot: %s\n", demo_error.c_str());
      all_ok = false;
    } else if (!bots.front()->session().Recorder()->Begun()) {
      std::fprintf(stderr, "howl-bot: %s: not written, the bot never joined the match\n",
                   record_path.c_str());
      all_ok = false;
    }
  }
  bots.clear();

  if (report == "json") {
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("%zu bots, %s, total score %llu, shots %llu, hits %llu\n", static_cast<size_t>(n),
                all_ok ? "all stayed connected" : "some were not connected",
                static_cast<unsigned long long>(total_score),
                static_cast<unsigned long long>(total_shots),
                static_cast<unsigned long long>(total_hits));
  }
  return all_ok ? 0 : 2;
}
