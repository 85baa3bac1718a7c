// What a client shows this frame: the local player from prediction, remote players and targets
// interpolated from snapshots. Plain data for the bots' brains and the graphical client.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "common/net/protocol.hpp"

namespace howl {

// A player as the client shows it this frame.
struct PlayerView {
  uint8_t id = 0;
  std::string name;
  glm::vec3 position{0.0f};  // feet, world metres
  glm::vec3 velocity{0.0f};  // m/s
  float yaw = 0.0f;          // radians
  glm::vec3 aim_point{0.0f};
  bool grounded = true;
  bool spawn_parity = false;  // kSnapSpawnParity: a flip is a new placement, never motion
  bool is_local = false;
  uint16_t score = 0;
  uint16_t round_score = 0;
};

struct TargetView {
  glm::vec3 position{0.0f};  // centre, world metres
  bool active = false;
};

struct WorldView {
  std::vector<PlayerView> players;  // the local player first
  std::vector<TargetView> targets;
  uint16_t round = 0;
  RoundPhase phase = RoundPhase::kPlaying;
  double phase_time_left_s = 0.0;
  double render_tick = 0.0;  // server tick (fractional) the remote view shows
  // Where the local player is shown between its second newest predicted tick (0) and its newest
  // (1); 1 when it is shown at its newest (a teleport, no frame timing given).
  double own_fraction = 1.0;
};

}  // namespace howl
