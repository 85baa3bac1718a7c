#include "tests/check/check_mode.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include <stb_image_write.h>

#include <glm/geometric.hpp>

#include "client/app/camera.hpp"
#include "client/app/gl.hpp"
#include "client/app/network_game.hpp"
#include "client/bot/brain.hpp"
#include "common/sim/hitscan.hpp"
#include "common/sim/movement.hpp"

namespace howl {

namespace {

constexpr float kScriptFireMinDistance = 4.0f;  // metres: the scripted shot's beam must show

// Within the window, a margin of 2% of its size from each edge (pixels, origin top-left).
bool InsideWindow(glm::vec2 px, glm::vec2 window_px) {
  const glm::vec2 margin = 0.02f * window_px;
  return px.x >= margin.x && px.y >= margin.y && px.x <= window_px.x - margin.x &&
         px.y <= window_px.y - margin.y;
}

// Seconds the check mode waits for the match (and a staged scene) before counting frames, both
// on the game's clock and on the wall clock (a remote server runs on the latter).
constexpr double kReadyTimeout_s = 30.0;
constexpr double kRoundTimeout_s = 120.0;    // the same for the bots to clear a round
constexpr float kSceneBotLookAhead = 10.0f;  // metres ahead of a scene actor's gun it aims at

// A staged actor aims straight ahead of its gun's pivot at the scene's pitch.
glm::vec3 SceneAimPoint(const glm::vec3& feet, const SceneMove& m) {
  const glm::vec3 dir =
      YawForward(m.yaw) * std::cos(m.aim_pitch) + glm::vec3(0.0f, std::sin(m.aim_pitch), 0.0f);
  return ComputeGunPose(feet, m.yaw, feet).pivot + dir * kSceneBotLookAhead;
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

}  // namespace

CheckMode::CheckMode(const CheckOptions& options) : options_(options) {}

CheckMode::~CheckMode() = default;

void CheckMode::Prepare(const CollisionWorld& world, NetworkGameConfig* config,
                        OrbitCamera* camera) {
  if (options_.scene == SceneKind::kNone) return;
  scene_ = std::make_unique<SceneDirector>(options_.scene, world, 1 + options_.bots);
  SceneDirector* scene = scene_.get();
  config->bot_steering = [scene](int slot) -> BotSteering {
    if (!scene->HasSlot(slot)) return {};
    // The scene walks this bot to its spot; it looks ahead and holds fire so the targets stay
    // red.
    return [scene, slot](const MoveState& self, BotCommand* cmd) {
      const SceneMove m = scene->Steer(slot, self.position);
      cmd->forward = m.forward;
      cmd->right = m.right;
      cmd->yaw = m.yaw;
      cmd->aim_point = SceneAimPoint(self.position, m);
      cmd->fire = false;
    };
  };
  // The scene's camera angle shows the steps and everyone standing on them.
  camera->HoldAngle(scene_->CameraYaw(), scene_->CameraPitch(), scene_->CameraDistance());
}

FrameGate CheckMode::Gate(const Game& game, double now_s, float dt_s) {
  const double timeout_s = options_.after_round_end ? kRoundTimeout_s : kReadyTimeout_s;
  if (!started_) {
    ready_deadline_s_ = now_s + timeout_s;
    started_ = true;
  }
  if (game.Failed() && !counting_) {
    std::fprintf(stderr, "howl: %s\n", game.view().net.status.c_str());
    failed_ = true;
    return FrameGate::kStop;
  }
  const bool round_over = game.view().round.phase == GameRound::Phase::kEnded;
  if (!counting_ && game.InMatch() && (!scene_ || scene_->Staged()) &&
      (!options_.after_round_end || round_over)) {
    counting_ = true;
    if (scene_) std::printf("howl: scene staged after %.1f s\n", now_s);
    if (options_.after_round_end) std::printf("howl: round over after %.1f s\n", game_clock_s_);
  }
  game_clock_s_ += dt_s;
  if (!counting_ && now_s > ready_deadline_s_ && game_clock_s_ > timeout_s) {
    const char* what = !game.InMatch() ? "not in the match"
                       : scene_ && !scene_->Staged()
                           ? "the scene's players did not reach their spots"
                           : "no round ended";
    std::fprintf(stderr, "howl: %s after %.0f s (%s); counting frames anyway\n", what, timeout_s,
                 scene_ ? scene_->Describe().c_str() : game.view().net.status.c_str());
    ready_timed_out_ = true;
    counting_ = true;
  }
  return counting_ ? FrameGate::kDraw : FrameGate::kAdvance;
}

void CheckMode::Steer(FrameSteer* steer) {
  if (scene_ && steer->local && scene_->HasSlot(0)) {
    // The staged scene presses the movement keys and turns the player for us.
    const SceneMove m = scene_->Steer(0, steer->local->feet);
    steer->command->forward = m.forward;
    steer->command->right = m.right;
    steer->command->yaw = m.yaw;
    steer->aim_point = SceneAimPoint(steer->local->feet, m);
  }
  if (counting_ && counted_ >= options_.script_walk.first &&
      counted_ < options_.script_walk.second) {
    steer->command->forward = 1.0f;
  }
  if (options_.script_fire) ScriptFire(steer);
  cursor_px_ = *steer->cursor_px;
}

void CheckMode::ScriptFire(FrameSteer* steer) {
  const std::vector<GameTarget>& targets = steer->view->targets;
  const GamePlayer* local = steer->local;
  OrbitCamera& camera = *steer->camera;
  if (local && !targets.empty() && counting_) {
    // Aim at the inactive target nearest the view's centre until the shot, shortly before the
    // last frame; the cursor (and so the crosshair) follows it.
    const int frames_left = options_.frames - counted_;
    if (frames_left >= options_.fire_lead) {
      // Chosen again each frame until the shot: the player and the camera move meanwhile.
      script_target_ = -1;
      float best = 1e9f;
      for (size_t i = 0; i < targets.size(); ++i) {
        glm::vec2 px;
        // A target right beside the player would give a beam hidden under its own spark.
        const bool too_close =
            glm::length(targets[i].position - local->feet) < kScriptFireMinDistance;
        // In front of the camera is not enough: the crosshair must be able to sit on it.
        if (targets[i].active || too_close ||
            !camera.WorldToScreen(targets[i].position, steer->window_px, steer->fov_deg, &px) ||
            !InsideWindow(px, steer->window_px)) {
          continue;
        }
        const float d = glm::length(px - steer->window_px * 0.5f);
        if (d < best) {
          best = d;
          script_target_ = static_cast<int>(i);
        }
      }
    }
    if (script_target_ < 0 && frames_left >= options_.fire_lead && !scene_) {
      // No inactive target on screen from this spawn: turn the camera toward the nearest one,
      // so the next frames see it and the shot is in the picture.
      float nearest = 1e9f;
      for (const GameTarget& t : targets) {
        const float d = glm::length(t.position - local->feet);
        if (!t.active && d >= kScriptFireMinDistance && d < nearest) {
          nearest = d;
          const glm::vec3 to = t.position - local->feet;
          camera.SetYaw(std::atan2(to.x, to.z));
        }
      }
    }
    if (script_target_ >= 0 && script_target_ < static_cast<int>(targets.size())) {
      camera.WorldToScreen(targets[script_target_].position, steer->window_px, steer->fov_deg,
                           steer->cursor_px);
      steer->command->fire = frames_left == options_.fire_lead;
    }
  }
  if (script_target_ >= 0 && script_target_ < static_cast<int>(targets.size())) {
    steer->aim_point = targets[script_target_].position;
  }
}

void CheckMode::Shown(const ShownScreen& shown) {
  std::string key = ScreenName(shown.screen);
  if (!shown.detail.empty()) key += "-" + shown.detail;
  if (key != shown_key_) shown_frames_ = 0;
  shown_key_ = key;
  shown_ = shown;
  ++shown_frames_;
}

FrameEnd CheckMode::AfterDraw(glm::ivec2 framebuffer_px) {
  // An auto-sized window takes a couple of frames to reach its size; the third is settled.
  constexpr int kSettleFrames = 3;
  if (!options_.screen_shots.empty() && shown_frames_ == kSettleFrames) {
    const std::string path =
        options_.screen_shots + "/" + std::to_string(++screen_shots_) + "-" + shown_key_ + ".png";
    std::string error;
    if (!WritePng(path, framebuffer_px.x, framebuffer_px.y, &error)) {
      std::fprintf(stderr, "howl: %s\n", error.c_str());
      failed_ = true;
      return FrameEnd::kAbort;
    }
    std::printf("howl: wrote %s (%dx%d), screen %s at %.0f %.0f %.0f %.0f%s\n", path.c_str(),
                framebuffer_px.x, framebuffer_px.y, shown_key_.c_str(), shown_.pos_px.x,
                shown_.pos_px.y, shown_.size_px.x, shown_.size_px.y,
                shown_.overflows ? ", overflows" : "");
    for (const ShownButton& b : shown_.buttons) {
      std::printf("howl:   button %s at %.0f %.0f %.0f %.0f\n", b.label.c_str(), b.pos_px.x,
                  b.pos_px.y, b.size_px.x, b.size_px.y);
    }
    for (const ShownWindow& w : shown_.windows) {
      std::printf("howl:   window %s at %.0f %.0f %.0f %.0f\n", w.name.c_str(), w.pos_px.x,
                  w.pos_px.y, w.size_px.x, w.size_px.y);
    }
    std::fflush(stdout);
  }
  const bool last = counting_ && counted_ + 1 >= options_.frames;
  if (last && !options_.screenshot.empty()) {
    std::string error;
    if (!WritePng(options_.screenshot, framebuffer_px.x, framebuffer_px.y, &error)) {
      std::fprintf(stderr, "howl: %s\n", error.c_str());
      failed_ = true;
      return FrameEnd::kAbort;
    }
    std::printf("howl: wrote %s (%dx%d), crosshair at %.0f %.0f\n", options_.screenshot.c_str(),
                framebuffer_px.x, framebuffer_px.y, cursor_px_.x, cursor_px_.y);
  }
  if (counting_) ++counted_;
  return last ? FrameEnd::kLast : FrameEnd::kContinue;
}

}  // namespace howl
