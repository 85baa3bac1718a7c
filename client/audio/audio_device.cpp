#include "client/audio/audio_device.hpp"

#include <AL/al.h>
#include <AL/alc.h>
#include <AL/alext.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>

#include <algorithm>
#include <array>
#include <chrono>
#include <thread>
#include <vector>

namespace howl {

namespace {

// Beyond this distance (metres) a sound keeps the gain it has there.
constexpr float kMaxDistance_m = 60.0f;

using Clock = std::chrono::steady_clock;

}  // namespace

struct AudioDevice::Impl {
  ALCdevice* device = nullptr;
  ALCcontext* context = nullptr;
  bool loopback = false;
  LPALCGETINTEGER64VSOFT get_integer64 = nullptr;   // ALC_SOFT_device_clock, when present
  LPALCRENDERSAMPLESSOFT render_samples = nullptr;  // ALC_SOFT_loopback
  Clock::time_point opened = Clock::now();          // the clock without the extension
  std::array<ALuint, kSoundCount> buffers{};
  std::array<float, kSoundCount> durations{};  // seconds
  std::vector<ALuint> sources;

  // Makes the context current and the sources; false (everything released) on failure.
  bool Start(const ALCint* attributes, std::string* error) {
    context = alcCreateContext(device, attributes);
    if (context == nullptr || alcMakeContextCurrent(context) == ALC_FALSE) {
      *error = "cannot start the output";
      Close();
      return false;
    }
    if (alcIsExtensionPresent(device, "ALC_SOFT_device_clock")) {
      get_integer64 = reinterpret_cast<LPALCGETINTEGER64VSOFT>(
          alcGetProcAddress(device, "alcGetInteger64vSOFT"));
    }
    alDistanceModel(AL_INVERSE_DISTANCE_CLAMPED);
    alGetError();
    sources.resize(kAudioSources);
    alGenSources(kAudioSources, sources.data());
    if (alGetError() != AL_NO_ERROR) {
      sources.clear();
      *error = "cannot create " + std::to_string(kAudioSources) + " sources";
      Close();
      return false;
    }
    opened = Clock::now();
    return true;
  }

  void Close() {
    if (context != nullptr) {
      if (!sources.empty()) {
        alSourceStopv(static_cast<ALsizei>(sources.size()), sources.data());
        alDeleteSources(static_cast<ALsizei>(sources.size()), sources.data());
      }
      for (ALuint& b : buffers) {
        if (b != 0) alDeleteBuffers(1, &b);
        b = 0;
      }
      alcMakeContextCurrent(nullptr);
      alcDestroyContext(context);
    }
    if (device != nullptr) alcCloseDevice(device);
    sources.clear();
    durations = {};
    context = nullptr;
    device = nullptr;
    loopback = false;
  }
};

AudioDevice::AudioDevice() : impl_(std::make_unique<Impl>()) {}

AudioDevice::~AudioDevice() {
  impl_->Close();
}

namespace {

// Standard error sent to /dev/null while it lives. Opening the default output is the one place
// the sound libraries print on their own: alsa-lib writes several "ALSA lib ..." lines when a
// machine has no sound card. howl says what came of it in one line of its own.
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = dup(STDERR_FILENO);
    const int null = open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) dup2(null, STDERR_FILENO);
    if (null >= 0) close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      dup2(saved_, STDERR_FILENO);
      close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

}  // namespace

bool AudioDevice::Open(std::string* reason) {
  impl_->Close();
  {
    const QuietStderr quiet;
    impl_->device = alcOpenDevice(nullptr);
  }
  if (impl_->device == nullptr) {
    *reason = "no output device";
    return false;
  }
  return impl_->Start(nullptr, reason);
}

bool AudioDevice::OpenLoopback(int rate, std::string* error) {
  impl_->Close();
  if (!alcIsExtensionPresent(nullptr, "ALC_SOFT_loopback")) {
    *error = "OpenAL has no loopback devices (ALC_SOFT_loopback)";
    return false;
  }
  auto open = reinterpret_cast<LPALCLOOPBACKOPENDEVICESOFT>(
      alcGetProcAddress(nullptr, "alcLoopbackOpenDeviceSOFT"));
  impl_->render_samples =
      reinterpret_cast<LPALCRENDERSAMPLESSOFT>(alcGetProcAddress(nullptr, "alcRenderSamplesSOFT"));
  impl_->device = open != nullptr ? open(nullptr) : nullptr;
  if (impl_->device == nullptr || impl_->render_samples == nullptr) {
    *error = "cannot open a loopback device";
    impl_->Close();
    return false;
  }
  const ALCint attributes[] = {ALC_FORMAT_CHANNELS_SOFT,
                               ALC_STEREO_SOFT,
                               ALC_FORMAT_TYPE_SOFT,
                               ALC_FLOAT_SOFT,
                               ALC_FREQUENCY,
                               rate,
                               0};
  if (!impl_->Start(attributes, error)) return false;
  impl_->loopback = true;
  return true;
}

bool AudioDevice::IsOpen() const {
  return impl_->context != nullptr;
}

