// Third-person orbit camera around the local player, with edge panning, zoom and the aim ray
// through the cursor. World space, metres, radians.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace howl {

class CollisionWorld;
struct InputState;

struct CameraSettings {
  float fov_deg = 60.0f;        // vertical field of view
  float sensitivity = 1.0f;     // scales right-drag orbiting (radians per 500 px)
  float edge_pan_speed = 1.6f;  // radians/s at the very edge of the screen
  float edge_margin = 0.04f;    // fraction of the window width/height that pans
  bool invert_y = false;
};

struct Ray {
  glm::vec3 origin{0.0f};
  glm::vec3 dir{0.0f, 0.0f, 1.0f};  // unit
};

class OrbitCamera {
 public:
  // Orbits/zooms from this frame's input. `allow_mouse` is false while a menu owns the mouse.
  void Update(const InputState& input, const CameraSettings& settings, glm::vec2 window_px,
              bool allow_mouse, float dt_s);
  // Places the eye behind `focus` (world, the local player's chest, `focus_height` metres above
  // the feet), pulled in front of walls so the player stays visible.
  void Follow(const glm::vec3& focus, float focus_height, float fov_deg,
              const CollisionWorld* world);
  // The camera's policy for the local player standing at `feet` (world metres): at first sight
  // it turns from the player toward `middle` (the arena's middle, world metres), then applies a
  // held angle if there is one, then follows the player's chest.
  void FollowPlayer(const glm::vec3& feet, const glm::vec3& middle, float fov_deg,
                    const CollisionWorld* world);
  // From now on every FollowPlayer looks along `yaw` and `pitch` (radians) from `distance`
  // metres, whatever the mouse did (a staged scene's view).
  void HoldAngle(float yaw, float pitch, float distance);

  glm::mat4 View() const;
  glm::mat4 Projection(float aspect, float fov_deg) const;
  glm::vec3 eye() const { return eye_; }
  float yaw() const { return yaw_; }  // the camera looks along YawForward(yaw)
  void SetYaw(float yaw) { yaw_ = yaw; }
  void SetPitch(float pitch) { pitch_ = pitch; }
  void SetDistance(float distance) { distance_ = distance; }
  // Over-the-shoulder framing: the camera orbits a point beside the head, on the right (+1) or
  // the left (-1), so the view's centre looks past the player rather than through its head.
  void SwapShoulder() { shoulder_ = -shoulder_; }
  float shoulder() const { return shoulder_; }

  // World-space ray from the eye through a window pixel (origin top-left).
  Ray ScreenRay(glm::vec2 pixel, glm::vec2 window_px, float fov_deg) const;
  // Projects a world point to window pixels; false when behind the eye.
  bool WorldToScreen(const glm::vec3& world, glm::vec2 window_px, float fov_deg,
                     glm::vec2* pixel) const;

 private:
  float yaw_ = 0.0f;
  float pitch_ = 0.5f;     // radians above the horizon, looking down onto the player
  float distance_ = 6.0f;  // metres from focus
  float shoulder_ = 1.0f;  // +1 right, -1 left
  glm::vec3 focus_{0.0f};
  glm::vec3 eye_{0.0f, 3.0f, -6.0f};
  glm::vec2 last_mouse_{0.0f};
  bool dragging_ = false;
  bool placed_ = false;  // FollowPlayer has seen the player
  bool hold_ = false;    // HoldAngle was called
  float hold_yaw_ = 0.0f, hold_pitch_ = 0.0f, hold_distance_ = 0.0f;
};

}  // namespace howl
