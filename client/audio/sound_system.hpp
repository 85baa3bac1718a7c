// The client's sound each frame: the output device, the sounds loaded from their folder, the
// cues of GameSounds played there, the listener at the camera and the master volume. Without
// an output device it says so once and plays nothing (with --audio-log it still prints what it
// would play). World space, metres.
#pragma once

#include <array>
#include <chrono>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "client/audio/audio_device.hpp"
#include "client/audio/game_sounds.hpp"
#include "client/audio/sound_id.hpp"

namespace howl {

struct SoundSystemOptions {
  std::string sound_dir;  // <name>.wav for each sound of sound_id.hpp
  // Print each sound as it starts (stdout): "howl: audio: T s NAME D s gain G at X Y Z", T the
  // output clock (seconds since the device opened), D its length in seconds. Without an output
  // device the same lines are printed, T then the seconds since Start() on the steady clock,
  // and D read from the sound's file.
  bool log = false;
};

class SoundSystem {
 public:
  // Opens the default output and loads the sounds; prints one line when there is no output
  // and a warning (stderr) per sound file that is missing or bad.
  void Start(const SoundSystemOptions& options);

  // The listener's pose: world position and unit forward and up vectors.
  struct Listener {
    glm::vec3 position{0.0f};
    glm::vec3 forward{0.0f, 0.0f, -1.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
  };
  // Collects this frame's cues from `view` and the players' feet and, when `play`, starts them
  // (a frame that is not played still remembers the footfall counts, so they do not all sound
  // at the next frame). `volume` is the master gain, 0..1 (0 when muted).
  void Update(const GameView& view, std::span<const PlayerFeet> feet, const Listener& listener,
              float volume, bool play);

  // Waits up to `max_s` seconds for the sounds playing to end (the check mode's recordings hold
  // its last frames' sounds).
  void Drain(double max_s) { device_.Drain(max_s); }
  bool Active() const { return device_.IsOpen(); }

 private:
  // One --audio-log line: the sound starts at `clock_s` and lasts `length_s` seconds.
  static void Log(double clock_s, const SoundCue& cue, float length_s, const glm::vec3& listener);

  SoundSystemOptions options_;
  AudioDevice device_;
  // Without a device, for the log: when Start() ran, and each sound's length (seconds; 0 for a
  // file that is missing or bad).
  std::chrono::steady_clock::time_point silent_start_;
  std::array<float, kSoundCount> silent_length_s_{};
  GameSounds sounds_;
  std::vector<SoundCue> cues_;
};

}  // namespace howl
