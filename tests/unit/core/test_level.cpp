#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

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
