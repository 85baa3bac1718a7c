// The client's estimate of the server's clock, from when snapshots arrive: a smoothed offset
// between the server's time (a snapshot's tick) and the caller's clock. Small steps absorb
// jitter; a jump larger than kSnap_s (a stall, or the server's clock moving on) resyncs at once.
#pragma once

#include <cmath>
#include <cstdint>

namespace howl {

class ClockSync {
 public:
  // A snapshot of server tick `tick` arrived at `now_s` (seconds, the caller's clock).
  void OnSnapshot(uint32_t tick, int tick_rate, double now_s) {
    const double sample = static_cast<double>(tick) / tick_rate - now_s;
    if (!synced_ || std::fabs(sample - offset_s_) > kSnap_s) {
      offset_s_ = sample;
      synced_ = true;
    } else {
      offset_s_ += (sample - offset_s_) * kSmoothing;
    }
  }
  // The server's tick (fractional) at `now_s`, as last seen: behind the true present by the
  // snapshots' one-way delay.
  double ServerTick(double now_s, int tick_rate) const { return (now_s + offset_s_) * tick_rate; }

 private:
  static constexpr double kSmoothing = 0.05;
  static constexpr double kSnap_s = 0.25;
  bool synced_ = false;
  double offset_s_ = 0.0;  // server time - caller time, seconds
};

}  // namespace howl
