#include "common/net/query_responder.hpp"

#include <algorithm>
#include <cmath>

namespace howl {
namespace {

uint64_t Rotl(uint64_t x, int b) {
  return (x << b) | (x >> (64 - b));
}

struct SipState {
  uint64_t v0, v1, v2, v3;
  void Round() {
    v0 += v1;
    v1 = Rotl(v1, 13);
    v1 ^= v0;
    v0 = Rotl(v0, 32);
    v2 += v3;
    v3 = Rotl(v3, 16);
    v3 ^= v2;
    v0 += v3;
    v3 = Rotl(v3, 21);
    v3 ^= v0;
    v2 += v1;
    v1 = Rotl(v1, 17);
    v1 ^= v2;
    v2 = Rotl(v2, 32);
  }
  void Compress(uint64_t m) {
    v3 ^= m;
    Round();
    Round();
    v0 ^= m;
  }
};

uint64_t LoadLe64(const uint8_t* p, size_t n) {
  uint64_t v = 0;
  for (size_t i = 0; i < n; ++i)
    v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return v;
}

}  // namespace

uint64_t SipHash24(uint64_t key0, uint64_t key1, std::span<const uint8_t> data) {
  SipState s{key0 ^ 0x736f6d6570736575ull, key1 ^ 0x646f72616e646f6dull,
             key0 ^ 0x6c7967656e657261ull, key1 ^ 0x7465646279746573ull};
  const size_t whole = data.size() / 8 * 8;
  for (size_t i = 0; i < whole; i += 8)
    s.Compress(LoadLe64(data.data() + i, 8));
  const uint64_t last = LoadLe64(data.data() + whole, data.size() - whole) |
                        (static_cast<uint64_t>(data.size()) << 56);
  s.Compress(last);
  s.v2 ^= 0xff;
  for (int i = 0; i < 4; ++i)
    s.Round();
  return s.v0 ^ s.v1 ^ s.v2 ^ s.v3;
}

uint32_t ChallengeIssuer::For(uint32_t host, uint16_t port, int64_t epoch) const {
  uint8_t message[14];
  for (int i = 0; i < 4; ++i)
    message[i] = static_cast<uint8_t>(host >> (8 * i));
  message[4] = static_cast<uint8_t>(port);
  message[5] = static_cast<uint8_t>(port >> 8);
  for (int i = 0; i < 8; ++i)
    message[6 + i] = static_cast<uint8_t>(static_cast<uint64_t>(epoch) >> (8 * i));
  const uint32_t value = static_cast<uint32_t>(SipHash24(key0_, key1_, message));
  // kNoChallenge is the request for a challenge, so it can never be one.
  return value == kNoChallenge ? value - 1 : value;
}

uint32_t ChallengeIssuer::Issue(uint32_t host, uint16_t port, double now_s) const {
  return For(host, port, static_cast<int64_t>(std::floor(now_s / kPeriod_s)));
}

bool ChallengeIssuer::Verify(uint32_t host, uint16_t port, uint32_t challenge, double now_s) const {
  const int64_t epoch = static_cast<int64_t>(std::floor(now_s / kPeriod_s));
  return challenge != kNoChallenge &&
         (challenge == For(host, port, epoch) || challenge == For(host, port, epoch - 1));
}

RateLimiter::RateLimiter(const Limits& limits) : limits_(limits) {
  global_.tokens = limits.global_burst;
  global_.updated_s = -1e9;
}

void RateLimiter::Refill(Bucket* b, double rate, double burst, double now_s) const {
  // A clock that steps back refills nothing rather than draining the bucket.
  const double elapsed = std::max(0.0, now_s - b->updated_s);
  b->tokens = std::min(burst, b->tokens + elapsed * rate);
  b->updated_s = std::max(b->updated_s, now_s);
}

void RateLimiter::Prune(double now_s) {
  // A bucket that has refilled to full is the same as no bucket.
  const double full_after_s = limits_.burst / limits_.rate_per_s;
  std::erase_if(buckets_,
                [&](const auto& entry) { return now_s - entry.second.updated_s >= full_after_s; });
  last_prune_s_ = now_s;
}

bool RateLimiter::Allow(uint32_t source, double now_s) {
  auto it = buckets_.find(source);
  if (it == buckets_.end()) {
    // Pruning walks the whole table, so a flood of new sources runs it at most once a second.
    if (buckets_.size() >= limits_.max_sources && now_s - last_prune_s_ >= 1.0) Prune(now_s);
    if (buckets_.size() >= limits_.max_sources) return false;
    it = buckets_.emplace(source, Bucket{limits_.burst, now_s}).first;
  }
  Bucket& own = it->second;
  Refill(&own, limits_.rate_per_s, limits_.burst, now_s);
  Refill(&global_, limits_.global_rate_per_s, limits_.global_burst, now_s);
  if (own.tokens < 1.0 || global_.tokens < 1.0) return false;
  own.tokens -= 1.0;
  global_.tokens -= 1.0;
  return true;
}

QueryResponder::QueryResponder(uint64_t key0, uint64_t key1, const RateLimiter::Limits& limits)
    : challenges_(key0, key1), limiter_(limits) {}

bool QueryResponder::Handle(std::span<const uint8_t> datagram, uint32_t host, uint16_t port,
                            double now_s, const std::function<ServerInfo()>& info,
                            std::vector<uint8_t>* reply) {
  reply->clear();
  if (!IsQueryDatagram(datagram)) return false;
  QueryRequest request;
  if (!ParseQueryRequest(datagram, &request)) {
    ++stats_.ignored;
    return true;
  }
  if (!limiter_.Allow(host, now_s)) {
    ++stats_.limited;
    return true;
  }
  if (!request.has_challenge || !challenges_.Verify(host, port, request.challenge, now_s)) {
    // Nine bytes, no more than any request that gets here (A2S_INFO has 25 or more).
    *reply = BuildChallengeReply(challenges_.Issue(host, port, now_s));
    ++stats_.challenged;
    return true;
  }
  const ServerInfo server = info();
  switch (request.kind) {
    case QueryKind::kInfo:
      *reply = BuildInfoReply(server);
      break;
    case QueryKind::kPlayers:
      *reply = BuildPlayersReply(server);
      break;
    case QueryKind::kRules:
      *reply = BuildRulesReply(server);
      break;
  }
  ++stats_.answered;
  return true;
}

}  // namespace howl
