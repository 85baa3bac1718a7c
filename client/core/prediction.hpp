// Client-side prediction of the local player: each input is simulated at once with the shared
// movement step and kept until the server acknowledges it; a snapshot's state for the last
// acknowledged input restarts the prediction, which replays the rest. The server's state lies on
// the snapshot grid and the inputs are quantized before prediction, so replay is exact.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "common/net/protocol.hpp"
#include "common/sim/movement.hpp"

namespace howl {

class CollisionWorld;

struct PredictionStats {
  uint64_t reconciliations = 0;
  double error_sum_m = 0.0;  // predicted vs server position, metres, summed
  double error_max_m = 0.0;
};

class Prediction {
 public:
  Prediction(const CollisionWorld* world, const MoveParams& params)
      : world_(world), params_(params) {}

  void SetTickRate(int tick_rate) { params_.tick_dt = 1.0f / static_cast<float>(tick_rate); }
  const MoveParams& Params() const { return params_; }

  // Simulates `cmd` from the predicted state (once a snapshot gave a starting state) and keeps it
  // until acknowledged.
  void Predict(const InputCmd& cmd);
  // The server's state after input `last_input`: measures the prediction's error for that input,
  // drops what is acknowledged and replays the rest from `server_state`.
  void Reconcile(const MoveState& server_state, uint32_t last_input);

  const MoveState& State() const { return state_; }
  // The predicted state before the newest input: the player one tick before State(), for
  // drawing between the two. State() itself until an input was simulated after the start.
  const MoveState& Previous() const { return previous_; }
  bool HasStart() const { return has_start_; }
  // The newest `count` inputs, oldest first, for an input packet.
  void Recent(size_t count, std::vector<InputCmd>* out) const;
  const InputCmd* Newest() const { return pending_.empty() ? nullptr : &pending_.back().cmd; }
  const PredictionStats& Stats() const { return stats_; }

  struct Pending {
    InputCmd cmd;
    MoveState after;         // predicted state after simulating cmd
    bool predicted = false;  // false if sent before the first snapshot gave a starting state
  };
  // The inputs the server has not acknowledged yet, ascending sequence.
  const std::deque<Pending>& Unacknowledged() const { return pending_; }

 private:
  const CollisionWorld* world_;
  MoveParams params_;
  std::deque<Pending> pending_;  // unacknowledged inputs, ascending sequence
  MoveState state_;
  MoveState previous_;
  bool has_start_ = false;
  PredictionStats stats_;
};

}  // namespace howl
