// The transport over real UDP: ENet hosts with the project's limits, and the address helpers.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <enet/enet.h>

#include "common/net/protocol.hpp"
#include "common/net/transport.hpp"

namespace howl {

// Calls enet_initialize once per process (thread-safe); returns false if ENet cannot start.
bool InitNetwork();

// Resolves "HOST:PORT" (PORT defaults to kDefaultPort). Returns false with a message on error.
bool ParseAddress(const std::string& text, ENetAddress* out, std::string* error);
std::string AddressToString(const ENetAddress& address);

// Sees a connectionless datagram (one that begins with four 0xFF bytes, as Source engine queries
// do) that reached the server's socket, before ENet does. Returns true to consume it
// (ENet never reads it); a non-empty *reply is sent back to the sender from the same socket.
// `host` is the sender's IPv4 address as ENetAddress holds it (network byte order), `port` its
// port.
using DatagramHandler = std::function<bool(std::span<const uint8_t> datagram, uint32_t host,
                                           uint16_t port, std::vector<uint8_t>* reply)>;

struct EnetServerOptions {
  std::string bind_host;  // "" = every address
  uint16_t port = kDefaultPort;
  size_t peer_slots = 80;      // connection slots, players and refusals alike
  size_t max_per_address = 0;  // ENet's duplicatePeers cap (0: ENet's default)
  // A connected peer silent between this and twice this long is gone (ENet's timeout bounds).
  double peer_timeout_s = 10.0;
  // Below this many free slots, half-open handshakes are reset after 1 s instead of 20 s.
  size_t scarce_free_slots = 32;
  // Server queries on the game port (A2S); none when empty.
  DatagramHandler datagram_handler;
};

// A server host bound to bind_host:port. ENet's 32 MB defaults for maximumPacketSize and
// maximumWaitingData are lowered so a peer cannot make us buffer more than a few packets' worth.
std::unique_ptr<ServerTransport> CreateEnetServer(const EnetServerOptions& options,
                                                  std::string* error);

// A connection to `address` ("HOST:PORT") announcing `connect_data`.
std::unique_ptr<ClientTransport> ConnectEnet(const std::string& address, uint32_t connect_data,
                                             std::string* error);

}  // namespace howl
