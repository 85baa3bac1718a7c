#include "client/app/app.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include <stb_image_write.h>

#include <glm/gtc/matrix_transform.hpp>

#include "client/app/camera.hpp"
#include "client/app/character_set.hpp"
#include "client/app/game_view.hpp"
#include "client/app/gl.hpp"
#include "client/app/hud.hpp"
#include "client/app/network_game.hpp"
#include "client/app/platform.hpp"
#include "client/app/renderer.hpp"
#include "client/app/settings.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl {

namespace {

constexpr float kAimRange = 100.0f;   // metres, matches the shot range
constexpr float kLaserFade_s = 0.2f;  // seconds a laser takes to fade out
constexpr float kFocusHeight = 1.5f;  // metres above the feet the camera orbits
constexpr int kScriptFireLead = 6;    // frames before the last one the scripted shot fires
constexpr float kScriptFireMinDistance = 4.0f;  // metres: the scripted shot's beam must show
// Seconds the check mode waits for the match (and a staged scene) before counting frames, both
// on the game's clock and on the wall clock (a remote server runs on the latter).
constexpr double kReadyTimeout_s = 30.0;

using Clock = std::chrono::steady_clock;

float MsSince(Clock::time_point t0) {
  return std::chrono::duration<float, std::milli>(Clock::now() - t0).count();
}

// Fur tints (multiplying the model's colours). The local player is a saturated fox orange that
// nothing in the arena shares, so you find yourself at a glance (and the screenshot test finds
// wolves); the others wear natural wolf coats.
glm::vec3 PlayerTint(const GamePlayer& p) {
  static const glm::vec3 kCoats[] = {{1.0f, 1.0f, 1.0f},   {1.7f, 1.62f, 1.5f},
                                     {0.55f, 0.55f, 0.6f}, {1.45f, 1.05f, 0.75f},
                                     {1.2f, 1.25f, 1.45f}, {1.3f, 1.15f, 1.0f}};
  if (p.is_local) return glm::vec3(2.3f, 1.0f, 0.3f);
  return kCoats[p.id % std::size(kCoats)];
}

bool WritePng(const std::string& path, int width, int height, std::string* error) {
  std::vector<uint8_t> rgba;
  gl::ReadPixels(width, height, &rgba);
  for (size_t i = 3; i < rgba.size(); i += 4)
    rgba[i] = 255;  // the window's alpha is meaningless
  if (!stbi_write_png(path.c_str(), width, height, 4, rgba.data(), width * 4)) {
    *error = path + ": cannot write PNG";
    return false;
  }
  return true;
}

struct PhaseTotals {
  double net_ms = 0, simulation_ms = 0, animation_ms = 0, render_ms = 0, present_ms = 0;
  double server_cpu_ms = 0;  // the local match's server ticks, part of simulation
  double frame_ms = 0;
  int frames = 0;
};

}  // namespace

