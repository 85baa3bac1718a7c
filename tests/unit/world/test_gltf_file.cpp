// ReadGltfFile and the level loader on paths and bytes that are not a glTF file: every refusal
// names the file and the problem, and nothing throws.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include "common/world/gltf_file.hpp"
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
    path_ = fs::temp_directory_path() /
            ("howl_gltf_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// The committed arena's JSON cut off halfway, beside a full copy of its .bin.
fs::path TruncatedArena(const fs::path& dir) {
  const std::string text = ReadFile(kArena);
  EXPECT_GT(text.size(), 100u);
  fs::copy_file(fs::path(kArena).parent_path() / "arena.bin", dir / "arena.bin");
  const fs::path p = dir / "arena.gltf";
  WriteFile(p, text.substr(0, text.size() / 2));
  return p;
}

fs::path Garbage(const fs::path& dir, const char* name) {
  std::string bytes;
  uint32_t x = 12345;
  for (int i = 0; i < 4096; ++i) {
    x = x * 1664525u + 1013904223u;
    bytes.push_back(static_cast<char>(x >> 24));
  }
  const fs::path p = dir / name;
  WriteFile(p, bytes);
  return p;
}

TEST(GltfFile, ReadsTheArena) {
  tinygltf::Model model;
  std::string error;
  ASSERT_TRUE(ReadGltfFile(kArena, &model, &error)) << error;
  EXPECT_FALSE(model.nodes.empty());
  ASSERT_EQ(model.buffers.size(), 1u);
  EXPECT_FALSE(model.buffers[0].data.empty());
}

TEST(GltfFile, RefusesAFolder) {
  TempDir dir;
  const fs::path folder = dir.path() / "level.gltf";
  fs::create_directories(folder);
  tinygltf::Model model;
  std::string error;
  EXPECT_FALSE(ReadGltfFile(folder.string(), &model, &error));
  EXPECT_EQ(error, folder.string() + ": is a folder, not a glTF file");
}

TEST(GltfFile, RefusesAMissingFile) {
  TempDir dir;
  const fs::path missing = dir.path() / "missing.glb";
  tinygltf::Model model;
  std::string error;
  EXPECT_FALSE(ReadGltfFile(missing.string(), &model, &error));
  EXPECT_EQ(error.rfind(missing.string() + ": ", 0), 0u) << error;
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
}

TEST(GltfFile, RefusesTruncatedAndGarbageFilesWithOneLineMessages) {
  TempDir dir;
  for (const fs::path& p : {TruncatedArena(dir.path()), Garbage(dir.path(), "noise.gltf")}) {
    tinygltf::Model model;
    std::string error;
    EXPECT_FALSE(ReadGltfFile(p.string(), &model, &error)) << p;
    EXPECT_EQ(error.rfind(p.string() + ": glTF parse error: ", 0), 0u) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
  // A GLB header whose chunk runs past the end of the file.
  std::string glb = ReadFile(Garbage(dir.path(), "noise.glb"));
  glb.replace(0, 4, "glTF");
  const fs::path cut = dir.path() / "cut.glb";
  WriteFile(cut, glb);
  tinygltf::Model model;
  std::string error;
  EXPECT_FALSE(ReadGltfFile(cut.string(), &model, &error));
  EXPECT_EQ(error.rfind(cut.string() + ": glTF parse error: ", 0), 0u) << error;
}

TEST(Level, RefusesAFolder) {
  TempDir dir;
  const fs::path folder = dir.path() / "arena.gltf";
  fs::create_directories(folder);
  Level level;
  std::string error;
  EXPECT_FALSE(LoadLevel(folder.string(), &level, &error));
  EXPECT_EQ(error, folder.string() + ": is a folder, not a glTF file");
}

TEST(Level, RefusesTruncatedAndGarbageGltf) {
  TempDir dir;
  for (const fs::path& p : {TruncatedArena(dir.path()), Garbage(dir.path(), "noise.gltf")}) {
    Level level;
    std::string error;
    EXPECT_FALSE(LoadLevel(p.string(), &level, &error)) << p;
    EXPECT_EQ(error.rfind(p.string() + ": glTF parse error: ", 0), 0u) << error;
  }
}

}  // namespace
}  // namespace howl
