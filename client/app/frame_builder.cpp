#include "client/app/frame_builder.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <glm/geometric.hpp>

#include "client/app/camera.hpp"
#include "common/sim/gun_pose.hpp"
#include "common/sim/movement.hpp"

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

// A box from `a` to `b` (world metres), `width` across and `height` along `up`.
glm::mat4 BoxBetween(const glm::vec3& a, const glm::vec3& b, const glm::vec3& up, float width,
                     float height) {
  const glm::vec3 along = b - a;
  const float length = glm::length(along);
  const glm::vec3 z = length > 1e-5f ? along / length : glm::vec3(0.0f, 0.0f, 1.0f);
  glm::vec3 x = glm::cross(up, z);
  x = glm::length(x) > 1e-5f ? glm::normalize(x) : glm::vec3(1.0f, 0.0f, 0.0f);
  const glm::vec3 y = glm::cross(z, x);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(x * width, 0.0f);
  m[1] = glm::vec4(y * height, 0.0f);
  m[2] = glm::vec4(z * std::max(length, 1e-4f), 0.0f);
  m[3] = glm::vec4((a + b) * 0.5f, 1.0f);
  return m;
}

// A rig without arms carries the gun on a post from its back: drawn where the simulation's gun
// is (ComputeGunPose, as the server fires from it), so its beam leaves this muzzle.
void AddMountedGun(const GamePlayer& p, const CharacterPose& pose, RenderFrame* frame) {
  const GunPose gun = ComputeGunPose(p.feet, p.yaw, p.aim_point);
  const glm::vec4 metal(0.16f, 0.17f, 0.19f, 1.0f), emitter(0.9f, 0.9f, 0.95f, 1.0f);
  const glm::vec3 breech = gun.pivot - gun.forward * 0.12f;
  frame->boxes.push_back({BoxBetween(breech, gun.muzzle, gun.up, 0.07f, 0.09f), metal});
  frame->boxes.push_back(
      {BoxBetween(gun.muzzle - gun.forward * 0.03f, gun.muzzle, gun.up, 0.05f, 0.05f), emitter});
  // The post: from the body's root joint up to under the pivot.
  const glm::vec3 seat = gun.pivot - gun.up * 0.05f;
  frame->boxes.push_back({BoxBetween(pose.body, seat, YawForward(p.yaw), 0.05f, 0.05f), metal});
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
  frame->boxes.clear();
  for (size_t i = 0; i < view.players.size(); ++i) {
    if (!poses[i].holds_gun) AddMountedGun(view.players[i], poses[i], frame);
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