int RunApp(const AppOptions& opt) {
  Settings settings;
  const std::string settings_path = SettingsPath();
  std::string error;
  if (!LoadSettings(settings_path, &settings, &error)) {
    std::fprintf(stderr, "howl: %s (using defaults)\n", error.c_str());
  }
  if (opt.fullscreen) settings.fullscreen = true;
  const bool check_mode = opt.frames > 0;

  Level level;
  if (!LoadLevel(opt.level_path, &level, &error)) {
    std::fprintf(stderr, "howl: %s\n", error.c_str());
    return 1;
  }
  CollisionWorld world;
  world.Build(level.positions, level.indices);
  // The character is loaded before any window opens so a bad file fails fast and cleanly.
  std::unique_ptr<CharacterSet> characters = LoadWolf(opt.character_path, &world, &error);
  if (!characters) {
    std::fprintf(stderr, "howl: %s\n", error.c_str());
    return 1;
  }

  Platform platform;
  WindowConfig window;
  window.width = opt.width;
  window.height = opt.height;
  window.fullscreen = settings.fullscreen && !check_mode;
  window.vsync = settings.vsync && !check_mode;  // the check mode runs as fast as it can
  window.samples = check_mode ? 0 : 4;  // software GL in the check mode pays dearly for MSAA
  if (!platform.Open(window, &error)) {
    std::fprintf(stderr, "howl: %s\n", error.c_str());
    return 1;
  }
  std::string gl_version, gl_renderer;
  if (!gl::CheckContext(&gl_version, &gl_renderer, &error)) {
    std::fprintf(stderr, "howl: %s\n", error.c_str());
    return 1;
  }
  std::printf("howl: OpenGL %s on %s\n", gl_version.c_str(), gl_renderer.c_str());

  Renderer renderer;
  if (!renderer.Init(opt.shader_dir, &error)) {
    std::fprintf(stderr, "howl: %s\n", error.c_str());
    return 1;
  }
  renderer.SetLevel(level);

  renderer.SetCharacterModel(characters->mesh());

  Hud hud;
  if (!hud.Init(&platform, &error)) {
    std::fprintf(stderr, "howl: %s\n", error.c_str());
    return 1;
  }

  std::unique_ptr<SceneDirector> scene;
  if (opt.scene != SceneKind::kNone) {
    scene = std::make_unique<SceneDirector>(opt.scene, world, 1 + opt.bots);
  }
  NetworkGameConfig net;
  net.connect = opt.connect;
  net.name = opt.name;
  net.bots = opt.bots;
  net.bot_fire_interval_s = opt.bot_fire_interval_s;
  net.level_path = opt.level_path;
  net.scene = scene.get();
  auto game = std::make_unique<NetworkGame>(level, world);
  if (!game->Start(net, &error)) {
    std::fprintf(stderr, "howl: %s\n", error.c_str());
    return 1;
  }

  OrbitCamera camera;
  if (!level.spawns.empty()) camera.SetYaw(level.spawns[0].yaw);
  bool debug_view = opt.debug_view;
  PhaseTotals totals;
  FrameTimes times;
  std::vector<CharacterPose> poses;
  RenderFrame frame;
  double last_time = platform.TimeS();
  int script_target = -1;
  bool camera_placed = false;
  // The check mode counts its --frames from when the local player is in the match and a staged
  // scene stands; until then frames run uncounted.
  int counted = 0;
  bool counting = !check_mode;
  bool ready_timed_out = false;
  const double ready_deadline_s = platform.TimeS() + kReadyTimeout_s;
  double game_clock_s = 0.0;  // seconds of game time the loop has advanced
  double last_server_cpu_ms = game->EmbeddedServerCpuMs();
  int exit_code = 0;

  for (int frame_index = 0; !platform.ShouldClose(); ++frame_index) {
    const Clock::time_point frame_start = Clock::now();
    // ---- Update ----
    platform.PollEvents();
    const InputState& input = platform.input();
    const double now = platform.TimeS();
    // The check mode steps a fixed 1/60 s so its pictures do not depend on the machine's speed.
    // Effects (laser fades) always use it; a network game itself runs on the wall clock, and
    // animation follows whichever clock moves the players.
    const float wall_dt = static_cast<float>(std::clamp(now - last_time, 0.0, 0.1));
    const float dt = check_mode ? 1.0f / 60.0f : wall_dt;
    const float anim_dt = game->UsesWallClock() ? wall_dt : dt;
    last_time = now;
    const glm::ivec2 fb = platform.FramebufferSize();
    const glm::vec2 window_px(static_cast<float>(std::max(fb.x, 1)),
                              static_cast<float>(std::max(fb.y, 1)));

    if (hud.CapturingKey()) {
      hud.OfferKey(input.last_key_pressed);
    } else {
      if (input.KeyPressed(kKeyEscape)) hud.SetMenuOpen(!hud.menu_open());
      if (input.KeyPressed(settings.keys.debug_view)) debug_view = !debug_view;
      if (input.KeyPressed(settings.keys.net_graph)) hud.ToggleNetGraph();
    }
    const bool playing = !hud.menu_open();
    const bool mouse_free = playing && !hud.WantsMouse();
    camera.Update(input, settings.camera, window_px, mouse_free, dt);

    if (check_mode && game->Failed()) {
      std::fprintf(stderr, "howl: %s\n", game->view().net.status.c_str());
      exit_code = 1;
      break;
    }
    if (!counting && game->InMatch() && (!scene || scene->Staged())) {
      counting = true;
      if (scene) std::printf("howl: scene staged after %.1f s\n", now);
    }
    game_clock_s += dt;
    if (!counting && now > ready_deadline_s && game_clock_s > kReadyTimeout_s) {
      std::fprintf(
          stderr, "howl: %s after %.0f s (%s); counting frames anyway\n",
          game->InMatch() ? "the scene's players did not reach their spots" : "not in the match",
          kReadyTimeout_s, scene ? scene->Describe().c_str() : game->view().net.status.c_str());
      ready_timed_out = true;
      counting = true;
    }

    const GameView& view = game->view();
    const GamePlayer* local = nullptr;
    for (const GamePlayer& p : view.players) {
      if (p.is_local) local = &p;
    }
    glm::vec2 cursor = input.mouse_px;
    PlayerCommand command;
    command.yaw = camera.yaw();
    if (playing && !hud.CapturingKey()) {
      command.forward = (input.KeyDown(settings.keys.forward) ? 1.0f : 0.0f) -
                        (input.KeyDown(settings.keys.back) ? 1.0f : 0.0f);
      command.right = (input.KeyDown(settings.keys.right) ? 1.0f : 0.0f) -
                      (input.KeyDown(settings.keys.left) ? 1.0f : 0.0f);
      command.fire = input.mouse_pressed[kMouseLeft] && mouse_free;
    }
    if (scene && local && scene->HasSlot(0)) {
      // The staged scene presses the movement keys and turns the player for us.
      const SceneMove m = scene->Steer(0, local->feet);
      command.forward = m.forward;
      command.right = m.right;
      command.yaw = m.yaw;
    }
    if (opt.script_fire && local && !view.targets.empty() && counting) {
      // Aim at the inactive target nearest the view's centre until the shot, shortly before the
      // last frame; the cursor (and so the crosshair) follows it.
      const int frames_left = opt.frames - counted;
      if (frames_left >= kScriptFireLead) {
        float best = 1e9f;
        for (size_t i = 0; i < view.targets.size(); ++i) {
          glm::vec2 px;
          // A target right beside the player would give a beam hidden under its own spark.
          const bool too_close =
              glm::length(view.targets[i].position - local->feet) < kScriptFireMinDistance;
          if (view.targets[i].active || too_close ||
              !camera.WorldToScreen(view.targets[i].position, window_px, settings.camera.fov_deg,
                                    &px)) {
            continue;
          }
          const float d = glm::length(px - window_px * 0.5f);
          if (d < best) {
            best = d;
            script_target = static_cast<int>(i);
          }
        }
      }
      if (script_target < 0 && frames_left >= kScriptFireLead && !scene) {
        // No inactive target on screen from this spawn: turn the camera toward the nearest one,
        // so the next frames see it and the shot is in the picture.
        float nearest = 1e9f;
        for (const GameTarget& t : view.targets) {
          const float d = glm::length(t.position - local->feet);
          if (!t.active && d >= kScriptFireMinDistance && d < nearest) {
            nearest = d;
            const glm::vec3 to = t.position - local->feet;
            camera.SetYaw(std::atan2(to.x, to.z));
          }
        }
      }
      if (script_target >= 0 && script_target < static_cast<int>(view.targets.size())) {
        camera.WorldToScreen(view.targets[script_target].position, window_px,
                             settings.camera.fov_deg, &cursor);
        command.fire = frames_left == kScriptFireLead;
      }
    }
    const Ray ray = camera.ScreenRay(cursor, window_px, settings.camera.fov_deg);
    command.aim_point = AimPoint(ray, &world, kAimRange);
    if (opt.script_fire && script_target >= 0 &&
        script_target < static_cast<int>(view.targets.size())) {
      command.aim_point = view.targets[script_target].position;
    }

    Clock::time_point t0 = Clock::now();
    game->Update(command, dt);
    times.net_ms = static_cast<float>(game->LastNetMs());
    times.simulation_ms = MsSince(t0) - times.net_ms;

    t0 = Clock::now();
    characters->Retain(view.players);
    poses.resize(view.players.size());
    for (size_t i = 0; i < view.players.size(); ++i) {
      characters->Animate(view.players[i], anim_dt, &poses[i]);
    }
    times.animation_ms = MsSince(t0);

    for (const GamePlayer& p : view.players) {
      if (!p.is_local) continue;
      if (!camera_placed) {
        // First sight of our player: look from it toward the middle of the arena.
        const glm::vec3 mid = (level.bounds_min + level.bounds_max) * 0.5f;
        if (glm::length(glm::vec2(mid.x - p.feet.x, mid.z - p.feet.z)) > 0.5f) {
          camera.SetYaw(std::atan2(mid.x - p.feet.x, mid.z - p.feet.z));
        }
        camera_placed = true;
      }
      if (scene) {
        // The scene's camera angle shows the steps and everyone standing on them.
        camera.SetYaw(scene->CameraYaw());
        camera.SetPitch(scene->CameraPitch());
        camera.SetDistance(scene->CameraDistance());
      }
      camera.Follow(p.feet + glm::vec3(0.0f, kFocusHeight, 0.0f), kFocusHeight,
                    settings.camera.fov_deg, &world);
    }

    // Frames before the check mode starts counting only advance the game: a staged scene gets
    // there in game time, at the speed of the simulation rather than of software GL.
    if (check_mode && !counting) {
      last_server_cpu_ms = game->EmbeddedServerCpuMs();
      continue;
    }

    // ---- Draw ----
    t0 = Clock::now();
    const float aspect = window_px.x / window_px.y;
    frame.view = camera.View();
    frame.projection = camera.Projection(aspect, settings.camera.fov_deg);
    frame.eye = camera.eye();
    frame.characters.resize(view.players.size());
    for (size_t i = 0; i < view.players.size(); ++i) {
      frame.characters[i].model = poses[i].model;
      frame.characters[i].joints = poses[i].joints;
      frame.characters[i].tint = PlayerTint(view.players[i]);
    }
    frame.spheres.clear();
    frame.glows.clear();
    frame.beams.clear();
    for (const GameTarget& t : view.targets) {
      if (t.active) {
        frame.spheres.push_back({t.position, t.radius, glm::vec4(0.25f, 1.0f, 0.4f, 1.0f), 0.9f});
        frame.glows.push_back({t.position, t.radius * 1.8f, glm::vec4(0.2f, 1.0f, 0.35f, 0.3f)});
      } else {
        frame.spheres.push_back({t.position, t.radius, glm::vec4(0.9f, 0.06f, 0.04f, 1.0f), 0.3f});
      }
    }
    for (const GameLaser& l : view.lasers) {
      const float fade = std::clamp(1.0f - l.age_s / kLaserFade_s, 0.0f, 1.0f);
      if (fade <= 0.0f) continue;
      glm::vec3 from = l.from;
      for (size_t i = 0; i < view.players.size(); ++i) {
        if (view.players[i].id == l.shooter_id) from = poses[i].muzzle;
      }
      frame.beams.push_back({from, l.to, glm::vec4(0.0f, 0.75f, 1.0f, fade), 0.07f});
      frame.glows.push_back({from, 0.25f * fade, glm::vec4(0.4f, 0.95f, 1.0f, fade)});
      if (l.hit) {
        frame.glows.push_back({l.to, 0.2f + 0.5f * fade, glm::vec4(1.0f, 0.85f, 0.4f, fade)});
        // A few short streaks flying out of the impact.
        for (int k = 0; k < 6; ++k) {
          const float a = static_cast<float>(k) * 1.047f + static_cast<float>(l.shooter_id);
          const glm::vec3 dir =
              glm::normalize(glm::vec3(std::cos(a), 0.8f + 0.3f * (k % 2), std::sin(a)));
          const float reach = 0.15f + 0.6f * (1.0f - fade);
          frame.beams.push_back({l.to + dir * reach * 0.4f, l.to + dir * reach,
                                 glm::vec4(1.0f, 0.75f, 0.3f, fade), 0.025f});
        }
      }
    }
    frame.debug = debug_view;
    frame.debug_spheres.clear();
    frame.debug_lines.clear();
    if (debug_view) {
      for (const CharacterPose& pose : poses) {
        for (const glm::vec3& p : pose.ik_targets) {
          frame.debug_spheres.push_back({p, 0.06f, glm::vec4(1.0f, 0.1f, 0.1f, 1.0f), 1.0f});
        }
        for (const glm::vec3& p : pose.poles) {
          frame.debug_spheres.push_back({p, 0.05f, glm::vec4(0.1f, 1.0f, 0.1f, 1.0f), 1.0f});
        }
        for (const auto& [a, b] : pose.chain_segments) {
          frame.debug_lines.push_back({a, b, glm::vec4(1.0f, 0.9f, 0.2f, 1.0f)});
        }
      }
    }
    renderer.Draw(frame, fb.x, fb.y);

    HudInput hud_in;
    hud_in.game = &view;
    hud_in.cursor_px = cursor;
    hud_in.show_scoreboard = playing && input.KeyDown(settings.keys.scoreboard);
    hud_in.debug_view = debug_view;
    hud_in.times = times;
    for (size_t i = 0; i < view.players.size(); ++i) {
      if (view.players[i].is_local) continue;  // the orange wolf in the middle is you
      NameTag tag;
      if (!camera.WorldToScreen(poses[i].head + glm::vec3(0.0f, 0.35f, 0.0f), window_px,
                                settings.camera.fov_deg, &tag.pixel)) {
        continue;
      }
      tag.text = view.players[i].name;
      tag.is_local = view.players[i].is_local;
      hud_in.tags.push_back(tag);
    }
    const HudActions actions = hud.Build(hud_in, &settings);
    hud.Render();
    times.render_ms = MsSince(t0);
    if (actions.quit) platform.RequestClose();
    if (actions.disconnect) {
      game->Disconnect();
      platform.RequestClose();
    }
    if (actions.settings_changed) {
      platform.SetFullscreen(settings.fullscreen);
      platform.SetVsync(settings.vsync);
      if (!SaveSettings(settings_path, settings, &error)) {
        std::fprintf(stderr, "howl: %s\n", error.c_str());
      }
    }

    const bool last = check_mode && counting && counted + 1 >= opt.frames;
    if (last && !opt.screenshot.empty()) {
      if (!WritePng(opt.screenshot, fb.x, fb.y, &error)) {
        std::fprintf(stderr, "howl: %s\n", error.c_str());
        return 1;
      }
      std::printf("howl: wrote %s (%dx%d)\n", opt.screenshot.c_str(), fb.x, fb.y);
    }
    t0 = Clock::now();
    platform.SwapBuffers();
    const float present_ms = MsSince(t0);
    times.frame_ms = MsSince(frame_start);

    const double server_cpu_ms = game->EmbeddedServerCpuMs();
    // The first frames pay for shader compilation; leave them out of the averages.
    if (frame_index >= 5) {
      totals.server_cpu_ms += server_cpu_ms - last_server_cpu_ms;
      totals.net_ms += times.net_ms;
      totals.simulation_ms += times.simulation_ms;
      totals.animation_ms += times.animation_ms;
      totals.render_ms += times.render_ms;
      totals.present_ms += present_ms;
      totals.frame_ms += times.frame_ms;
      totals.frames += 1;
    }
    last_server_cpu_ms = server_cpu_ms;
    if (counting) ++counted;
    if (last) break;
  }

  if (opt.stats && totals.frames > 0) {
    const double n = totals.frames;
    std::printf(
        "howl stats: %d frames, %zu players, CPU ms/frame: net %.3f  simulation %.3f  "
        "animation %.3f  render %.3f  (present/swap %.3f, whole frame %.3f; local match "
        "server ticks %.3f, part of simulation)\n",
        totals.frames, game->view().players.size(), totals.net_ms / n, totals.simulation_ms / n,
        totals.animation_ms / n, totals.render_ms / n, totals.present_ms / n, totals.frame_ms / n,
        totals.server_cpu_ms / n);
  }
  hud.Shutdown();
  if (ready_timed_out) return 1;
  return exit_code;
}

}  // namespace howl
