// Fixed ticks from the caller's clock: the one client tick loop. The graphical client's player,
// the embedded bots, howl-bot and the local match's server all advance through it, at the tick
// rate the server's Welcome gave.
#pragma once

#include <cmath>

namespace howl {

class TickClock {
 public:
  // Ticks due by `now_s` (seconds) at `rate` per second. The first call, or a change of rate,
  // starts the clock with one tick due. After a stall of more than `max_backlog` ticks the
  // backlog is dropped: a client that falls behind stays behind rather than flooding the server.
  int Advance(double now_s, int rate, int max_backlog = 8) {
    if (rate <= 0) return 0;
    if (rate != rate_) {
      rate_ = rate;
      ticks_ = 0;
      start_s_ = now_s;
    }
    // Tick k is due at start + k / rate; computed from the start, not summed, so no drift.
    const double due = std::floor((now_s - start_s_) * rate_ + 1e-6) + 1.0;
    int count = static_cast<int>(due - static_cast<double>(ticks_));
    if (count > max_backlog) {
      ticks_ = static_cast<long long>(due) - 1;
      count = 1;
    }
    if (count < 0) count = 0;
    ticks_ += count;
    return count;
  }
  // Time of the newest tick handed out, seconds on the caller's clock.
  double LastTickTime() const {
    return rate_ > 0 ? start_s_ + static_cast<double>(ticks_ - 1) / rate_ : 0.0;
  }
  // How far `now_s` lies past the newest tick handed out, in ticks, within [0, 1]: where a
  // frame falls between the newest tick and the next, for drawing between the last two.
  double SinceLastTick(double now_s) const {
    if (rate_ <= 0 || ticks_ == 0) return 1.0;
    const double since = (now_s - LastTickTime()) * rate_;
    return since < 0.0 ? 0.0 : (since > 1.0 ? 1.0 : since);
  }
  int Rate() const { return rate_; }

 private:
  int rate_ = 0;
  long long ticks_ = 0;  // handed out since start
  double start_s_ = 0.0;
};

}  // namespace howl
