// Hit agreement, a measure of lag compensation: when asked for, a client runs the server's
// hit-scan on each shot it fires against what it shows, and counts how many of the hits the
// server resolved as the same hit.
#pragma once

#include <cstdint>
#include <deque>

#include <glm/vec3.hpp>

#include "client/core/world_view.hpp"
#include "common/net/protocol.hpp"
#include "common/sim/gun_pose.hpp"
#include "common/sim/movement.hpp"

namespace howl {

class CollisionWorld;
struct Level;

class HitAgreement {
 public:
  // The shot of `cmd`, fired from `gun` (world), against the players and targets in `view`;
  // `level` gives the targets' radii.
  void OnFire(const CollisionWorld& world, const MoveParams& params, const Level* level,
              const WorldView& view, const GunPose& gun, const InputCmd& cmd);
  // The server's verdict on one of our shots.
  void OnServerShot(const ShotEvent& shot);

  uint64_t ViewHits() const { return view_hits_; }
  uint64_t Confirmed() const { return confirmed_; }

 private:
  struct ViewShot {
    uint32_t sequence = 0;
    HitKind hit = HitKind::kNothing;
    uint8_t index = 0;
  };
  std::deque<ViewShot> shots_;  // the newest hits on our own view, by input sequence
  uint64_t view_hits_ = 0;
  uint64_t confirmed_ = 0;
};

}  // namespace howl
