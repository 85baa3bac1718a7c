// The OpenAL output on a loopback device (mixed only when the test asks, so deterministic and
// with no sound card): the committed sounds reach the output, a closed device and a muted one
// stay silent, distance lowers the gain.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "client/audio/audio_device.hpp"
#include "client/audio/sound_bank.hpp"

namespace howl {
namespace {

constexpr int kRate = 44100;

// Root mean square of the next `seconds` of output, both channels.
float RenderRms(AudioDevice* device, float seconds) {
  std::vector<float> stereo(2 * static_cast<size_t>(seconds * kRate));
  EXPECT_TRUE(device->Render(stereo));
  double sum = 0.0;
  for (float v : stereo)
    sum += static_cast<double>(v) * v;
  return static_cast<float>(std::sqrt(sum / static_cast<double>(stereo.size())));
}

class AudioDeviceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(device_.OpenLoopback(kRate, &error)) << error;
    std::vector<std::string> warnings;
    ASSERT_EQ(LoadSoundBank(std::string(HOWL_SOURCE_DIR) + "/assets/sounds", &device_, &warnings),
              static_cast<int>(kSoundCount));
    EXPECT_TRUE(warnings.empty());
    device_.SetListener(glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, -1.0f), glm::vec3(0.0f, 1.0f, 0.0f));
  }

  SoundCue Cue(SoundId id, glm::vec3 at) {
    SoundCue c;
    c.id = id;
    c.position = at;
    return c;
  }

  AudioDevice device_;
};

TEST(AudioDeviceClosed, DoesNothing) {
  AudioDevice device;
  EXPECT_FALSE(device.IsOpen());
  EXPECT_FALSE(device.Play(SoundCue{}));
  std::vector<float> out(64);
  EXPECT_FALSE(device.Render(out));
  EXPECT_EQ(device.ClockS(), 0.0);
  std::vector<std::string> warnings;
  EXPECT_EQ(LoadSoundBank("/nonexistent", &device, &warnings), 0);
  device.SetVolume(1.0f);
  device.Drain(1.0);
}

TEST_F(AudioDeviceTest, SilentUntilASoundPlays) {
  EXPECT_EQ(RenderRms(&device_, 0.2f), 0.0f);
}

TEST_F(AudioDeviceTest, AShotAndAFootstepReachTheOutputAndEnd) {
  for (SoundId id : {SoundId::kShot, SoundId::kFootstep}) {
    ASSERT_TRUE(device_.Play(Cue(id, glm::vec3(0.0f, 0.0f, -2.0f)))) << Info(id).name;
    EXPECT_EQ(device_.PlayingCount(), 1);
    const float length = device_.DurationS(id);
    EXPECT_GT(RenderRms(&device_, length), 0.02f) << Info(id).name;
    // Past its end (and the mixer's update) the output is silent again.
    RenderRms(&device_, 0.05f);
    EXPECT_EQ(device_.PlayingCount(), 0);
    EXPECT_EQ(RenderRms(&device_, 0.2f), 0.0f) << Info(id).name;
  }
}

TEST_F(AudioDeviceTest, MutedIsSilentAndDistanceIsQuieter) {
  device_.SetVolume(0.0f);
  ASSERT_TRUE(device_.Play(Cue(SoundId::kShot, glm::vec3(0.0f, 0.0f, -2.0f))));
  EXPECT_EQ(RenderRms(&device_, 0.2f), 0.0f);
  RenderRms(&device_, 0.1f);
  device_.SetVolume(1.0f);
  ASSERT_TRUE(device_.Play(Cue(SoundId::kFootstep, glm::vec3(0.0f, 0.0f, -2.0f))));
  const float near = RenderRms(&device_, 0.2f);
  ASSERT_TRUE(device_.Play(Cue(SoundId::kFootstep, glm::vec3(0.0f, 0.0f, -24.0f))));
  const float far = RenderRms(&device_, 0.2f);
  EXPECT_GT(far, 0.0f);
  // Clamped inverse distance from a 3 m reference: 24 m is an eighth of the gain.
  EXPECT_NEAR(far / near, 3.0f / 24.0f, 0.03f);
}

TEST_F(AudioDeviceTest, BusySourcesDropTheCue) {
  for (int i = 0; i < kAudioSources; ++i)
    ASSERT_TRUE(device_.Play(Cue(SoundId::kRoundEnd, glm::vec3(0.0f))));
  EXPECT_FALSE(device_.Play(Cue(SoundId::kShot, glm::vec3(0.0f))));
  EXPECT_EQ(device_.PlayingCount(), kAudioSources);
}

TEST_F(AudioDeviceTest, TheClockCountsTheMixedOutput) {
  const double before = device_.ClockS();
  RenderRms(&device_, 0.5f);
  EXPECT_NEAR(device_.ClockS() - before, 0.5, 0.001);
}

}  // namespace
}  // namespace howl
