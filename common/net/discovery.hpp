// LAN discovery: a client broadcasts a ping to kDiscoveryPort and every howl-server on the
// network segment (several on one host included: they share the port, see UdpSocket) answers with
// its name, level, players and game port. No sockets here: the ping and the answer, and the
// server's policy for answering, with the time passed in.
//
// A ping is padded to kDiscoveryPingBytes and an answer is never longer, so a forged source
// address gains an attacker nothing in volume; answers are rate-limited per source and overall.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/net/query_responder.hpp"

namespace howl {

// Not kDefaultPort, and not next to it: a second server on one host usually takes 7778.
constexpr uint16_t kDiscoveryPort = 7787;
constexpr size_t kDiscoveryPingBytes = 128;
constexpr size_t kMaxDiscoveryNameBytes = 32;   // as kMaxServerNameBytes
constexpr size_t kMaxDiscoveryLevelBytes = 64;  // as kMaxLevelNameBytes

struct DiscoveryAnswer {
  uint32_t nonce = 0;     // the ping's, so a client can tell its answers from stale ones
  uint64_t instance = 0;  // random per server process: one server heard on two addresses
  uint16_t protocol_version = 0;
  uint16_t game_port = 0;
  uint8_t players = 0;  // joined players, bots included
  uint8_t max_players = 0;
  uint8_t bots = 0;
  std::string name;   // at most kMaxDiscoveryNameBytes
  std::string level;  // the level file's stem, at most kMaxDiscoveryLevelBytes
};

std::vector<uint8_t> BuildDiscoveryPing(uint32_t nonce);
// Exactly kDiscoveryPingBytes: the magic, the format, the nonce, and zeros.
bool ParseDiscoveryPing(std::span<const uint8_t> datagram, uint32_t* nonce);
// Longer strings are cut to their limits.
std::vector<uint8_t> BuildDiscoveryAnswer(const DiscoveryAnswer& answer);
bool ParseDiscoveryAnswer(std::span<const uint8_t> datagram, DiscoveryAnswer* out);

// What a server answers to a ping, from its query info.
DiscoveryAnswer AnswerFromInfo(const ServerInfo& info, uint64_t instance,
                               uint16_t protocol_version);

// The server's side: pings answered within the rate limits, everything else dropped.
class DiscoveryResponder {
 public:
  DiscoveryResponder(uint64_t instance, uint16_t protocol_version,
                     const RateLimiter::Limits& limits);
  // *reply: the answer to send back to the datagram's sender, or empty. `info` is called only
  // for an answer.
  void Handle(std::span<const uint8_t> datagram, uint32_t host, double now_s,
              const std::function<ServerInfo()>& info, std::vector<uint8_t>* reply);
  uint64_t answered() const { return answered_; }
  uint64_t dropped() const { return dropped_; }  // not a ping, or over the rate limits

 private:
  uint64_t instance_;
  uint16_t protocol_version_;
  RateLimiter limiter_;
  uint64_t answered_ = 0;
  uint64_t dropped_ = 0;
};

}  // namespace howl
