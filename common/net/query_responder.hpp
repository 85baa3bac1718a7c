// The server's policy for answering datagrams from strangers (A2S queries on the game port, LAN
// discovery pings): a stateless challenge that proves the sender can receive at its source
// address before it gets anything larger than it sent, and token buckets per source address
// and overall, so the server cannot be used to flood a third party. No sockets and no clock:
// the caller passes the time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <unordered_map>
#include <vector>

#include "common/net/a2s.hpp"

namespace howl {

// SipHash-2-4 of `data` under a 128-bit key (Aumasson and Bernstein): a keyed hash whose output
// cannot be predicted without the key, for challenges.
uint64_t SipHash24(uint64_t key0, uint64_t key1, std::span<const uint8_t> data);

// Challenges bound to one source address and port, valid from when they are issued until between
// one and two periods later; derived from a secret key, so nothing is stored per client.
class ChallengeIssuer {
 public:
  static constexpr double kPeriod_s = 30.0;
  ChallengeIssuer(uint64_t key0, uint64_t key1) : key0_(key0), key1_(key1) {}
  // `host` and `port` as the transport gives them (any byte order, the same every call).
  uint32_t Issue(uint32_t host, uint16_t port, double now_s) const;
  bool Verify(uint32_t host, uint16_t port, uint32_t challenge, double now_s) const;

 private:
  uint32_t For(uint32_t host, uint16_t port, int64_t epoch) const;
  uint64_t key0_, key1_;
};

// Token buckets: one per source address, holding at most `burst` tokens and refilled at `rate`
// per second, and one shared by every source. A source with no tokens, or any source while the
// shared bucket is empty, is refused. The table holds at most `max_sources` addresses; while it
// is full (many sources, perhaps forged), new ones are refused until idle ones are pruned.
class RateLimiter {
 public:
  struct Limits {
    double rate_per_s = 5.0;  // per source, replies per second
    double burst = 10.0;      // per source
    double global_rate_per_s = 200.0;
    double global_burst = 200.0;
    size_t max_sources = 4096;
  };
  explicit RateLimiter(const Limits& limits);
  // Takes one token from `source`'s bucket and the shared one; false if either is empty.
  bool Allow(uint32_t source, double now_s);
  size_t Sources() const { return buckets_.size(); }

 private:
  struct Bucket {
    double tokens = 0.0;
    double updated_s = 0.0;
  };
  void Refill(Bucket* b, double rate, double burst, double now_s) const;
  void Prune(double now_s);

  Limits limits_;
  Bucket global_;
  std::unordered_map<uint32_t, Bucket> buckets_;
  double last_prune_s_ = -1e9;
};

struct QueryStats {
  uint64_t answered = 0;    // info, players and rules replies sent
  uint64_t challenged = 0;  // challenge replies sent
  uint64_t ignored = 0;     // 0xFFFFFFFF datagrams that are no request howl answers
  uint64_t limited = 0;     // requests dropped by the rate limits
};

// Answers A2S requests. Handle() is given every datagram that reaches the game port before ENet
// sees it.
class QueryResponder {
 public:
  QueryResponder(uint64_t key0, uint64_t key1, const RateLimiter::Limits& limits);
  // False if the datagram is not a query (it is ENet's); true if it was one and is consumed, with
  // *reply the bytes to send back to host:port (empty: send nothing). `info` is called only when
  // an info, players or rules reply is due.
  bool Handle(std::span<const uint8_t> datagram, uint32_t host, uint16_t port, double now_s,
              const std::function<ServerInfo()>& info, std::vector<uint8_t>* reply);
  const QueryStats& Stats() const { return stats_; }

 private:
  ChallengeIssuer challenges_;
  RateLimiter limiter_;
  QueryStats stats_;
};

}  // namespace howl
