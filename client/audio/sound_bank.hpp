// Loading the game's sounds (sound_id.hpp) from a folder of WAV files into an AudioDevice.
#pragma once

#include <string>
#include <vector>

namespace howl {

class AudioDevice;

// Loads <dir>/<name>.wav for every sound into `device`. A file that is missing or bad is
// skipped with a warning naming it and the problem (that sound stays silent); the rest load.
// Returns how many loaded. Nothing is read while the device is closed.
int LoadSoundBank(const std::string& dir, AudioDevice* device, std::vector<std::string>* warnings);

}  // namespace howl
