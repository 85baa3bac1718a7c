#include "client/audio/sound_system.hpp"

#include <cstdio>

#include "client/audio/sound_bank.hpp"
#include "client/audio/wav_file.hpp"

namespace howl {

void SoundSystem::Start(const SoundSystemOptions& options) {
  options_ = options;
  std::string reason;
  if (!device_.Open(&reason)) {
    std::printf("howl: audio: %s, playing silently\n", reason.c_str());
    if (options.log) {
      silent_start_ = std::chrono::steady_clock::now();
      for (size_t k = 0; k < kSoundCount; ++k) {
        WavSound wav;
        std::string error;
        if (LoadWav(options.sound_dir + "/" + kSounds[k].name + ".wav", &wav, &error)) {
          silent_length_s_[k] = wav.DurationS();
        }
      }
    }
    return;
  }
  std::vector<std::string> warnings;
  const int loaded = LoadSoundBank(options.sound_dir, &device_, &warnings);
  for (const std::string& w : warnings)
    std::fprintf(stderr, "howl: audio: %s\n", w.c_str());
  std::printf("howl: audio: %s, %d of %zu sounds\n", device_.Name().c_str(), loaded, kSoundCount);
}

void SoundSystem::Update(const GameView& view, std::span<const PlayerFeet> feet,
                         const Listener& listener, float volume, bool play) {
  cues_.clear();
  sounds_.Collect(view, feet, listener.position, &cues_);
  if (!device_.IsOpen()) {
    if (!play || !options_.log) return;
    const double clock_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - silent_start_).count();
    for (const SoundCue& cue : cues_) {
      Log(clock_s, cue, silent_length_s_[static_cast<size_t>(cue.id)] / cue.pitch,
          listener.position);
    }
    return;
  }
  device_.SetListener(listener.position, listener.forward, listener.up);
  device_.SetVolume(volume);
  if (!play) return;
  for (const SoundCue& cue : cues_) {
    // Read before the start: the sound begins in the output at this clock or within the mixer's
    // next update after it.
    const double clock_s = device_.ClockS();
    if (!device_.Play(cue) || !options_.log) continue;
    Log(clock_s, cue, device_.DurationS(cue.id) / cue.pitch, listener.position);
  }
}

void SoundSystem::Log(double clock_s, const SoundCue& cue, float length_s,
                      const glm::vec3& listener) {
  const glm::vec3 at = cue.at_listener ? listener : cue.position;
  std::printf("howl: audio: %.4f s %s %.3f s gain %.2f at %.2f %.2f %.2f\n", clock_s,
              Info(cue.id).name, length_s, cue.gain, at.x, at.y, at.z);
}

}  // namespace howl
