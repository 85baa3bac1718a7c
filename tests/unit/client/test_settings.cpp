// The player's config file (client/app/settings.cpp): values out of range are clamped and
// values of the wrong type are named, each with one warning, while every other setting in the
// file still applies; what is saved reads back the same, without float noise.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "client/app/settings.hpp"

namespace howl {
namespace {

namespace fs = std::filesystem;

class SettingsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("howl-settings-" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "config.json").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Write(const std::string& text) const { std::ofstream(path_) << text; }
  std::string Read() const {
    std::ifstream f(path_);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }

  fs::path dir_;
  std::string path_;
};

TEST_F(SettingsFile, AValueOfTheWrongTypeIsNamedAndTheOthersAreKept) {
  Write(R"({"volume": "loud", "vsync": 1, "fov_deg": 90, "mute": true,
            "keys": {"forward": "w", "back": 90}})");
  Settings s;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(LoadSettings(path_, &s, &error, &warnings)) << error;
  EXPECT_FLOAT_EQ(s.volume, 0.8f);  // the default, kept
  EXPECT_TRUE(s.vsync);
  EXPECT_FLOAT_EQ(s.camera.fov_deg, 90.0f);  // the rest of the file applies
  EXPECT_TRUE(s.mute);
  EXPECT_EQ(s.keys.forward, KeyBindings{}.forward);
  EXPECT_EQ(s.keys.back, 90);
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_EQ(warnings[0], path_ + ": vsync 1 is not true or false; keeping true");
  EXPECT_EQ(warnings[1], path_ + ": volume \"loud\" is not a number; keeping 0.8");
  EXPECT_EQ(warnings[2], path_ + ": keys.forward \"w\" is not a key code in 32..348; keeping 87");
}

TEST_F(SettingsFile, InRangeValuesGiveNoWarningOutOfRangeOnesAreClamped) {
  Write(R"({"volume": 0.8, "mouse_sensitivity": 0.05, "fov_deg": 111, "edge_pan_speed": -1})");
  Settings s;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(LoadSettings(path_, &s, &error, &warnings)) << error;
  ASSERT_EQ(warnings.size(), 2u) << warnings[0];
  EXPECT_EQ(warnings[0], path_ + ": edge_pan_speed -1 is outside 0..10; using 0");
  EXPECT_EQ(warnings[1], path_ + ": fov_deg 111 is outside 40..110; using 110");
  EXPECT_FLOAT_EQ(s.camera.fov_deg, 110.0f);
  EXPECT_FLOAT_EQ(s.camera.edge_pan_speed, 0.0f);
}

TEST_F(SettingsFile, SavedValuesAreRoundedAndReadBackWithoutWarnings) {
  Settings s;
  s.volume = 0.8f;
  s.camera.sensitivity = 1.0f / 3.0f;
  s.camera.fov_deg = 72.5f;
  std::string error;
  ASSERT_TRUE(SaveSettings(path_, s, &error)) << error;
  const std::string text = Read();
  EXPECT_NE(text.find("\"volume\": 0.8,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"mouse_sensitivity\": 0.3333,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"fov_deg\": 72.5,"), std::string::npos) << text;
  EXPECT_EQ(text.find("0000000"), std::string::npos) << text;
  Settings back;
  std::vector<std::string> warnings;
  ASSERT_TRUE(LoadSettings(path_, &back, &error, &warnings)) << error;
  EXPECT_TRUE(warnings.empty()) << warnings[0];
  EXPECT_FLOAT_EQ(back.volume, 0.8f);
  EXPECT_FLOAT_EQ(back.camera.fov_deg, 72.5f);
  EXPECT_NEAR(back.camera.sensitivity, 1.0f / 3.0f, 1e-4f);
}

TEST_F(SettingsFile, AFileThatIsNotAnObjectKeepsTheDefaultsAndOneThatDoesNotParseIsAnError) {
  Write("[1, 2, 3]");
  Settings s;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(LoadSettings(path_, &s, &error, &warnings)) << error;
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], path_ + ": not a JSON object of settings; using the defaults");
  Write("{ \"volume\": ");
  EXPECT_FALSE(LoadSettings(path_, &s, &error, &warnings));
  EXPECT_EQ(error.rfind(path_ + ": ", 0), 0u) << error;
}

}  // namespace
}  // namespace howl
