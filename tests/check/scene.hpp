// Staged scenes for the check mode: the local player and the embedded bots walk, with ordinary
// movement inputs through the real server, to fixed spots on the arena's stairs and ramp, so a
// screenshot shows animated wolves standing on steps; or the player alone to a spot that tests
// the camera or the HUD (beside a wall, behind a pillar); the tail scene stands the player alone
// on flat ground, seen from the side, and then turns it on the spot. World space, metres,
// radians.
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace howl {

class CollisionWorld;

enum class SceneKind { kNone, kStairs, kAim, kWall, kBlocked, kTail };

// "none", "stairs", "aim", "wall", "blocked" or "tail"; false for anything else.
bool ParseScene(const std::string& name, SceneKind* kind);

// One tick's movement for an actor: the world-space direction to walk and the yaw to face.
struct SceneMove {
  glm::vec3 walk{0.0f};  // horizontal, length in [0, 1] (fraction of the top speed)
  float yaw = 0.0f;      // radians about +Y, 0 faces +Z
  // The same walk as movement axes relative to `yaw`, as a player's keys would give them.
  float forward = 0.0f, right = 0.0f;
  float aim_pitch = 0.0f;  // radians above the horizon the actor aims, straight ahead
};

class SceneDirector {
 public:
  // Builds a walkable grid of the arena from `world` (about 40 x 40 one-metre cells). `actors`
  // is the local player plus the embedded bots; the scene stages as many as it has spots for.
  SceneDirector(SceneKind kind, const CollisionWorld& world, int actors);

  // Slot 0 is the local player, slot 1 + i embedded bot i. False when the scene has no spot for
  // the slot (that actor plays as usual).
  bool HasSlot(int slot) const;
  // The movement for `slot` standing at `feet` (world metres) this tick.
  SceneMove Steer(int slot, const glm::vec3& feet);
  // True once every staged actor stands on its spot.
  bool Staged() const;
  // Where each staged actor is ("1: climbing, 0.42 m from its spot; ..."), for error messages.
  std::string Describe() const;
  // Yaw (radians) and pitch (radians above the horizon) the camera looks along in this scene.
  float CameraYaw() const { return camera_yaw_; }
  float CameraPitch() const { return camera_pitch_; }
  float CameraDistance() const { return camera_distance_; }  // metres from the focus

 private:
  struct Spot {
    glm::vec3 hub{0.0f};       // open ground the route planner leads to, world metres
    glm::vec3 approach{0.0f};  // on the ground in front of the first step or the ramp's foot
    glm::vec3 stand{0.0f};     // on the steps or the slope (y unused)
    float yaw = 0.0f;          // facing while climbing and standing
    float aim_pitch = 0.0f;    // radians above the horizon, aiming straight ahead
  };
  enum class Phase { kRoute, kApproach, kClimb, kStand };
  struct Actor {
    Phase phase = Phase::kRoute;
    bool seen = false;
    glm::vec3 feet{0.0f};  // last position steered from, world metres
    int stand_ticks = 0;   // Steer calls since it reached its spot
  };
  // Dijkstra over the walkable cells toward `hub`, for one distance field.
  std::vector<float> Field(const glm::vec3& hub) const;
  bool Clear(const glm::vec3& from, const glm::vec3& to) const;
  int CellAt(const glm::vec3& p) const;
  glm::vec3 CellCentre(int cell) const;
  glm::vec3 NextRoutePoint(const glm::vec3& feet, const std::vector<float>& field) const;

  const CollisionWorld& world_;
  std::vector<Spot> spots_;
  std::vector<int> spot_field_;             // per spot, index into fields_
  std::vector<std::vector<float>> fields_;  // per hub: metres to the hub, < 0 where unwalkable
  std::vector<bool> walkable_;              // per cell
  std::vector<Actor> actors_;               // per slot
  float camera_yaw_ = 0.0f, camera_pitch_ = 0.5f, camera_distance_ = 6.0f;
  bool turn_on_spot_ = false;  // the tail scene: the player turns once it has stood a while
};

}  // namespace howl
