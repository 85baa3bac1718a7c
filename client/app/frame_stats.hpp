// The --stats figures: CPU milliseconds per frame by phase (net, simulation with the local
// match's server ticks also given alone, animation, render, present), averaged over the drawn
// frames after the first few, printed at exit.
#pragma once

#include <cstddef>

#include "client/app/hud.hpp"

namespace howl {

class FrameStats {
 public:
  // `server_cpu_ms`: the game's embedded server CPU milliseconds so far (0 without one).
  explicit FrameStats(double server_cpu_ms) : last_server_cpu_ms_(server_cpu_ms) {}

  // A drawn frame: `frame_index` counts every frame of the loop from 0, `present_ms` is the
  // buffer swap, `server_cpu_ms` the embedded server's total so far.
  void AddDrawn(int frame_index, const FrameTimes& times, float present_ms, double server_cpu_ms);
  // A frame that only advanced the game: its server ticks are left out.
  void AddUndrawn(double server_cpu_ms) { last_server_cpu_ms_ = server_cpu_ms; }

  // One "howl stats:" line on stdout; nothing when no frame counted.
  void Print(size_t players) const;

 private:
  double net_ms_ = 0, simulation_ms_ = 0, animation_ms_ = 0, render_ms_ = 0, present_ms_ = 0;
  double server_cpu_ms_ = 0;  // the local match's server ticks, part of simulation
  double frame_ms_ = 0;
  int frames_ = 0;
  double last_server_cpu_ms_ = 0;
};

}  // namespace howl
