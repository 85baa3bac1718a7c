// The network model shared by howl-netsim (between real sockets) and the in-memory transport
// (between an embedded server and its clients): each datagram crossing one direction of a link is
// lost, duplicated, delayed by latency and jitter, or held back behind its successors. No sockets
// and no clock: the fate of a datagram depends only on the seed and how many came before it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <random>

namespace howl {

// What one direction does to the datagrams crossing it.
struct Impairment {
  double latency_ms = 0.0;    // one-way base delay, milliseconds
  double jitter_ms = 0.0;     // each delay is latency +- uniform(jitter), milliseconds
  double loss_pct = 0.0;      // share of datagrams dropped, percent
  double loss_after_s = 0.0;  // loss starts this many seconds after the link is created
  double dup_pct = 0.0;       // share of datagrams sent twice, percent
  double reorder_pct = 0.0;   // share of datagrams held back behind their successors, percent
  size_t max_queue = 10000;   // datagrams in flight at most; beyond that they are dropped
};

// One datagram's fate: lost, or `copies` copies each arriving after its delay.
struct DatagramFate {
  bool lost = false;
  int copies = 1;                  // 1, or 2 when duplicated
  double delay_s[2] = {0.0, 0.0};  // per copy, seconds after it was sent
  bool reordered[2] = {false, false};
};

class LinkModel {
 public:
  LinkModel(const Impairment& impairment, uint32_t seed) : impairment_(impairment), rng_(seed) {}

  // `loss_active` is false while the caller's clock is before loss_after_s.
  DatagramFate Decide(bool loss_active) {
    DatagramFate fate;
    // Every roll is drawn for every datagram, so one setting never shifts another's sequence.
    const bool lost = Roll() < impairment_.loss_pct && loss_active;
    const bool dup = Roll() < impairment_.dup_pct;
    if (lost) {
      fate.lost = true;
      fate.copies = 0;
      return fate;
    }
    fate.copies = dup ? 2 : 1;
    for (int i = 0; i < fate.copies; ++i) {
      double delay_ms = impairment_.latency_ms;
      if (impairment_.jitter_ms > 0.0) {
        delay_ms += std::uniform_real_distribution<double>(-impairment_.jitter_ms,
                                                           impairment_.jitter_ms)(rng_);
      }
      delay_ms = std::max(delay_ms, 0.0);
      if (Roll() < impairment_.reorder_pct) {
        // 10-40 ms is longer than the gap between a game's packets; with more jitter than that,
        // hold back by the jitter instead so the extra delay is not lost in the jitter's noise.
        const double extra_ms = std::uniform_real_distribution<double>(10.0, 40.0)(rng_);
        delay_ms += std::max(extra_ms, impairment_.jitter_ms);
        fate.reordered[i] = true;
      }
      fate.delay_s[i] = delay_ms / 1000.0;
    }
    return fate;
  }

  const Impairment& impairment() const { return impairment_; }

 private:
  // Uniform in [0, 100), compared against a percent.
  double Roll() { return std::uniform_real_distribution<double>(0.0, 100.0)(rng_); }

  Impairment impairment_;
  std::mt19937 rng_;
};

}  // namespace howl
