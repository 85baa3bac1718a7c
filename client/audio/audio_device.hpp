// The OpenAL output: one device and context, a buffer per sound, a pool of sources, and the
// listener. Positions are world metres; the listener's orientation vectors are world unit
// vectors. OpenAL has one current context per process, so one AudioDevice is open at a time.
#pragma once

#include <memory>
#include <span>
#include <string>

#include <glm/vec3.hpp>

#include "client/audio/game_sounds.hpp"
#include "client/audio/sound_id.hpp"
#include "client/audio/wav_file.hpp"

namespace howl {

// Sources mixed at once; a cue that finds every one busy is dropped.
inline constexpr int kAudioSources = 32;

class AudioDevice {
 public:
  AudioDevice();
  ~AudioDevice();
  AudioDevice(const AudioDevice&) = delete;
  AudioDevice& operator=(const AudioDevice&) = delete;

  // Opens the system's default output. False with *reason ("no output device", ...) when there
  // is none or it cannot start: then every other call does nothing and the game is silent.
  bool Open(std::string* reason);
  // A loopback device (tests): nothing plays until Render mixes it, stereo at `rate` Hz.
  bool OpenLoopback(int rate, std::string* error);
  bool IsOpen() const;
  // The device's name, as OpenAL gives it; empty while closed.
  std::string Name() const;

  // Uploads `wav` as sound `id`, replacing what was there; false with *error on failure.
  bool SetSound(SoundId id, const WavSound& wav, std::string* error);
  bool HasSound(SoundId id) const;
  float DurationS(SoundId id) const;  // seconds at pitch 1; 0 when not loaded

  // Starts `cue` on a free source: false when closed, the sound is not loaded, or every source
  // is busy.
  bool Play(const SoundCue& cue);
  void SetListener(const glm::vec3& position, const glm::vec3& forward, const glm::vec3& up);
  // The master gain, 0 (muted) to 1.
  void SetVolume(float gain);
  // Seconds of output the device has mixed since it opened: where a sound started now begins
  // in the output (with the wave-file backend, in the file). 0 while closed.
  double ClockS() const;
  int PlayingCount() const;
  // Waits until no source plays, at most `max_s` seconds.
  void Drain(double max_s);
  // Loopback only: mixes the next frames into `stereo` (interleaved left, right; floats, full
  // scale 1). False when the device is not a loopback one.
  bool Render(std::span<float> stereo);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace howl
