// The snapshot baseline shared by fuzz_protocol and the seeds howl-fuzz-seeds writes for it, so
// seeded delta snapshots decode against the same frame the harness uses.
#pragma once

#include <cstdint>

#include "common/net/snapshot_codec.hpp"

namespace howl::fuzz {

constexpr uint8_t kOwnId = 1;  // the recipient's player id
constexpr int kTickRate = 60;  // ticks per second, for position prediction
constexpr uint32_t kBaselineTick = 100;

// Three players (one of them the recipient, moving) and four targets.
inline SnapshotFrame BaselineFrame() {
  SnapshotFrame f;
  f.tick = kBaselineTick;
  f.last_input = 90;
  f.round = 2;
  f.active_targets = 0x5;
  for (uint8_t id : {uint8_t{0}, kOwnId, uint8_t{4}}) {
    EntityState e;
    e.id = id;
    e.pos[0] = static_cast<int16_t>(256 * id);
    e.pos[2] = -512;
    e.vel[0] = id == kOwnId ? 1280 : 0;  // 5 m/s in 1/256 m/s steps
    e.yaw = static_cast<uint16_t>(4096 * id);
    e.flags = kSnapGrounded;
    e.score = id;
    f.entities.push_back(e);
  }
  for (int i = 0; i < 4; ++i) {
    TargetSnap t;
    t.pos[0] = static_cast<int16_t>(300 * i);
    t.pos[1] = 384;
    f.targets.push_back(t);
  }
  return f;
}

}  // namespace howl::fuzz
