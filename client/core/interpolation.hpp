// Remote players and targets as the client shows them: the snapshots bracketing the view time
// (the estimated server time minus the interpolation delay), interpolated; a short
// extrapolation past the newest one; underruns counted.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>

#include "client/core/world_view.hpp"
#include "common/net/snapshot_codec.hpp"

namespace howl {

struct Level;

struct InterpolationInput {
  const std::deque<SnapshotFrame>* frames = nullptr;  // ascending tick, not empty
  double render_tick = 0.0;                           // server tick (fractional) to show
  int tick_rate = 60;
  int snapshot_rate = 30;
  uint8_t own_id = 0;                // the local player, left out
  double max_extrapolation_s = 0.1;  // past the newest snapshot, then players stop
  const Level* level = nullptr;      // rail targets are placed from it when given
  const std::map<uint8_t, std::string>* names = nullptr;
  uint32_t active_targets = 0;  // from the newest snapshot
};

class Interpolator {
 public:
  // Appends the remote players and the targets at `in.render_tick` to `view`.
  void Sample(const InterpolationInput& in, WorldView* view);
  // Episodes of running past the newest snapshot while a remote player moved in it.
  uint64_t Underruns() const { return underruns_; }

 private:
  bool in_underrun_ = false;
  uint64_t underruns_ = 0;
};

}  // namespace howl
