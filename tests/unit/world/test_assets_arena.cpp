// Regenerates the arena with the built howl-gen-arena (it lands beside this test binary) and
// compares the bytes with the committed assets/levels/arena.gltf and arena.bin.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

std::string ReadFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

TEST(AssetsArena, GeneratorReproducesTheCommittedFiles) {
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const fs::path generator = self.parent_path() / "howl-gen-arena";
  if (!fs::exists(generator)) FAIL() << generator << " is not built (ninja howl-gen-arena)";
  const fs::path out =
      fs::temp_directory_path() /
      ("howl_gen_arena_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string cmd = "'" + generator.string() + "' '" + out.string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  for (const char* name : {"arena.gltf", "arena.bin"}) {
    const std::string fresh = ReadFile(out / name);
    const std::string committed = ReadFile(fs::path(HOWL_SOURCE_DIR) / "assets/levels" / name);
    ASSERT_FALSE(fresh.empty()) << name;
    EXPECT_EQ(fresh.size(), committed.size()) << name;
    EXPECT_TRUE(fresh == committed)
        << name << " differs from the committed file: rerun howl-gen-arena assets/levels";
  }
  fs::remove_all(out);
}

TEST(AssetsArena, GeneratorRejectsMissingArguments) {
  const fs::path generator = fs::read_symlink("/proc/self/exe").parent_path() / "howl-gen-arena";
  if (!fs::exists(generator)) FAIL() << generator << " is not built";
  const std::string cmd = "'" + generator.string() + "' 2>/dev/null";
  EXPECT_NE(std::system(cmd.c_str()), 0);
  const std::string bad = "'" + generator.string() + "' /nonexistent/dir 2>/dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
}

}  // namespace
