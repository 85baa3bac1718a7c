#include "client/app/frame_stats.hpp"

#include <cstdio>

namespace howl {

namespace {

// The first frames pay for shader compilation; they stay out of the averages.
constexpr int kWarmupFrames = 5;

}  // namespace

void FrameStats::AddDrawn(int frame_index, const FrameTimes& times, float present_ms,
                          double server_cpu_ms) {
  if (frame_index >= kWarmupFrames) {
    server_cpu_ms_ += server_cpu_ms - last_server_cpu_ms_;
    net_ms_ += times.net_ms;
    simulation_ms_ += times.simulation_ms;
    animation_ms_ += times.animation_ms;
    render_ms_ += times.render_ms;
    present_ms_ += present_ms;
    frame_ms_ += times.frame_ms;
    frames_ += 1;
  }
  last_server_cpu_ms_ = server_cpu_ms;
}

void FrameStats::Print(size_t players) const {
  if (frames_ <= 0) return;
  const double n = frames_;
  std::printf(
      "howl stats: %d frames, %zu players, CPU ms/frame: net %.3f  simulation %.3f  "
      "animation %.3f  render %.3f  (present/swap %.3f, whole frame %.3f; local match "
      "server ticks %.3f, part of simulation)\n",
      frames_, players, net_ms_ / n, simulation_ms_ / n, animation_ms_ / n, render_ms_ / n,
      present_ms_ / n, frame_ms_ / n, server_cpu_ms_ / n);
}

}  // namespace howl
