#include "client/app/app.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "client/anim/fidelity_report.hpp"
#include "client/app/camera.hpp"
#include "client/app/character_set.hpp"
#include "client/app/connection_screen.hpp"
#include "client/app/demo_controls.hpp"
#include "client/app/find_games.hpp"
#include "client/app/frame_builder.hpp"
#include "client/app/frame_hook.hpp"
#include "client/app/frame_stats.hpp"
#include "client/app/game_view.hpp"
#include "client/app/gl.hpp"
#include "client/app/hud.hpp"
#include "client/app/input_map.hpp"
#include "client/app/match_feedback.hpp"
#include "client/app/network_game.hpp"
#include "client/app/platform.hpp"
#include "client/app/renderer.hpp"
#include "client/app/screens.hpp"
#include "client/app/settings.hpp"
#include "client/audio/sound_system.hpp"
#include "client/core/demo_replay.hpp"
#include "client/core/favourites.hpp"
#include "client/core/session.hpp"
#include "common/sim/aim_point.hpp"
#include "common/sim/gun_pose.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl {

namespace {

constexpr float kFixedStep_s = 1.0f / 60.0f;  // seconds a frame advances when the hook fixes steps
constexpr double kMaxStep_s = 0.1;            // longer wall-clock frames are clamped to this

using Clock = std::chrono::steady_clock;

float MsSince(Clock::time_point t0) {
  return std::chrono::duration<float, std::milli>(Clock::now() - t0).count();
}

// The --stats lines of the other players' live animation fidelity (as howl-bot --animate
// reports it).
void PrintFidelity(const std::vector<PlayerFidelity>& players) {
  const nlohmann::json report = FidelityReport(players);
  std::printf("howl: animation fidelity over %s\n", FidelitySummary(report["worst"]).c_str());
  for (const nlohmann::json& p : report["players"]) {
    std::printf("howl:   %-16s %6d ticks  slide %.2f mm  penetration %.1f mm  roll %.3f deg\n",
                p["name"].get<std::string>().c_str(), p["ticks"].get<int>(),
                p["slide_max_mm"].get<double>(), p["penetration_max_mm"].get<double>(),
                p["roll_max_deg"].get<double>());
  }
}

// What the crosshair covers in the frame on screen (the view drawn last, which the player
// clicked on): a target or another player where it is drawn, else the level.
// What a shot can hit as the view draws it: every target and every player but the local one.
struct ViewShots {
  std::vector<ShotTarget> targets;
  std::vector<ShotPlayer> players;
};

ViewShots ShotsOf(const GameView& view) {
  ViewShots out;
  out.targets.reserve(view.targets.size());
  for (const GameTarget& t : view.targets)
    out.targets.push_back({t.position, t.radius});
  for (const GamePlayer& p : view.players) {
    if (!p.is_local && p.id <= 255) out.players.push_back({static_cast<uint8_t>(p.id), p.feet});
  }
  return out;
}

glm::vec3 CrosshairAimPoint(const Ray& ray, const CollisionWorld& world, const GameView& view) {
  const ViewShots shots = ShotsOf(view);
  return AimPointOnRay(world, MoveParams{}, ray.origin, ray.dir, shots.targets, shots.players);
}

int Fail(const std::string& error) {
  std::fprintf(stderr, "howl: %s\n", error.c_str());
  return 1;
}

// New settings from the Settings screen: applied and saved.
void ApplySettings(const Settings& settings, const std::string& settings_path, Platform* platform) {
  platform->SetFullscreen(settings.fullscreen);
  platform->SetVsync(settings.vsync);
  std::string error;
  if (!SaveSettings(settings_path, settings, &error)) {
    std::fprintf(stderr, "howl: %s\n", error.c_str());
  }
}

// The screen's log line, for a player's log and for the tests that drive the screens.
void LogScreen(const ShownScreen& shown) {
  std::printf("howl: screen %s%s%s\n", ScreenName(shown.screen), shown.detail.empty() ? "" : " ",
              shown.detail.c_str());
  std::fflush(stdout);
}

}  // namespace

