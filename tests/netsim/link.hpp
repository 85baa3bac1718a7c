// One direction of a simulated network link: the shared LinkModel decides each datagram's fate
// (lost, duplicated, held back) and this keeps the copies in a delay line until they are due. No
// sockets and no clock: the caller passes the time in, so the model is deterministic for a given
// seed and input.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/net/link_model.hpp"

namespace howl::netsim {

using Clock = std::chrono::steady_clock;

using howl::Impairment;

// Counters for one direction; every datagram received ends up in exactly one bucket:
// received + duplicated == forwarded + dropped_loss + dropped_queue + dropped_error + in_flight.
struct LinkStats {
  uint64_t received = 0;
  uint64_t forwarded = 0;
  uint64_t dropped_loss = 0;
  uint64_t duplicated = 0;
  uint64_t reordered = 0;
  uint64_t dropped_queue = 0;
  uint64_t dropped_error = 0;    // no upstream socket, or the send failed
  uint64_t bytes = 0;            // payload bytes received
  uint64_t bytes_forwarded = 0;  // payload bytes sent, duplicates included
  double delay_ms_sum = 0.0;     // measured receive-to-send time of forwarded copies, milliseconds

  double MeanDelayMs() const {
    return forwarded > 0 ? delay_ms_sum / static_cast<double>(forwarded) : 0.0;
  }
};

// A datagram waiting in the delay line.
struct Pending {
  Clock::time_point due;
  Clock::time_point received;
  uint64_t seq = 0;        // tie-break, so equal due times leave in arrival order
  uint64_t client_id = 0;  // which client mapping the datagram belongs to
  std::vector<uint8_t> data;
};

class Link {
 public:
  Link(const Impairment& impairment, uint32_t seed)
      : model_(impairment, seed),
        loss_start_(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(impairment.loss_after_s))) {}

  // Takes one received datagram; returns how many copies were queued (0, 1 or 2).
  int Push(Clock::time_point now, uint64_t client_id, const uint8_t* data, size_t size) {
    stats_.received++;
    stats_.bytes += size;
    const DatagramFate fate = model_.Decide(now >= loss_start_);
    if (fate.lost) {
      stats_.dropped_loss++;
      return 0;
    }
    int queued = 0;
    if (fate.copies == 2) stats_.duplicated++;
    for (int i = 0; i < fate.copies; ++i) {
      if (fate.reordered[i]) stats_.reordered++;
      if (queue_.size() >= model_.impairment().max_queue) {
        stats_.dropped_queue++;
        continue;
      }
      Pending p;
      p.due = now + std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>(fate.delay_s[i]));
      p.received = now;
      p.seq = next_seq_++;
      p.client_id = client_id;
      p.data.assign(data, data + size);
      queue_.push_back(std::move(p));
      std::push_heap(queue_.begin(), queue_.end(), Later{});
      queued++;
    }
    return queued;
  }

  bool Empty() const { return queue_.empty(); }
  size_t InFlight() const { return queue_.size(); }
  Clock::time_point NextDue() const { return queue_.front().due; }

  // Removes the earliest datagram; only call when !Empty() and NextDue() <= now.
  Pending PopDue() {
    std::pop_heap(queue_.begin(), queue_.end(), Later{});
    Pending p = std::move(queue_.back());
    queue_.pop_back();
    return p;
  }

  void RecordSent(Clock::time_point now, const Pending& p) {
    stats_.forwarded++;
    stats_.bytes_forwarded += p.data.size();
    stats_.delay_ms_sum += std::chrono::duration<double, std::milli>(now - p.received).count();
  }
  void RecordError() { stats_.dropped_error++; }
  // A datagram that could not even be handed to Push() (no upstream socket for its client).
  void RecordRefused(size_t size) {
    stats_.received++;
    stats_.bytes += size;
    stats_.dropped_error++;
  }

  const LinkStats& Stats() const { return stats_; }

 private:
  // Heap order: the top is the earliest due, then the earliest received.
  struct Later {
    bool operator()(const Pending& a, const Pending& b) const {
      return a.due != b.due ? a.due > b.due : a.seq > b.seq;
    }
  };

  LinkModel model_;
  Clock::time_point loss_start_;  // datagrams received before it are never dropped
  std::vector<Pending> queue_;    // a min-heap on (due, seq)
  uint64_t next_seq_ = 0;
  LinkStats stats_;
};

}  // namespace howl::netsim
