// What the game sounds like: turns a frame's GameView events and the characters' footfalls into
// sound cues, with no audio device involved (so the choice is testable on its own). World
// space, metres.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "client/app/game_view.hpp"
#include "client/audio/sound_id.hpp"
#include "common/anim/gait.hpp"

namespace howl {

struct SoundCue {
  SoundId id = SoundId::kShot;
  glm::vec3 position{0.0f};  // world metres; ignored when `at_listener`
  bool at_listener = false;  // plays as is, not positioned (jingles)
  float gain = 1.0f;         // before distance and the master volume, 0..1
  float pitch = 1.0f;        // playback speed factor
};

// One animated player's feet this frame (the gait's state, one per leg).
struct PlayerFeet {
  uint32_t id = 0;
  std::span<const FootState> feet;
};

// Footfalls farther than this from the listener are not played (metres), and at most this many
// start in one frame, the nearest first (a crowd would drown everything else).
inline constexpr float kFootstepRange_m = 30.0f;
inline constexpr int kMaxFootstepsPerFrame = 4;

class GameSounds {
 public:
  // Appends this frame's cues to *out: a shot at its gun, the hit sound where a shot stopped on
  // a target, the chime at an activated target, the round jingles, and a footstep where each
  // foot landed since the last call. A player seen for the first time (or whose gait was reset,
  // its count going down) only has its counts remembered. Players missing from `feet` are
  // forgotten.
  void Collect(const GameView& view, std::span<const PlayerFeet> feet, const glm::vec3& listener,
               std::vector<SoundCue>* out);

 private:
  std::map<uint32_t, std::vector<uint32_t>> landings_;  // per player, per leg
};

}  // namespace howl
