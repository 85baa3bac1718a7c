// The game's sounds: what each is called (its file under the sound folder is <name>.wav) and how
// far it carries.
#pragma once

#include <array>
#include <cstddef>

namespace howl {

enum class SoundId : int { kShot, kHit, kActivate, kRoundStart, kRoundEnd, kFootstep };
inline constexpr size_t kSoundCount = 6;

struct SoundInfo {
  const char* name;
  // Metres from the listener within which the sound plays at its full gain; beyond, the gain
  // falls as reference / distance (OpenAL's clamped inverse distance model).
  float reference_m;
};

inline constexpr std::array<SoundInfo, kSoundCount> kSounds = {{
    {"shot", 10.0f},
    {"hit", 6.0f},
    {"activate", 10.0f},
    {"round_start", 1.0f},
    {"round_end", 1.0f},
    {"footstep", 3.0f},
}};

inline const SoundInfo& Info(SoundId id) {
  return kSounds[static_cast<size_t>(id)];
}

}  // namespace howl
