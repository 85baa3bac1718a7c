#include "client/app/frame_builder.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <glm/geometric.hpp>

#include "client/app/camera.hpp"

namespace howl {

namespace {

constexpr float kLaserFade_s = 0.2f;   // seconds a laser takes to fade out
constexpr float kNameTagLift = 0.35f;  // metres above the top of the head
// The local player fades out as the camera comes closer to its head than this (metres), and is
// gone inside kHideDistance: pressed against a wall, the camera still shows the aim.
constexpr float kFadeDistance = 1.6f;
constexpr float kHideDistance = 0.7f;

// Fur tints (multiplying the model's colours). The local player is a saturated fox orange that
// nothing in the arena shares, so you find yourself at a glance; the others wear natural wolf
// coats.
glm::vec3 PlayerTint(const GamePlayer& p) {
  static const glm::vec3 kCoats[] = {{1.0f, 1.0f, 1.0f},   {1.7f, 1.62f, 1.5f},
                                     {0.55f, 0.55f, 0.6f}, {1.45f, 1.05f, 0.75f},
                                     {1.2f, 1.25f, 1.45f}, {1.3f, 1.15f, 1.0f}};
  if (p.is_local) return glm::vec3(2.3f, 1.0f, 0.3f);
  return kCoats[p.id % std::size(kCoats)];
}

void AddTargets(const GameView& view, RenderFrame* frame) {
  for (const GameTarget& t : view.targets) {
    if (t.active) {
      frame->spheres.push_back({t.position, t.radius, glm::vec4(0.25f, 1.0f, 0.4f, 1.0f), 0.9f});
      frame->glows.push_back({t.position, t.radius * 1.8f, glm::vec4(0.2f, 1.0f, 0.35f, 0.3f)});
    } else {
      frame->spheres.push_back({t.position, t.radius, glm::vec4(0.9f, 0.06f, 0.04f, 1.0f), 0.3f});
    }
  }
}

// Each laser as a beam from the muzzle it was fired from (where the animated gun was, since the
// gun is placed by the same ComputeGunPose), with a muzzle glow and, where it hit, a spark. The
// beam stays where it was fired while the shooter moves on.
void AddLasers(const GameView& view, RenderFrame* frame) {
  for (const GameLaser& l : view.lasers) {
    const float fade = std::clamp(1.0f - l.age_s / kLaserFade_s, 0.0f, 1.0f);
    if (fade <= 0.0f) continue;
    const glm::vec3 from = l.from;
    frame->beams.push_back({from, l.to, glm::vec4(0.0f, 0.75f, 1.0f, fade), 0.07f});
    frame->glows.push_back({from, 0.25f * fade, glm::vec4(0.4f, 0.95f, 1.0f, fade)});
    if (!l.hit) continue;
    frame->glows.push_back({l.to, 0.2f + 0.5f * fade, glm::vec4(1.0f, 0.85f, 0.4f, fade)});
    // A few short streaks flying out of the impact.
    for (int k = 0; k < 6; ++k) {
      const float a = static_cast<float>(k) * 1.047f + static_cast<float>(l.shooter_id);
      const glm::vec3 dir =
          glm::normalize(glm::vec3(std::cos(a), 0.8f + 0.3f * (k % 2), std::sin(a)));
      const float reach = 0.15f + 0.6f * (1.0f - fade);
      frame->beams.push_back({l.to + dir * reach * 0.4f, l.to + dir * reach,
                              glm::vec4(1.0f, 0.75f, 0.3f, fade), 0.025f});
    }
  }
}

void AddDebugOverlay(const std::vector<CharacterPose>& poses, RenderFrame* frame) {
  for (const CharacterPose& pose : poses) {
    for (const glm::vec3& p : pose.ik_targets) {
      frame->debug_spheres.push_back({p, 0.06f, glm::vec4(1.0f, 0.1f, 0.1f, 1.0f), 1.0f});
    }
    for (const glm::vec3& p : pose.poles) {
      frame->debug_spheres.push_back({p, 0.05f, glm::vec4(0.1f, 1.0f, 0.1f, 1.0f), 1.0f});
    }
    for (const auto& [a, b] : pose.chain_segments) {
      frame->debug_lines.push_back({a, b, glm::vec4(1.0f, 0.9f, 0.2f, 1.0f)});
    }
  }
}

}  // namespace

void BuildRenderFrame(const GameView& view, const std::vector<CharacterPose>& poses,
                      const OrbitCamera& camera, float aspect, float fov_deg, bool debug_view,
                      RenderFrame* frame) {
  frame->view = camera.View();
  frame->projection = camera.Projection(aspect, fov_deg);
  frame->eye = camera.eye();
  frame->characters.resize(view.players.size());
  for (size_t i = 0; i < view.players.size(); ++i) {
    frame->characters[i].model = poses[i].model;
    frame->characters[i].joints = poses[i].joints;
    frame->characters[i].tint = PlayerTint(view.players[i]);
    frame->characters[i].opacity = 1.0f;
    if (view.players[i].is_local) {
      const float near = glm::distance(camera.eye(), poses[i].head);
      frame->characters[i].opacity =
          std::clamp((near - kHideDistance) / (kFadeDistance - kHideDistance), 0.0f, 1.0f);
    }
  }
  frame->spheres.clear();
  frame->glows.clear();
  frame->beams.clear();
  AddTargets(view, frame);
  AddLasers(view, frame);
  frame->debug = debug_view;
  frame->debug_spheres.clear();
  frame->debug_lines.clear();
  if (debug_view) AddDebugOverlay(poses, frame);
}

std::vector<NameTag> BuildNameTags(const GameView& view, const std::vector<CharacterPose>& poses,
                                   const OrbitCamera& camera, glm::vec2 window_px, float fov_deg) {
  std::vector<NameTag> tags;
  for (size_t i = 0; i < view.players.size(); ++i) {
    if (view.players[i].is_local) continue;  // the orange wolf in the middle is you
    NameTag tag;
    if (!camera.WorldToScreen(poses[i].head + glm::vec3(0.0f, kNameTagLift, 0.0f), window_px,
                              fov_deg, &tag.pixel)) {
      continue;
    }
    tag.text = view.players[i].name;
    tag.is_local = view.players[i].is_local;
    tags.push_back(tag);
  }
  return tags;
}

}  // namespace howl
