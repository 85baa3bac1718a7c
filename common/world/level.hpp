// A level as loaded from a glTF 2.0 file: collision triangles, render meshes, targets and spawn
// points. All positions are in world space, metres, +Y up (glTF's convention).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace howl {

// One glTF mesh primitive of the level, flattened to world space, for drawing.
struct LevelMesh {
  std::string name;            // glTF node name
  glm::vec4 base_color{1.0f};  // material baseColorFactor, linear RGBA
  uint32_t first_index = 0;    // into Level::indices
  uint32_t index_count = 0;
};

// A target node `target.NN`. Targets on a rail move back and forth between `position` and
// `rail_end` (ping-pong, one full back-and-forth every `rail_period_s` seconds).
struct TargetSpec {
  // Hit sphere radius of a target whose node sets no `extras.radius`, metres.
  static constexpr float kDefaultTargetRadius = 0.4f;

  std::string name;
  glm::vec3 position{0.0f};             // centre at rail phase 0, world metres
  glm::vec3 rail_end{0.0f};             // other end of the rail; equals position when static
  float rail_period_s = 0.0f;           // 0 for a static target
  float radius = kDefaultTargetRadius;  // hit sphere radius, metres
  bool OnRail() const { return rail_period_s > 0.0f; }
};

// A node `spawn.*`: where a player's feet start, facing `yaw` (radians about +Y, 0 faces +Z).
struct SpawnPoint {
  glm::vec3 position{0.0f};
  float yaw = 0.0f;
};

struct Level {
  std::string path;
  // Static collision geometry (every mesh node except targets), world space, CCW front faces.
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // per vertex, same count as positions
  std::vector<uint32_t> indices;   // triangle list into positions
  std::vector<LevelMesh> meshes;
  std::vector<TargetSpec> targets;  // sorted by name: target.00 ... target.09
  std::vector<SpawnPoint> spawns;   // sorted by node name
  glm::vec3 bounds_min{0.0f};       // of the static geometry
  glm::vec3 bounds_max{0.0f};
};

// Loads `path` (.gltf or .glb). On failure returns false and sets *error to a message that names
// the file and the problem ("assets/levels/x.gltf: no node named target.03").
bool LoadLevel(const std::string& path, Level* out, std::string* error);

// Position of a target's centre at simulation time `time_s` (seconds since the match started).
glm::vec3 TargetPositionAt(const TargetSpec& target, double time_s);

}  // namespace howl
