// Lag compensation: about a second of player feet positions, one entry per snapshot tick, so a
// shot can be resolved against the players as the shooter saw them. Clients interpolate between
// the snapshots they received, so the server interpolates between the same states.
#pragma once

#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "common/sim/hitscan.hpp"

namespace howl {

class LagCompensation {
 public:
  // Keeps `entries` + 1 entries: enough snapshot ticks to cover the rewind cap.
  void Reset(size_t entries) {
    capacity_ = entries + 1;
    history_.clear();
  }
  // Feet positions (world metres) of every playing player after tick `tick` (a snapshot tick).
  void Record(uint64_t tick, std::vector<std::pair<uint8_t, glm::vec3>> feet);
  // Players other than `shooter` at server tick `tick` (fractional), interpolated between the
  // entries that bracket it; `present` gives everyone's current feet, used when the history does
  // not reach `tick`. A player missing from the earlier entry is taken from the later one.
  void Rewind(double tick, uint64_t now_tick, uint8_t shooter,
              const std::vector<std::pair<uint8_t, glm::vec3>>& present,
              std::vector<ShotPlayer>* out) const;

 private:
  struct Entry {
    uint64_t tick = 0;
    std::vector<std::pair<uint8_t, glm::vec3>> feet;  // id, feet after that tick
  };
  std::deque<Entry> history_;  // oldest first
  size_t capacity_ = 61;
};

}  // namespace howl
