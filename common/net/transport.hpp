// Thin wrapper over ENet: host creation with the project's limits, and sending encoded messages.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <enet/enet.h>

#include "common/net/protocol.hpp"

namespace howl {

// Calls enet_initialize once per process (thread-safe); returns false if ENet cannot start.
bool InitNetwork();

// A server host bound to `bind_host:port` (bind_host "" = any address). ENet's 32 MB defaults for
// maximumPacketSize and maximumWaitingData are lowered so a peer cannot make us buffer more than
// a few packets' worth.
ENetHost* CreateServerHost(const std::string& bind_host, uint16_t port, size_t max_peers,
                           std::string* error);
// A client host with a single outgoing peer slot.
ENetHost* CreateClientHost(std::string* error);

// Resolves "HOST:PORT" (PORT defaults to kDefaultPort). Returns false with a message on error.
bool ParseAddress(const std::string& text, ENetAddress* out, std::string* error);
std::string AddressToString(const ENetAddress& address);

// Sends one encoded message on the given channel; reliable on kChannelReliable.
bool SendBytes(ENetPeer* peer, int channel, const std::vector<uint8_t>& bytes);

template <class M>
bool Send(ENetPeer* peer, const M& message) {
  const int channel = (M::kType == MsgType::kInput || M::kType == MsgType::kSnapshot)
                          ? kChannelUnreliable
                          : kChannelReliable;
  return SendBytes(peer, channel, Encode(message));
}

}  // namespace howl
