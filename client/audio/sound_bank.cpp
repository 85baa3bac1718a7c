#include "client/audio/sound_bank.hpp"

#include "client/audio/audio_device.hpp"
#include "client/audio/sound_id.hpp"
#include "client/audio/wav_file.hpp"

namespace howl {

int LoadSoundBank(const std::string& dir, AudioDevice* device, std::vector<std::string>* warnings) {
  if (!device->IsOpen()) return 0;
  int loaded = 0;
  for (size_t k = 0; k < kSoundCount; ++k) {
    const std::string path = dir + "/" + kSounds[k].name + ".wav";
    WavSound wav;
    std::string error;
    if (!LoadWav(path, &wav, &error)) {
      warnings->push_back(error + " (that sound is silent)");
      continue;
    }
    if (!device->SetSound(static_cast<SoundId>(k), wav, &error)) {
      warnings->push_back(path + ": " + error + " (that sound is silent)");
      continue;
    }
    ++loaded;
  }
  return loaded;
}

}  // namespace howl