std::string AudioDevice::Name() const {
  if (!IsOpen()) return {};
  const ALCchar* name = alcGetString(impl_->device, ALC_DEVICE_SPECIFIER);
  return name != nullptr ? name : "";
}

bool AudioDevice::SetSound(SoundId id, const WavSound& wav, std::string* error) {
  if (!IsOpen()) {
    *error = "no output device";
    return false;
  }
  const size_t k = static_cast<size_t>(id);
  alGetError();
  ALuint buffer = 0;
  alGenBuffers(1, &buffer);
  alBufferData(buffer, AL_FORMAT_MONO16, wav.samples.data(),
               static_cast<ALsizei>(wav.samples.size() * sizeof(int16_t)), wav.sample_rate);
  if (alGetError() != AL_NO_ERROR) {
    if (buffer != 0) alDeleteBuffers(1, &buffer);
    *error = std::string(Info(id).name) + ": OpenAL refused the samples";
    return false;
  }
  if (impl_->buffers[k] != 0) {
    // Sources still playing the old buffer would keep it alive; they stop first.
    for (ALuint s : impl_->sources) {
      ALint b = 0;
      alGetSourcei(s, AL_BUFFER, &b);
      if (static_cast<ALuint>(b) == impl_->buffers[k]) {
        alSourceStop(s);
        alSourcei(s, AL_BUFFER, 0);
      }
    }
    alDeleteBuffers(1, &impl_->buffers[k]);
  }
  impl_->buffers[k] = buffer;
  impl_->durations[k] = wav.DurationS();
  return true;
}

bool AudioDevice::HasSound(SoundId id) const {
  return impl_->buffers[static_cast<size_t>(id)] != 0;
}

float AudioDevice::DurationS(SoundId id) const {
  return impl_->durations[static_cast<size_t>(id)];
}

bool AudioDevice::Play(const SoundCue& cue) {
  if (!IsOpen() || !HasSound(cue.id)) return false;
  for (ALuint s : impl_->sources) {
    ALint state = AL_STOPPED;
    alGetSourcei(s, AL_SOURCE_STATE, &state);
    if (state == AL_PLAYING) continue;
    alGetError();
    alSourcei(s, AL_BUFFER, static_cast<ALint>(impl_->buffers[static_cast<size_t>(cue.id)]));
    alSourcef(s, AL_GAIN, std::clamp(cue.gain, 0.0f, 1.0f));
    alSourcef(s, AL_PITCH, std::clamp(cue.pitch, 0.5f, 2.0f));
    if (cue.at_listener) {
      alSourcei(s, AL_SOURCE_RELATIVE, AL_TRUE);
      alSource3f(s, AL_POSITION, 0.0f, 0.0f, 0.0f);
      alSourcef(s, AL_ROLLOFF_FACTOR, 0.0f);
    } else {
      alSourcei(s, AL_SOURCE_RELATIVE, AL_FALSE);
      alSource3f(s, AL_POSITION, cue.position.x, cue.position.y, cue.position.z);
      alSourcef(s, AL_REFERENCE_DISTANCE, Info(cue.id).reference_m);
      alSourcef(s, AL_MAX_DISTANCE, kMaxDistance_m);
      alSourcef(s, AL_ROLLOFF_FACTOR, 1.0f);
    }
    alSourcePlay(s);
    return alGetError() == AL_NO_ERROR;
  }
  return false;
}

void AudioDevice::SetListener(const glm::vec3& position, const glm::vec3& forward,
                              const glm::vec3& up) {
  if (!IsOpen()) return;
  alListener3f(AL_POSITION, position.x, position.y, position.z);
  const ALfloat orientation[] = {forward.x, forward.y, forward.z, up.x, up.y, up.z};
  alListenerfv(AL_ORIENTATION, orientation);
}

void AudioDevice::SetVolume(float gain) {
  if (IsOpen()) alListenerf(AL_GAIN, std::clamp(gain, 0.0f, 1.0f));
}

double AudioDevice::ClockS() const {
  if (!IsOpen()) return 0.0;
  if (impl_->get_integer64 != nullptr) {
    ALCint64SOFT ns = 0;
    impl_->get_integer64(impl_->device, ALC_DEVICE_CLOCK_SOFT, 1, &ns);
    return static_cast<double>(ns) * 1e-9;
  }
  return std::chrono::duration<double>(Clock::now() - impl_->opened).count();
}

int AudioDevice::PlayingCount() const {
  int playing = 0;
  for (ALuint s : impl_->sources) {
    ALint state = AL_STOPPED;
    alGetSourcei(s, AL_SOURCE_STATE, &state);
    if (state == AL_PLAYING) ++playing;
  }
  return playing;
}

void AudioDevice::Drain(double max_s) {
  if (!IsOpen() || impl_->loopback) return;
  const Clock::time_point end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                   std::chrono::duration<double>(max_s));
  while (PlayingCount() > 0 && Clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

bool AudioDevice::Render(std::span<float> stereo) {
  if (!IsOpen() || !impl_->loopback) return false;
  impl_->render_samples(impl_->device, stereo.data(), static_cast<ALCsizei>(stereo.size() / 2));
  return true;
}

}  // namespace howl
