// The datagram transport under the server and the client session: connections, two channels
// (kChannelUnreliable: unreliable and sequenced; kChannelReliable: reliable and ordered) and
// disconnects with a reason. Two implementations: ENet for real play (enet_transport.hpp), and
// an in-memory network with the link model for deterministic tests and the local match
// (memory_transport.hpp). Time is passed in; neither the server nor the session reads a clock.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace howl {

// A server-side connection slot: a small index, stable from connect until the disconnect.
using PeerId = uint32_t;

struct NetEvent {
  enum class Kind : uint8_t { kNone, kConnect, kDisconnect, kReceive };
  Kind kind = Kind::kNone;
  PeerId peer = 0;    // server side only
  uint32_t data = 0;  // connect: the client's connect data; disconnect: the reason (0: lost)
  int channel = 0;    // receive
  std::vector<uint8_t> bytes;
};

struct TransportStats {
  uint64_t bytes_in = 0;         // everything received, transport headers included
  uint64_t bytes_out = 0;        // everything sent
  uint64_t half_open_reset = 0;  // handshakes abandoned by the peer, reset by the server side
  // Datagrams and the system calls that moved them, where the transport batches them
  // (DatagramBatch): how many datagrams each call carried on average.
  uint64_t datagrams_out = 0;
  uint64_t send_calls = 0;
  uint64_t datagrams_in = 0;
  uint64_t receive_calls = 0;
};

class ServerTransport {
 public:
  virtual ~ServerTransport() = default;
  // The next event that had arrived by `now_s` (seconds, the caller's clock); false when none.
  virtual bool Receive(double now_s, NetEvent* event) = 0;
  virtual void Send(PeerId peer, int channel, std::span<const uint8_t> bytes) = 0;
  // Graceful: `reason` reaches the peer after what was queued for it; the slot stays taken until
  // the kDisconnect event.
  virtual void Disconnect(PeerId peer, uint32_t reason) = 0;
  // At once: the slot is free on return; `reason` is sent once, unacknowledged.
  virtual void DisconnectNow(PeerId peer, uint32_t reason) = 0;
  // Hands everything queued to the network.
  virtual void Flush(double now_s) = 0;
  // After Disconnect() of every peer: waits up to `timeout_ms` for the peers to acknowledge.
  virtual void Close(uint32_t timeout_ms) = 0;
  // Connection slots, connected or not; PeerId < PeerCapacity().
  virtual size_t PeerCapacity() const = 0;
  virtual std::string PeerAddress(PeerId peer) const = 0;  // "ip:port", for logs
  virtual uint64_t PeerHost(PeerId peer) const = 0;        // same value for the same machine
  virtual uint32_t PeerRttMs(PeerId peer) const = 0;
  // Milliseconds since the transport last heard the peer's keep-alive (ENet: since its last
  // acknowledgement, which its pings draw about twice a second; in memory: since any datagram),
  // as of `now_s`. A live peer is heard this way even when its application sends nothing.
  virtual uint32_t PeerSilentMs(PeerId peer, double now_s) const = 0;
  virtual uint16_t Port() const = 0;  // bound UDP port; 0 when there is none
  virtual TransportStats Stats() const = 0;
};

class ClientTransport {
 public:
  virtual ~ClientTransport() = default;
  // kConnect once the connection stands, kDisconnect(reason) when it ends, kReceive.
  virtual bool Receive(double now_s, NetEvent* event) = 0;
  virtual void Send(int channel, std::span<const uint8_t> bytes) = 0;
  virtual void Disconnect(uint32_t reason) = 0;
  // Drops the connection without telling the other side.
  virtual void Reset() = 0;
  virtual void Flush(double now_s) = 0;
  // After Disconnect(): waits up to `timeout_ms` for it to be acknowledged.
  virtual void Close(uint32_t timeout_ms) = 0;
  virtual uint32_t RttMs() const = 0;
  virtual TransportStats Stats() const = 0;
};

}  // namespace howl