int RunApp(const AppOptions& opt, FrameHook* hook) {
  FrameHook plain;  // does nothing: the loop plays on the wall clock
  if (hook == nullptr) hook = &plain;
  const bool fixed_steps = hook->FixedSteps();

  // ---- Init ----
  Settings settings;
  const std::string settings_path = SettingsPath();
  std::string error;
  std::vector<std::string> warnings;
  if (!LoadSettings(settings_path, &settings, &error, &warnings)) {
    std::fprintf(stderr, "howl: %s (using defaults)\n", error.c_str());
  }
  for (const std::string& w : warnings)
    std::fprintf(stderr, "howl: %s\n", w.c_str());
  if (opt.fullscreen) settings.fullscreen = true;
  if (opt.mute) settings.mute = true;

  Level level;
  Demo demo;
  if (!opt.demo_path.empty()) {
    // A demo that cannot be played is a bad input, not a failure to start: exit 2.
    if (!LoadDemo(opt.demo_path, &demo, &error) ||
        !LoadDemoLevel(demo.header, "", &level, &error)) {
      std::fprintf(stderr, "howl: %s\n", error.c_str());
      return 2;
    }
    // A recording that did not finish plays to its last whole record; the player is told.
    if (!demo.cut_short.empty()) {
      std::fprintf(stderr, "howl: %s: %s; playing what it holds\n", opt.demo_path.c_str(),
                   demo.cut_short.c_str());
    }
  } else if (!LoadLevel(opt.level_path, &level, &error)) {
    return Fail(error);
  }
  CollisionWorld world;
  world.Build(level.positions, level.indices);
  // The character is loaded before any window opens so a bad file fails fast and cleanly.
  std::unique_ptr<CharacterSet> characters = LoadWolf(opt.character_path, &world, &error);
  if (!characters) return Fail(error);

  // The game starts before the window opens: a bad --connect fails without one, and the
  // server hears from us while the window and the renderer start.
  OrbitCamera camera;
  NetworkGameConfig net;
  net.connect = opt.connect;
  net.name = opt.name;
  net.bots = opt.bots;
  net.bot_fire_interval_s = opt.bot_fire_interval_s;
  net.bot_skill = opt.bot_skill;
  net.level_path = opt.level_path;
  net.record_path = opt.record_path;
  net.record_rigs = {DemoRigName(opt.character_path)};
  if (!opt.demo_path.empty()) net.demo = &demo;
  hook->Prepare(world, &net, &camera);
  auto game = std::make_unique<NetworkGame>(level, world);
  if (!game->Start(net, &error)) {
    return Fail(net.connect.empty() ? error : "cannot connect: " + net.connect + ": " + error);
  }
  // The launch --connect: until its match is reached, its end is the process's (exit 1, one
  // line), as a script that starts howl expects; later ends show the connection screen.
  bool launch_connect = !net.connect.empty();
  NetworkGameConfig current = net;  // the game playing, for Reconnect
  bool game_over = false;           // it ended; the connection screen says how
  ScreenStack screens;
  ConnectionScreen connection;
  ShownScreen logged;  // the top screen last logged
  DemoControls demo_controls;
  int64_t demo_followed_id = -1;  // the player the demo camera last followed; -1 none
  if (game->Watching()) game->SeekDemo(opt.demo_seek_s);
  if (!level.spawns.empty()) camera.SetYaw(level.spawns[0].yaw);

  Platform platform;
  WindowConfig window;
  window.width = opt.width;
  window.height = opt.height;
  window.fullscreen = settings.fullscreen && !fixed_steps;
  window.vsync = settings.vsync && !fixed_steps;  // fixed steps run as fast as they can
  window.samples = fixed_steps ? 0 : 4;
  if (!platform.Open(window, &error)) return Fail(error);
  std::string gl_version, gl_renderer;
  if (!gl::CheckContext(&gl_version, &gl_renderer, &error)) return Fail(error);
  std::printf("howl: OpenGL %s on %s\n", gl_version.c_str(), gl_renderer.c_str());

  Renderer renderer;
  if (!renderer.Init(opt.shader_dir, &error)) return Fail(error);
  renderer.SetLevel(level);
  renderer.SetCharacterModel(characters->mesh());
  Hud hud;
  if (!hud.Init(&platform, &error)) return Fail(error);
  SoundSystem sound;
  SoundSystemOptions sound_options;
  sound_options.sound_dir = opt.sound_dir;
  sound_options.log = opt.audio_log;
  sound.Start(sound_options);
  std::vector<PlayerFeet> feet;

  FindGamesScreen find_games;
  BrowserOptions browser;
  browser.discovery_port = opt.discovery_port;
  browser.lan_addresses = opt.lan_addresses;
  find_games.Init(browser, FavouritesPath());
  if (opt.find_games) {
    find_games.Open(platform.TimeS());
    screens.Push(Screen::kFindGames);
  }

  const glm::vec3 arena_middle = (level.bounds_min + level.bounds_max) * 0.5f;
  bool debug_view = opt.debug_view;
  FrameStats stats(game->EmbeddedServerCpuMs());
  FrameTimes times;
  MatchFeedback feedback;  // the HUD's hit marker, "+1"s, feed and banner, from the events
  std::vector<CharacterPose> poses;
  std::vector<PlayerFidelity> fidelity;
  double fidelity_refresh_s = 0.0;
  RenderFrame frame;
  double last_time = platform.TimeS();

  for (int frame_index = 0; !platform.ShouldClose(); ++frame_index) {
    const Clock::time_point frame_start = Clock::now();
    // ---- Update ----
    platform.PollEvents();
    const InputState& input = platform.input();
    const double now = platform.TimeS();
    // Effects (laser fades) use the step; a network game itself runs on the wall clock, and
    // animation follows whichever clock moves the players.
    const float wall_dt = static_cast<float>(std::clamp(now - last_time, 0.0, kMaxStep_s));
    const float dt = fixed_steps ? kFixedStep_s : wall_dt;
    const float anim_dt = game->UsesWallClock() ? wall_dt : dt;
    last_time = now;
    const float fov_deg = settings.camera.fov_deg;  // the HUD may change it, after its last use
    const glm::ivec2 fb = platform.FramebufferSize();
    const glm::vec2 window_px(static_cast<float>(std::max(fb.x, 1)),
                              static_cast<float>(std::max(fb.y, 1)));

    if (hud.CapturingKey()) {
      hud.OfferKey(input.last_key_pressed);
    } else {
      const ToggleKeys toggles = MapToggleKeys(input, settings.keys);
      // Esc closes the top screen; over the game alone it opens the menu.
      if (toggles.menu) {
        if (screens.Top() == Screen::kNone) {
          screens.Push(Screen::kMenu);
        } else if (screens.Top() == Screen::kSettings) {
          ApplySettings(settings, settings_path, &platform);  // as its Back button does
          screens.Pop();
        } else {
          if (screens.Top() == Screen::kFindGames) find_games.Close();
          screens.Pop();
        }
      }
      if (toggles.debug_view) debug_view = !debug_view;
      if (toggles.net_graph) hud.ToggleNetGraph();
      if (toggles.fidelity) hud.ToggleFidelity();
      if (toggles.swap_shoulder) camera.SwapShoulder();
    }
    const bool playing = screens.Empty();
    const bool mouse_free = playing && !hud.WantsMouse();
    camera.Update(input, settings.camera, window_px, mouse_free, dt);

    const FrameGate gate = hook->Gate(*game, now, dt);
    if (gate == FrameGate::kStop) break;

    glm::vec2 cursor = input.mouse_px;
    PlayerCommand command =
        MapCommand(input, settings.keys, camera.yaw(), playing && !hud.CapturingKey(), mouse_free);
    FrameSteer steer;
    steer.view = &game->view();
    steer.local = LocalPlayer(game->view());
    steer.window_px = window_px;
    steer.fov_deg = fov_deg;
    steer.camera = &camera;
    steer.command = &command;
    steer.cursor_px = &cursor;
    hook->Steer(&steer);
    command.aim_point =
        steer.aim_point
            ? *steer.aim_point
            : CrosshairAimPoint(camera.ScreenRay(cursor, window_px, fov_deg), world, game->view());
    // A target beside the player is beyond the gun's turn from the camera's facing: the body
    // turns to it, and the keys still move along the camera.
    if (steer.local != nullptr)
      FaceBody(FacingForAim(steer.local->feet, command.yaw, command.aim_point), &command);

    if (game->Watching() && playing) demo_controls.Apply(input, camera.yaw(), dt, game.get());
    Clock::time_point t0 = Clock::now();
    game->Update(command, dt);
    times.net_ms = static_cast<float>(game->LastNetMs());
    times.simulation_ms = MsSince(t0) - times.net_ms;
    feedback.Update(game->view().events, dt);
    if (!game_over && game->End() != GameEnd::kPlaying) {
      const EndWords words = DescribeEnd(game->End(), game->Address(), game->RefusalText());
      if (launch_connect && !game->ReachedMatch()) {
        std::fprintf(stderr, "howl: cannot connect: %s\n", words.message.c_str());
        return 1;
      }
      // The game is over, not the program: the player chooses what comes next.
      std::printf("howl: %s\n", EndLine(words).c_str());
      game_over = true;
      connection.Show(words);
      find_games.Close();
      screens.Reset(Screen::kConnection);
    }
    if (game->ReachedMatch()) launch_connect = false;

    t0 = Clock::now();
    const GameView& view = game->view();
    characters->Retain(view.players);
    characters->MeasureFidelity(opt.stats || hud.FidelityShown());
    if (const ClientSession* session = game->Session(); session != nullptr && session->InMatch())
      characters->AdvanceTicks(*session, view.render_tick, view.own_fraction);
    poses.resize(view.players.size());
    for (size_t i = 0; i < view.players.size(); ++i) {
      characters->Animate(view.players[i], anim_dt, &poses[i]);
    }
    times.animation_ms = MsSince(t0);

    if (const GamePlayer* local = LocalPlayer(view)) {
      camera.FollowPlayer(local->feet, arena_middle, fov_deg, &world);
    } else if (game->Watching()) {
      const glm::vec3 focus = demo_controls.Focus(view);
      // A newly followed player is seen from behind, along its facing: the way it came is open
      // ground, where the camera's old angle could put a platform between them.
      const GamePlayer* followed = demo_controls.Followed(view);
      const int64_t followed_id = followed != nullptr ? followed->id : -1;
      if (followed != nullptr && followed_id != demo_followed_id) camera.SetYaw(followed->yaw);
      demo_followed_id = followed_id;
      camera.FollowPlayer(focus, arena_middle, fov_deg, &world);
    }

    // Sound hears from the camera. A frame that is only advanced plays none (the check mode's
    // staging), but its footfalls still count.
    feet.resize(view.players.size());
    for (size_t i = 0; i < view.players.size(); ++i)
      feet[i] = {view.players[i].id, poses[i].feet};
    const glm::mat4 eye_view = camera.View();
    SoundSystem::Listener listener;
    listener.position = camera.eye();
    listener.forward = -glm::vec3(eye_view[0][2], eye_view[1][2], eye_view[2][2]);
    listener.up = glm::vec3(eye_view[0][1], eye_view[1][1], eye_view[2][1]);
    sound.Update(view, feet, listener, settings.mute ? 0.0f : settings.volume,
                 gate != FrameGate::kAdvance);

    // A frame the hook does not want drawn only advances the game (a staged scene gets ready in
    // game time, at the speed of the simulation rather than of software GL).
    if (gate == FrameGate::kAdvance) {
      stats.AddUndrawn(game->EmbeddedServerCpuMs());
      continue;
    }

    // ---- Draw ----
    t0 = Clock::now();
    BuildRenderFrame(view, poses, camera, window_px.x / window_px.y, fov_deg, debug_view, &frame);
    renderer.Draw(frame, fb.x, fb.y);

    HudInput hud_in;
    hud_in.game = &view;
    hud_in.cursor_px = cursor;
    if (const GamePlayer* local = LocalPlayer(view)) {
      // The shot goes from the gun to the aim point; something in between takes it: the
      // level, or a target or player other than the one under the crosshair.
      const GunPose gun = ComputeGunPose(local->feet, command.yaw, command.aim_point);
      const ViewShots shots = ShotsOf(view);
      const Ray eye = camera.ScreenRay(cursor, window_px, fov_deg);
      glm::vec3 stop;
      if (GunLineBlocked(world, MoveParams{}, eye.origin, eye.dir, gun, command.aim_point,
                         shots.targets, shots.players, &stop)) {
        hud_in.shot_blocked = camera.WorldToScreen(stop, window_px, fov_deg, &hud_in.blocked_px);
      }
    }
    hud_in.feedback = &feedback;
    if (game->Watching()) hud_in.followed = demo_controls.Followed(view);
    for (const ScorePopup& p : feedback.popups()) {
      ScorePopupPx px{glm::vec2(0.0f), p.age_s};
      if (camera.WorldToScreen(p.world, window_px, fov_deg, &px.pixel)) hud_in.popups.push_back(px);
    }
    hud_in.show_scoreboard = playing && input.KeyDown(settings.keys.scoreboard);
    hud_in.debug_view = debug_view;
    // Measured while shown (or for --stats); the overlay copies it at most twice a second.
    if (fidelity_refresh_s <= 0.0) {
      fidelity = characters->Fidelity();
      fidelity_refresh_s = 0.5;
    }
    fidelity_refresh_s -= dt;
    hud_in.fidelity = &fidelity;
    hud_in.screen = screens.Top();
    hud_in.times = times;
    hud_in.tags = BuildNameTags(view, poses, camera, window_px, fov_deg);
    HudActions actions = hud.Build(hud_in, &settings);
    ShownScreen shown = std::move(actions.shown);
    std::string join;
    ConnectionChoice choice = ConnectionChoice::kNone;
    if (screens.Top() == Screen::kFindGames) join = find_games.Build(now, &shown);
    if (screens.Top() == Screen::kConnection) choice = connection.Build(&shown);
    hud.Render();
    RecordWindows(&shown);
    times.render_ms = MsSince(t0);
    if (shown.screen != logged.screen || shown.detail != logged.detail) LogScreen(shown);
    logged = shown;

    // What the player chose on the screens this frame.
    if (actions.settings_changed) ApplySettings(settings, settings_path, &platform);
    if (actions.resume || actions.close_settings) screens.Pop();
    if (actions.open_settings) screens.Push(Screen::kSettings);
    if (actions.quit || choice == ConnectionChoice::kQuit) platform.RequestClose();
    if (actions.disconnect) {
      game->Disconnect();
      launch_connect = false;
      game_over = true;
      const EndWords words = DescribeEnd(GameEnd::kLeft, game->Address(), "");
      std::printf("howl: %s\n", EndLine(words).c_str());
      connection.Show(words);
      screens.Reset(Screen::kConnection);
    }
    if (actions.find_games || actions.disconnect || choice == ConnectionChoice::kFindGames) {
      find_games.Open(now);
      screens.Push(Screen::kFindGames);
    }
    if (screens.Top() == Screen::kFindGames && !find_games.IsOpen()) screens.Pop();  // its Close
    // A join or a reconnect starts the new game before the old one is left, so one that cannot
    // start keeps the player where they were.
    if (!join.empty() || choice == ConnectionChoice::kReconnect) {
      NetworkGameConfig next_config = current;
      if (!join.empty()) {
        next_config.connect = join;
        next_config.bot_steering = nullptr;
      }
      auto next = std::make_unique<NetworkGame>(level, world);
      if (next->Start(next_config, &error)) {
        game->Disconnect();
        game = std::move(next);
        current = next_config;
        game_over = false;
        launch_connect = false;
        feedback = MatchFeedback{};
        stats.AddUndrawn(game->EmbeddedServerCpuMs());  // the new game's server CPU starts at 0
        find_games.Close();
        screens.Reset(Screen::kNone);
      } else if (!join.empty()) {
        find_games.SetError("cannot join " + join + ": " + error);
      } else {
        connection.SetError("cannot reconnect: " + error);
      }
    }

    hook->Shown(shown);
    const FrameEnd end = hook->AfterDraw(fb);
    if (end == FrameEnd::kAbort) return hook->ExitCode();
    t0 = Clock::now();
    platform.SwapBuffers();
    const float present_ms = MsSince(t0);
    times.frame_ms = MsSince(frame_start);
    stats.AddDrawn(frame_index, times, present_ms, game->EmbeddedServerCpuMs());
    if (end == FrameEnd::kLast) break;
  }

  // ---- Shutdown ----
  if (opt.stats) {
    stats.Print(game->view().players.size());
    PrintFidelity(characters->Fidelity());
  }
  // Fixed steps end a recorded run (the check mode): its last frames' sounds play out.
  if (fixed_steps) sound.Drain(2.0);
  hud.Shutdown();
  return hook->ExitCode();
}

}  // namespace howl
