#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <glm/geometric.hpp>

#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl {
namespace {

namespace fs = std::filesystem;

const std::string kArena = HOWL_SOURCE_DIR "/assets/levels/arena.gltf";

std::string ReadFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void WriteFile(const fs::path& p, const std::string& data) {
  std::ofstream f(p, std::ios::binary);
  f << data;
}

class TempDir {
 public:
  TempDir() {
    path_ =
        fs::temp_directory_path() /
        ("howl_level_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

const LevelMesh* FindMesh(const Level& level, const std::string& name) {
  for (const LevelMesh& m : level.meshes)
    if (m.name == name) return &m;
  return nullptr;
}

TEST(Level, LoadsTheArena) {
  Level level;
  std::string error;
  ASSERT_TRUE(LoadLevel(kArena, &level, &error)) << error;
  EXPECT_EQ(level.path, kArena);
  ASSERT_EQ(level.targets.size(), 10u);
  for (size_t i = 0; i < level.targets.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "target.%02d", static_cast<int>(i));
    EXPECT_EQ(level.targets[i].name, name);
    EXPECT_FLOAT_EQ(level.targets[i].radius, 0.4f);
    EXPECT_GE(level.targets[i].position.y, 1.0f);
    EXPECT_LE(level.targets[i].position.y, 2.5f + 0.001f);
  }
  const auto rails = std::count_if(level.targets.begin(), level.targets.end(),
                                   [](const TargetSpec& t) { return t.OnRail(); });
  EXPECT_GE(rails, 2);
  EXPECT_GE(level.spawns.size(), 8u);
  for (const SpawnPoint& s : level.spawns) {
    EXPECT_NEAR(s.position.y, 0.0f, 1e-5f);
    EXPECT_LT(std::abs(s.position.x), 19.0f);
    EXPECT_LT(std::abs(s.position.z), 19.0f);
  }
  EXPECT_EQ(level.normals.size(), level.positions.size());
  EXPECT_EQ(level.indices.size() % 3, 0u);
  for (uint32_t i : level.indices)
    ASSERT_LT(i, level.positions.size());
  EXPECT_NEAR(level.bounds_min.x, -20.0f, 1e-4f);
  EXPECT_NEAR(level.bounds_max.x, 20.0f, 1e-4f);
  EXPECT_NEAR(level.bounds_max.y, 3.0f, 1e-4f);
  // Every piece has a name and a muted (not pure white) colour; the targets are not geometry.
  for (const LevelMesh& m : level.meshes) {
    EXPECT_FALSE(m.name.empty());
    EXPECT_LT(m.base_color.x + m.base_color.y + m.base_color.z, 2.5f) << m.name;
    EXPECT_NE(m.name.rfind("target.", 0), 0u);
    EXPECT_LE(m.first_index + m.index_count, level.indices.size());
  }
  for (const char* piece : {"ground", "stairs", "platform.stairs", "ramp.gentle", "ramp.steep",
                            "pillar.00", "cover.00", "wall.north"})
    EXPECT_NE(FindMesh(level, piece), nullptr) << piece;
}

TEST(Level, SpawnYawComesFromTheNodeRotation) {
  Level level;
  std::string error;
  ASSERT_TRUE(LoadLevel(kArena, &level, &error)) << error;
  // spawn.00 faces +Z (yaw 0), spawn.02 faces -X (yaw -pi/2).
  EXPECT_NEAR(level.spawns[0].yaw, 0.0f, 1e-5f);
  EXPECT_NEAR(level.spawns[2].yaw, -1.5707963f, 1e-5f);
}

TEST(Level, ArenaStairStepsRiseBetween15And30Centimetres) {
  Level level;
  std::string error;
  ASSERT_TRUE(LoadLevel(kArena, &level, &error)) << error;
  const LevelMesh* stairs = FindMesh(level, "stairs");
  ASSERT_NE(stairs, nullptr);
  // Heights of the upward-facing treads, plus the ground and the platform they lead to.
  std::set<float> heights = {0.0f};
  for (uint32_t i = stairs->first_index; i < stairs->first_index + stairs->index_count; i += 3) {
    const glm::vec3& a = level.positions[level.indices[i]];
    const glm::vec3& b = level.positions[level.indices[i + 1]];
    const glm::vec3& c = level.positions[level.indices[i + 2]];
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    if (n.y > 0.99f) heights.insert(std::round(a.y * 1000.0f) / 1000.0f);
  }
  const LevelMesh* platform = FindMesh(level, "platform.stairs");
  ASSERT_NE(platform, nullptr);
  float top = -1.0f;
  for (uint32_t i = platform->first_index; i < platform->first_index + platform->index_count; ++i)
    top = std::max(top, level.positions[level.indices[i]].y);
  heights.insert(std::round(top * 1000.0f) / 1000.0f);
  ASSERT_GE(heights.size(), 4u);
  float prev = -1.0f;
  for (float h : heights) {
    if (prev >= 0.0f) {
      EXPECT_GE(h - prev, 0.15f - 1e-4f);
      EXPECT_LE(h - prev, 0.30f + 1e-4f);
    }
    prev = h;
  }
}

TEST(Level, TargetPositionPingPongsAlongTheRail) {
  TargetSpec t;
  t.position = {0, 2, 0};
  t.rail_end = {10, 2, 0};
  t.rail_period_s = 4.0f;
  EXPECT_NEAR(TargetPositionAt(t, 0.0).x, 0.0f, 1e-5f);
  EXPECT_NEAR(TargetPositionAt(t, 1.0).x, 5.0f, 1e-4f);
  EXPECT_NEAR(TargetPositionAt(t, 2.0).x, 10.0f, 1e-5f);
  EXPECT_NEAR(TargetPositionAt(t, 3.0).x, 5.0f, 1e-4f);
  EXPECT_NEAR(TargetPositionAt(t, 4.0).x, 0.0f, 1e-5f);
  EXPECT_NEAR(TargetPositionAt(t, 4000.5).x, TargetPositionAt(t, 0.5).x, 1e-3f);
  EXPECT_NEAR(TargetPositionAt(t, -1.0).x, 5.0f, 1e-4f);
  // Stays on the segment and moves smoothly (no jumps between nearby times).
  for (double time = 0.0; time < 8.0; time += 0.01) {
    const glm::vec3 a = TargetPositionAt(t, time), b = TargetPositionAt(t, time + 0.01);
    EXPECT_GE(a.x, -1e-5f);
    EXPECT_LE(a.x, 10.0f + 1e-5f);
    EXPECT_LT(glm::length(b - a), 0.1f);
  }
  TargetSpec still;
  still.position = {1, 2, 3};
  EXPECT_EQ(TargetPositionAt(still, 12.3), still.position);
}

// A hand-built model: a parent node (translated, turned 90 degrees about +Y, scaled by 2) holding
// a one-triangle mesh, a target and a spawn; a second root uses a matrix.
tinygltf::Model HierarchyModel() {
  tinygltf::Model m;
  m.asset.version = "2.0";
  const float pos[] = {0, 0, 0, 1, 0, 0, 0, 0, 1};  // CCW seen from -Y... any winding is fine
  const uint16_t idx[] = {0, 1, 2, 0};              // 4th entry pads to 4 bytes
  tinygltf::Buffer buf;
  buf.data.resize(sizeof pos + sizeof idx);
  std::memcpy(buf.data.data(), pos, sizeof pos);
  std::memcpy(buf.data.data() + sizeof pos, idx, sizeof idx);
  m.buffers.push_back(buf);
  tinygltf::BufferView vp, vi;
  vp.buffer = 0;
  vp.byteLength = sizeof pos;
  vi.buffer = 0;
  vi.byteOffset = sizeof pos;
  vi.byteLength = 6;
  m.bufferViews = {vp, vi};
  tinygltf::Accessor ap, ai;
  ap.bufferView = 0;
  ap.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  ap.type = TINYGLTF_TYPE_VEC3;
  ap.count = 3;
  ap.minValues = {0, 0, 0};
  ap.maxValues = {1, 0, 1};
  ai.bufferView = 1;
  ai.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  ai.type = TINYGLTF_TYPE_SCALAR;
  ai.count = 3;
  m.accessors = {ap, ai};
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = 0;
  prim.indices = 1;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh mesh;
  mesh.name = "tri";
  mesh.primitives = {prim};
  m.meshes = {mesh};
  tinygltf::Node parent, child, target, spawn, matrix_node;
  parent.name = "group";
  parent.translation = {10, 0, 0};
  parent.rotation = {0, 0.70710678118654752, 0, 0.70710678118654752};  // +90 deg about +Y
  parent.scale = {2, 2, 2};
  parent.children = {1, 2, 3};
  child.name = "floor";
  child.mesh = 0;
  target.name = "target.00";
  target.translation = {0, 1, 1};
  spawn.name = "spawn.00";
  spawn.translation = {0, 0, 1};
  matrix_node.name = "moved";
  matrix_node.mesh = 0;
  matrix_node.matrix = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 5, 0, 1};  // translate +5 in y
  m.nodes = {parent, child, target, spawn, matrix_node};
  tinygltf::Scene scene;
  scene.nodes = {0, 4};
  m.scenes = {scene};
  m.defaultScene = 0;
  return m;
}

TEST(Level, FlattensTheHierarchyFromGlb) {
  TempDir dir;
  tinygltf::Model model = HierarchyModel();
  tinygltf::TinyGLTF gltf;
  const fs::path p = dir.path() / "tiny.glb";
  ASSERT_TRUE(gltf.WriteGltfSceneToFile(&model, p.string(), true, true, true, true));
  Level level;
  std::string error;
  ASSERT_TRUE(LoadLevel(p.string(), &level, &error)) << error;
  ASSERT_EQ(level.positions.size(), 6u);
  // Local (1, 0, 0) scaled by 2 and turned +90 degrees about Y -> (0, 0, -2), then +10 in x.
  EXPECT_NEAR(level.positions[1].x, 10.0f, 1e-5f);
  EXPECT_NEAR(level.positions[1].z, -2.0f, 1e-5f);
  // Local (0, 0, 1) -> (2, 0, 0) -> (12, 0, 0).
  EXPECT_NEAR(level.positions[2].x, 12.0f, 1e-5f);
  EXPECT_NEAR(level.positions[2].z, 0.0f, 1e-5f);
  EXPECT_NEAR(level.positions[3].y, 5.0f, 1e-5f);  // matrix node
  // Normals are computed when the file has none, and are unit length.
  for (const glm::vec3& n : level.normals)
    EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
  ASSERT_EQ(level.targets.size(), 1u);
  EXPECT_NEAR(level.targets[0].position.x, 12.0f, 1e-5f);
  EXPECT_NEAR(level.targets[0].position.y, 2.0f, 1e-5f);
  EXPECT_FALSE(level.targets[0].OnRail());
  EXPECT_EQ(level.targets[0].rail_end, level.targets[0].position);
  ASSERT_EQ(level.spawns.size(), 1u);
  EXPECT_NEAR(level.spawns[0].position.x, 12.0f, 1e-5f);
  EXPECT_NEAR(level.spawns[0].yaw, 1.5707963f, 1e-5f);  // local +Z turned to +X
  ASSERT_EQ(level.meshes.size(), 2u);
  EXPECT_EQ(level.meshes[0].name, "floor");
  EXPECT_EQ(level.meshes[0].base_color, glm::vec4(1.0f));  // no material
}

TEST(Level, CyclicNodesAndNonTrianglesAreRejected) {
  TempDir dir;
  tinygltf::TinyGLTF gltf;
  {
    tinygltf::Model model = HierarchyModel();
    model.nodes[1].children = {0};  // floor -> group -> floor
    const fs::path p = dir.path() / "cycle.gltf";
    ASSERT_TRUE(gltf.WriteGltfSceneToFile(&model, p.string(), false, true, true, false));
    Level level;
    std::string error;
    EXPECT_FALSE(LoadLevel(p.string(), &level, &error));
    EXPECT_NE(error.find("twice"), std::string::npos) << error;
  }
  {
    tinygltf::Model model = HierarchyModel();
    model.meshes[0].primitives[0].mode = TINYGLTF_MODE_LINE;
    const fs::path p = dir.path() / "lines.gltf";
    ASSERT_TRUE(gltf.WriteGltfSceneToFile(&model, p.string(), false, true, true, false));
    Level level;
    std::string error;
    EXPECT_FALSE(LoadLevel(p.string(), &level, &error));
    EXPECT_NE(error.find("not a triangle list"), std::string::npos) << error;
  }
  {
    tinygltf::Model model = HierarchyModel();
    model.accessors[1].count = 2;  // not a multiple of 3
    const fs::path p = dir.path() / "two.gltf";
    ASSERT_TRUE(gltf.WriteGltfSceneToFile(&model, p.string(), false, true, true, false));
    Level level;
    std::string error;
    EXPECT_FALSE(LoadLevel(p.string(), &level, &error));
    EXPECT_NE(error.find("multiple of 3"), std::string::npos) << error;
  }
}

// Every target can be seen from somewhere a player can stand: a point on walkable ground
// (found by a downward ray) with a clear line from eye height to the target's centre.
TEST(Level, EveryArenaTargetIsVisibleFromWalkableGround) {
  Level level;
  std::string error;
  ASSERT_TRUE(LoadLevel(kArena, &level, &error)) << error;
  CollisionWorld world;
  world.Build(level.positions, level.indices);
  std::vector<glm::vec3> eyes;
  for (float x = -19.0f; x <= 19.0f; x += 1.0f)
    for (float z = -19.0f; z <= 19.0f; z += 1.0f) {
      RayHit down;
      if (world.Raycast({x, 10.0f, z}, {0, -1, 0}, 20.0f, &down) && down.normal.y > 0.7f)
        eyes.push_back(down.point + glm::vec3(0, 1.5f, 0));
    }
  ASSERT_GT(eyes.size(), 500u);
  for (const TargetSpec& t : level.targets) {
    int seen = 0;
    for (const glm::vec3& eye : eyes) {
      const glm::vec3 to = t.position - eye;
      const float d = glm::length(to);
      RayHit hit;
      if (!world.Raycast(eye, to / d, d, &hit)) ++seen;
    }
    EXPECT_GE(seen, 20) << t.name;
  }
}

TEST(Level, MissingFileNamesTheFile) {
  Level level;
  std::string error;
  EXPECT_FALSE(LoadLevel("/nonexistent/dir/nothing.gltf", &level, &error));
  EXPECT_NE(error.find("/nonexistent/dir/nothing.gltf"), std::string::npos) << error;
}

TEST(Level, GarbageFilesAreParseErrors) {
  TempDir dir;
  for (const std::string& content :
       {std::string("this is not json"), std::string(""), std::string("{\"asset\":"),
        std::string("glTF\x02\0\0\0\xff\xff\xff\xff", 12), std::string("[1,2,3]"),
        std::string("{\"asset\":{\"version\":\"2.0\"}}")}) {
    const fs::path p = dir.path() / "bad.gltf";
    WriteFile(p, content);
    Level level;
    std::string error;
    EXPECT_FALSE(LoadLevel(p.string(), &level, &error)) << content;
    EXPECT_NE(error.find(p.string()), std::string::npos) << error;
  }
}

// Copies the arena into a temp dir with `edit` applied to the JSON text.
fs::path ArenaCopy(const TempDir& dir, const std::string& from, const std::string& to) {
  std::string json = ReadFile(kArena);
  if (!from.empty()) {
    // Every occurrence, so "no targets" really removes all of them.
    size_t at = json.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    for (; at != std::string::npos; at = json.find(from, at + to.size()))
      json.replace(at, from.size(), to);
  }
  const fs::path p = dir.path() / "arena.gltf";
  WriteFile(p, json);
  fs::copy_file(HOWL_SOURCE_DIR "/assets/levels/arena.bin", dir.path() / "arena.bin",
                fs::copy_options::overwrite_existing);
  return p;
}

TEST(Level, TruncatedBinIsAnError) {
  TempDir dir;
  const fs::path p = ArenaCopy(dir, "", "");
  Level level;
  std::string error;
  ASSERT_TRUE(LoadLevel(p.string(), &level, &error)) << error;  // the copy itself is fine
  const std::string bin = ReadFile(dir.path() / "arena.bin");
  for (size_t keep : {bin.size() - 1, bin.size() / 2, size_t{0}}) {
    WriteFile(dir.path() / "arena.bin", bin.substr(0, keep));
    EXPECT_FALSE(LoadLevel(p.string(), &level, &error)) << keep;
    EXPECT_NE(error.find(p.string()), std::string::npos) << error;
  }
  fs::remove(dir.path() / "arena.bin");
  EXPECT_FALSE(LoadLevel(p.string(), &level, &error));
}

TEST(Level, MalformedContentIsRejectedWithAReason) {
  struct Case {
    const char* from;
    const char* to;
    const char* expect;  // substring of the error
  };
  const Case cases[] = {
      {"\"target.", "\"notatarget.", "target"},
      {"\"spawn.", "\"nospawn.", "spawn"},
      {"\"componentType\": 5123", "\"componentType\": 5126", "index accessor"},
      {"\"componentType\": 5126", "\"componentType\": 5121", "FLOAT"},
      {"\"count\": 36", "\"count\": 36000", "past the end"},
      {"\"mode\": 4", "\"mode\": 1", "triangle"},
      {"\"radius\": 0.4", "\"radius\": -1.0", "radius"},
      {"\"rail_period_s\": 6.0", "\"rail_period_s\": \"slow\"", "rail"},
      {"\"bufferView\": 2,", "\"bufferView\": 999,", "bufferView"},
      {"\"mesh\": 0", "\"mesh\": 77", "mesh"},
  };
  for (const Case& c : cases) {
    TempDir dir;
    const fs::path p = ArenaCopy(dir, c.from, c.to);
    Level level;
    std::string error;
    EXPECT_FALSE(LoadLevel(p.string(), &level, &error)) << c.from << " -> " << c.to;
    EXPECT_NE(error.find(p.string()), std::string::npos) << error;
    EXPECT_NE(error.find(c.expect), std::string::npos) << c.from << ": " << error;
  }
}

TEST(Level, OutOfRangeIndicesAreRejected) {
  TempDir dir;
  const fs::path p = ArenaCopy(dir, "", "");
  // Overwrite the ground's first index (bufferView 2 starts after 2 x 24 x 12 bytes) with 9999.
  std::string bin = ReadFile(dir.path() / "arena.bin");
  const size_t at = 2 * 24 * 12;
  bin[at] = static_cast<char>(0x0f);
  bin[at + 1] = static_cast<char>(0x27);
  WriteFile(dir.path() / "arena.bin", bin);
  Level level;
  std::string error;
  EXPECT_FALSE(LoadLevel(p.string(), &level, &error));
  EXPECT_NE(error.find("out of range"), std::string::npos) << error;
}

TEST(Level, RandomByteFlipsNeverCrash) {
  TempDir dir;
  const fs::path p = ArenaCopy(dir, "", "");
  const std::string json = ReadFile(p);
  uint32_t x = 99u;
  int failures = 0;
  for (int i = 0; i < 200; ++i) {
    std::string mutated = json;
    for (int k = 0; k < 4; ++k) {
      x = x * 1664525u + 1013904223u;
      const size_t at = (x >> 8) % mutated.size();
      x = x * 1664525u + 1013904223u;
      mutated[at] = static_cast<char>("0123456789-.e,:[]{}\" aZ"[(x >> 8) % 23]);
    }
    WriteFile(p, mutated);
    Level level;
    std::string error;
    if (!LoadLevel(p.string(), &level, &error)) {
      ++failures;
      EXPECT_FALSE(error.empty());
    }
  }
  EXPECT_GT(failures, 0);
}

}  // namespace
}  // namespace howl
