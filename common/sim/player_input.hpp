// The one conversion from a wire input to a movement input, shared by the server and by client
// prediction so both simulate exactly the same numbers.
#pragma once

#include "common/net/protocol.hpp"
#include "common/sim/movement.hpp"

namespace howl {

inline MoveInput ToMoveInput(const InputCmd& cmd) {
  MoveInput in;
  in.forward = DequantizeAxis(cmd.forward);
  in.right = DequantizeAxis(cmd.right);
  in.yaw = DequantizeYaw(cmd.yaw);
  return in;
}

}  // namespace howl
