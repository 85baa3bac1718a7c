// An in-memory network between one server end and any number of client ends, for the local
// match and deterministic tests. Every datagram crosses a LinkModel (the network simulator's
// model) in its direction, so latency, jitter, loss, duplication and reordering are seeded and
// reproduce byte for byte. Channels behave as ENet's: kChannelUnreliable delivers only datagrams
// newer than the last one delivered; kChannelReliable retransmits what the link lost (after a
// retransmission timeout of about twice the link's round trip) and delivers in order.
// Single-threaded: every end is driven from the caller's loop with the caller's clock.
#pragma once

#include <cstdint>
#include <memory>

#include "common/net/link_model.hpp"
#include "common/net/transport.hpp"

namespace howl {

class MemoryNetwork {
 public:
  // `server_slots` bounds the connections the server end accepts at once.
  MemoryNetwork(uint32_t seed, size_t server_slots);
  ~MemoryNetwork();
  MemoryNetwork(const MemoryNetwork&) = delete;
  MemoryNetwork& operator=(const MemoryNetwork&) = delete;

  // The server's end; at most one.
  std::unique_ptr<ServerTransport> Listen();
  // A client's end, its connect request sent at `now_s`. `up` impairs client-to-server
  // datagrams, `down` the other way. Each connection's links draw from their own seed.
  std::unique_ptr<ClientTransport> Connect(uint32_t connect_data, const Impairment& up,
                                           const Impairment& down, double now_s);

  struct State;

 private:
  std::shared_ptr<State> state_;
};

}  // namespace howl
