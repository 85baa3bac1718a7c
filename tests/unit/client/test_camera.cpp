// The follow camera and walls: a pillar right behind the player pulls the eye in at once, and
// walking away from it the eye is back at its set distance soon after the line to that distance
// clears. Simulated frames of 1/60 s; a small level of boxes. World space, metres, seconds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include <glm/geometric.hpp>

#include "client/app/camera.hpp"
#include "common/world/collision.hpp"
#include "tests/unit/box_mesh.hpp"

namespace howl {
namespace {

constexpr float kDt = 1.0f / 60.0f;  // seconds per frame
constexpr float kWalk = 5.0f;        // m/s, MoveParams::max_speed on the ground
constexpr float kDistance = 6.0f;    // metres, the camera's set distance
constexpr float kPitch = 0.5f;       // radians above the horizon
constexpr float kFov = 60.0f;        // degrees
// The camera's pivot beside the head: 1.5 m above the feet, 0.6 m to its right (-X when it
// looks along +Z at yaw 0).
const glm::vec3 kPivotFromFeet{-0.6f, 1.5f, 0.0f};
constexpr float kEyeRoom = 0.3f;  // metres round the lens that must be free of geometry

// A floor (y = 0, 40 m square round the origin, 0.5 m thick) and a pillar 2 m wide and 8 m
// tall whose near face is 1.2 m behind a player at the origin looking along +Z.
CollisionWorld PillarLevel() {
  std::vector<glm::vec3> pos;
  std::vector<uint32_t> idx;
  AddBox({-20.0f, -0.5f, -20.0f}, {20.0f, 0.0f, 20.0f}, &pos, &idx);
  AddBox({-1.0f, 0.0f, -3.2f}, {1.0f, 8.0f, -1.2f}, &pos, &idx);
  CollisionWorld world;
  world.Build(pos, idx);
  return world;
}

// Where the eye sits at the set distance, and whether the line from the pivot to it and the
// room round it are free of the level.
struct FullView {
  glm::vec3 pivot{0.0f};
  glm::vec3 eye{0.0f};
  bool clear = false;
};

FullView FullDistance(const CollisionWorld& world, const glm::vec3& feet) {
  FullView v;
  v.pivot = feet + kPivotFromFeet;
  const glm::vec3 back(0.0f, std::sin(kPitch), -std::cos(kPitch));
  v.eye = v.pivot + back * kDistance;
  RayHit hit;
  Contact contact[1];
  v.clear = !world.Raycast(v.pivot, back, kDistance + kEyeRoom, &hit) &&
            world.OverlapCapsule({v.eye, v.eye, kEyeRoom}, contact, 1) == 0;
  return v;
}

OrbitCamera StartCamera() {
  OrbitCamera camera;
  camera.SetYaw(0.0f);
  camera.SetPitch(kPitch);
  camera.SetDistance(kDistance);
  return camera;
}

TEST(FollowCamera, ComesInAtOnceBeforeAPillarAndIsBackWithinHalfASecondOfClearingIt) {
  const CollisionWorld world = PillarLevel();
  OrbitCamera camera = StartCamera();
  glm::vec3 feet(0.0f);
  // `middle` at the feet: the first sight keeps the yaw it was given.
  camera.FollowPlayer(feet, feet, kFov, &world);
  const FullView first = FullDistance(world, feet);
  ASSERT_FALSE(first.clear) << "the pillar must stand between the pivot and the set distance";
  const float pulled = glm::length(camera.eye() - first.pivot);
  std::printf("pillar behind: eye %.2f m from the pivot (set %.1f m)\n", pulled, kDistance);
  EXPECT_LT(pulled, 1.2f) << "the eye stays in front of the pillar, which is 1.2 m behind";
  // Nothing between the pivot and the eye, from the very first frame.
  RayHit hit;
  const glm::vec3 to_eye = camera.eye() - first.pivot;
  EXPECT_FALSE(world.Raycast(first.pivot, glm::normalize(to_eye), glm::length(to_eye), &hit));

  // Walking away along +Z, one frame at a time, until 2 s after the line cleared.
  float t = 0.0f;
  float cleared_at = -1.0f, back_at = -1.0f;
  for (int frame = 0; frame < 600; ++frame) {
    t += kDt;
    feet.z += kWalk * kDt;
    camera.FollowPlayer(feet, feet, kFov, &world);
    const FullView full = FullDistance(world, feet);
    const float distance = glm::length(camera.eye() - full.pivot);
    // The eye is never farther out than the pillar lets it be.
    const glm::vec3 dir = (camera.eye() - full.pivot) / distance;
    EXPECT_FALSE(world.Raycast(full.pivot, dir, distance, &hit)) << "at " << t << " s";
    if (full.clear && cleared_at < 0.0f) cleared_at = t;
    if (cleared_at >= 0.0f && back_at < 0.0f && std::abs(distance - kDistance) <= 0.01f) {
      back_at = t;
    }
    if (cleared_at >= 0.0f && t > cleared_at + 2.0f) break;
  }
  std::printf("line to the set distance clear at %.3f s, eye back at it at %.3f s\n", cleared_at,
              back_at);
  ASSERT_GE(cleared_at, 0.0f) << "walking away never cleared the pillar";
  ASSERT_GE(back_at, 0.0f) << "the eye never came back to its set distance";
  EXPECT_LE(back_at - cleared_at, 0.5f + 1e-4f);
}

}  // namespace
}  // namespace howl
