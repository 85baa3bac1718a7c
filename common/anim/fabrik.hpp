// FABRIK (Forward And Backward Reaching Inverse Kinematics, Aristidou & Lasenby 2011) as a job:
// the caller owns every buffer and the solve never allocates. Positions are in whatever space the
// caller chooses (the animator uses character space); lengths, tolerance and pole are in that
// space.
#pragma once

#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

namespace howl {

struct FabrikJob {
  // Hard cap on `max_iterations`, so a bad profile cannot stall a frame.
  static constexpr int kIterationCap = 1000;

  // In: the chain's current joint positions, root first; out: the solved positions. Any space
  // (the animator passes character space), at least two joints. The root never moves.
  std::span<glm::vec3> positions;
  // Bone lengths, lengths[i] = rest distance between joints i and i+1, in the positions' space
  // and unit; positions.size() - 1 entries, each finite and >= 0. Precompute them once per rig.
  std::span<const float> lengths;
  // End-effector goal, in the positions' space.
  glm::vec3 target{0.0f};
  // Optional pole, in the positions' space: the chain is laid into the plane through the root,
  // the target and the pole, its inner joints on the pole's side (or the opposite side where
  // `bend_signs` says -1, e.g. a digitigrade hock).
  bool use_pole = false;
  glm::vec3 pole{0.0f};
  // Optional, positions.size() - 2 entries (one per inner joint), each +1 or -1; empty means +1
  // for every inner joint.
  std::span<const int8_t> bend_signs;
  // Stop once the end effector is within this distance of the target, in the positions' unit.
  float tolerance = 1e-3f;
  // Forward+backward passes at most; 1..kIterationCap.
  int max_iterations = 10;

  // Out: passes run (0 when the chain already ended within tolerance, 1 when out of reach).
  int iterations = 0;
  // Out: distance from the end effector to the target after the solve, positions' unit.
  float error = 0.0f;
  // Out: false when the target was beyond the chain's reach (the chain then points at it).
  bool reachable = false;

  // False when: fewer than two positions; lengths.size() != positions.size() - 1; a length is
  // negative or not finite; a position, the target or (with use_pole) the pole is not finite;
  // tolerance is negative or not finite; max_iterations is outside 1..kIterationCap; bend_signs
  // is neither empty nor positions.size() - 2 entries of +1/-1.
  bool Validate() const;

  // Solves in place. Returns false (positions untouched) when Validate() fails.
  bool Run();
};

}  // namespace howl
