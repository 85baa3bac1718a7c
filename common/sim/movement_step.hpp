// One player tick shared by the server and client prediction: the wire input converted to a
// movement input, the shared movement step, then the state snapped to the snapshot grid. Because
// the authoritative state always lies on that grid, the snapshot carries it exactly and a
// client replaying its unacknowledged inputs reproduces the server bit for bit.
#pragma once

#include "common/net/protocol.hpp"
#include "common/net/snapshot_codec.hpp"
#include "common/sim/movement.hpp"

namespace howl {

inline MoveInput ToMoveInput(const InputCmd& cmd) {
  MoveInput in;
  in.forward = DequantizeAxis(cmd.forward);
  in.right = DequantizeAxis(cmd.right);
  in.yaw = DequantizeYaw(cmd.yaw);
  return in;
}

// Rounds position and velocity to 1/256 m (m/s) and the ground normal to 1/32767.
inline void SnapMoveState(MoveState* s) {
  for (int i = 0; i < 3; ++i) {
    s->position[i] = DequantizeCoord(QuantizeCoord(s->position[i]));
    s->velocity[i] = DequantizeCoord(QuantizeCoord(s->velocity[i]));
    s->ground_normal[i] = DequantizeNormal(QuantizeNormal(s->ground_normal[i]));
  }
}

inline void StepPlayer(const CollisionWorld& world, const MoveParams& params, const InputCmd& cmd,
                       MoveState* state) {
  SimulateMove(world, params, ToMoveInput(cmd), state);
  SnapMoveState(state);
}

}  // namespace howl
