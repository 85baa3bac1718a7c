// Regenerates the sounds with the built howl-gen-sounds (it lands beside this test binary) and
// compares the bytes with the committed assets/sounds/*.wav.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "client/audio/sound_id.hpp"

namespace {

namespace fs = std::filesystem;

std::string ReadFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

fs::path Generator() {
  return fs::read_symlink("/proc/self/exe").parent_path() / "howl-gen-sounds";
}

TEST(AssetsSounds, GeneratorReproducesTheCommittedFiles) {
  const fs::path generator = Generator();
  if (!fs::exists(generator)) FAIL() << generator << " is not built (ninja howl-gen-sounds)";
  const fs::path out =
      fs::temp_directory_path() /
      ("howl_gen_sounds_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string cmd = "'" + generator.string() + "' '" + out.string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  size_t total = 0;
  for (const howl::SoundInfo& info : howl::kSounds) {
    const std::string name = std::string(info.name) + ".wav";
    const std::string fresh = ReadFile(out / name);
    const std::string committed = ReadFile(fs::path(HOWL_SOURCE_DIR) / "assets/sounds" / name);
    ASSERT_FALSE(fresh.empty()) << name;
    EXPECT_TRUE(fresh == committed)
        << name << " differs from the committed file: rerun howl-gen-sounds assets/sounds";
    total += committed.size();
  }
  EXPECT_LT(total, 100u * 1024u) << "the sounds should stay small";
  fs::remove_all(out);
}

TEST(AssetsSounds, GeneratorRejectsMissingArguments) {
  const fs::path generator = Generator();
  if (!fs::exists(generator)) FAIL() << generator << " is not built";
  EXPECT_NE(std::system(("'" + generator.string() + "' 2>/dev/null").c_str()), 0);
  EXPECT_NE(std::system(("'" + generator.string() + "' /nonexistent/dir 2>/dev/null").c_str()), 0);
}

}  // namespace
