#include "client/app/camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "client/app/platform.hpp"
#include "common/world/collision.hpp"

namespace howl {

namespace {

constexpr float kMinPitch = -0.2f;  // radians; slightly below the horizon
constexpr float kMaxPitch = 1.35f;
constexpr float kMinDistance = 2.0f;  // metres
constexpr float kMaxDistance = 18.0f;
constexpr float kNear = 0.05f, kFar = 300.0f;
constexpr float kFocusHeight = 1.5f;     // metres above the feet the camera orbits
constexpr float kShoulderOffset = 0.6f;  // metres beside the head, the camera's right

glm::vec3 Forward(float yaw, float pitch) {
  // Looking along +Z at yaw 0 and down by `pitch`.
  return {std::sin(yaw) * std::cos(pitch), -std::sin(pitch), std::cos(yaw) * std::cos(pitch)};
}

// How far into an edge band the cursor is: 0 outside the band, 1 at the window edge.
float EdgeDepth(float pos, float size, float margin) {
  const float band = std::max(size * margin, 1.0f);
  if (pos < band) return -(1.0f - std::max(pos, 0.0f) / band);
  if (pos > size - band) return 1.0f - std::max(size - pos, 0.0f) / band;
  return 0.0f;
}

}  // namespace

void OrbitCamera::Update(const InputState& input, const CameraSettings& s, glm::vec2 window_px,
                         bool allow_mouse, float dt_s) {
  if (!allow_mouse) {
    dragging_ = false;
    return;
  }
  const float invert = s.invert_y ? -1.0f : 1.0f;
  if (input.cursor_in_window) {
    // Growing yaw turns the view left (+X lies to the left when looking along +Z), so the
    // right edge (ex > 0) decreases it.
    const float ex = EdgeDepth(input.mouse_px.x, window_px.x, s.edge_margin);
    const float ey = EdgeDepth(input.mouse_px.y, window_px.y, s.edge_margin);
    yaw_ -= ex * s.edge_pan_speed * dt_s;
    pitch_ += ey * invert * s.edge_pan_speed * 0.5f * dt_s;
  }
  if (input.mouse_down[kMouseRight]) {
    if (dragging_) {
      const glm::vec2 d = input.mouse_px - last_mouse_;
      yaw_ -= d.x * s.sensitivity * (1.0f / 500.0f);
      pitch_ += d.y * invert * s.sensitivity * (1.0f / 500.0f);
    }
    dragging_ = true;
    last_mouse_ = input.mouse_px;
  } else {
    dragging_ = false;
  }
  pitch_ = std::clamp(pitch_, kMinPitch, kMaxPitch);
  distance_ = std::clamp(distance_ * std::pow(0.88f, input.scroll), kMinDistance, kMaxDistance);
}

void OrbitCamera::Follow(const glm::vec3& focus, float focus_height, float fov_deg,
                         const CollisionWorld* world) {
  focus_ = focus;
  const glm::vec3 back = -Forward(yaw_, pitch_);
  float distance = distance_;
  if (world) {
    // Keep the chest and the feet in sight, and no wall filling the lower view right in front
    // of the lens: step the eye in until all three rays are clear.
    const glm::vec3 feet = focus - glm::vec3(0.0f, focus_height * 0.75f, 0.0f);
    // The bottom edge of the view, at the centre and toward both lower corners (the window is
    // wider than it is tall, so the corners reach further sideways).
    const float half_fov = glm::radians(fov_deg) * 0.5f;
    const glm::vec3 across(std::cos(yaw_), 0.0f, -std::sin(yaw_));
    const glm::vec3 low_view = Forward(yaw_, pitch_ + half_fov);
    const glm::vec3 low_views[3] = {low_view, glm::normalize(low_view + across * half_fov),
                                    glm::normalize(low_view - across * half_fov)};
    constexpr float kClearance = 2.5f;  // metres the lower view must see before any geometry
    constexpr float kEyeRadius = 0.3f;  // metres of free room round the lens (near plane, bob)
    RayHit hit;
    Contact contact[1];
    for (; distance > kMinDistance * 0.25f; distance -= 0.25f) {
      const glm::vec3 eye = focus + back * distance;
      const glm::vec3 to_feet = feet - eye;
      const float feet_len = glm::length(to_feet);
      if (world->Raycast(focus, back, distance + 0.25f, &hit)) continue;
      if (world->OverlapCapsule({eye, eye, kEyeRadius}, contact, 1) > 0) continue;
      if (feet_len > 1e-3f && world->Raycast(eye, to_feet / feet_len, feet_len, &hit)) continue;
      // A wall ahead blocks the centre of the lower view; one that only blocks a lower corner
      // runs alongside (the shoulder's side) and leaves the view open.
      bool clear[3];
      for (int k = 0; k < 3; ++k)
        clear[k] = !world->Raycast(eye, low_views[k], std::min(kClearance, distance), &hit);
      if (!clear[0] || (!clear[1] && !clear[2])) continue;
      break;
    }
    distance = std::max(distance, kMinDistance * 0.25f);
  }
  eye_ = focus + back * distance;
}

void OrbitCamera::FollowPlayer(const glm::vec3& feet, const glm::vec3& middle, float fov_deg,
                               const CollisionWorld* world) {
  if (!placed_) {
    if (glm::length(glm::vec2(middle.x - feet.x, middle.z - feet.z)) > 0.5f) {
      yaw_ = std::atan2(middle.x - feet.x, middle.z - feet.z);
    }
    placed_ = true;
  }
  if (hold_) {
    yaw_ = hold_yaw_;
    pitch_ = hold_pitch_;
    distance_ = hold_distance_;
  }
  // The shoulder point comes in toward the head where a wall is closer than the offset.
  const glm::vec3 head = feet + glm::vec3(0.0f, kFocusHeight, 0.0f);
  const glm::vec3 side = glm::vec3(-std::cos(yaw_), 0.0f, std::sin(yaw_)) * shoulder_;
  // The pivot keeps the eye's radius plus a margin from the wall, so the eye behind it has room.
  constexpr float kWallRoom = 0.45f;
  float offset = kShoulderOffset;
  RayHit hit;
  if (world && world->Raycast(head, side, kShoulderOffset + kWallRoom, &hit)) {
    offset = std::max(0.0f, hit.distance - kWallRoom);
  }
  Follow(head + side * offset, kFocusHeight, fov_deg, world);
}

void OrbitCamera::HoldAngle(float yaw, float pitch, float distance) {
  hold_ = true;
  hold_yaw_ = yaw;
  hold_pitch_ = pitch;
  hold_distance_ = distance;
}

glm::mat4 OrbitCamera::View() const {
  return glm::lookAt(eye_, eye_ + Forward(yaw_, pitch_), glm::vec3(0.0f, 1.0f, 0.0f));
}

glm::mat4 OrbitCamera::Projection(float aspect, float fov_deg) const {
  return glm::perspective(glm::radians(fov_deg), aspect, kNear, kFar);
}

Ray OrbitCamera::ScreenRay(glm::vec2 pixel, glm::vec2 window_px, float fov_deg) const {
  const float aspect = window_px.x / std::max(window_px.y, 1.0f);
  const glm::mat4 inv = glm::inverse(Projection(aspect, fov_deg) * View());
  const float nx = 2.0f * pixel.x / window_px.x - 1.0f;
  const float ny = 1.0f - 2.0f * pixel.y / window_px.y;
  glm::vec4 near_p = inv * glm::vec4(nx, ny, -1.0f, 1.0f);
  glm::vec4 far_p = inv * glm::vec4(nx, ny, 1.0f, 1.0f);
  near_p /= near_p.w;
  far_p /= far_p.w;
  return {glm::vec3(near_p), glm::normalize(glm::vec3(far_p - near_p))};
}

bool OrbitCamera::WorldToScreen(const glm::vec3& world, glm::vec2 window_px, float fov_deg,
                                glm::vec2* pixel) const {
  const float aspect = window_px.x / std::max(window_px.y, 1.0f);
  const glm::vec4 clip = Projection(aspect, fov_deg) * View() * glm::vec4(world, 1.0f);
  if (clip.w <= 0.01f) return false;
  const glm::vec3 ndc = glm::vec3(clip) / clip.w;
  *pixel = {(ndc.x * 0.5f + 0.5f) * window_px.x, (0.5f - ndc.y * 0.5f) * window_px.y};
  return true;
}

}  // namespace howl
