#include "common/net/discovery.hpp"

#include <cstring>

namespace howl {
namespace {

constexpr uint8_t kMagic[4] = {'H', 'O', 'W', 'L'};
constexpr uint8_t kPing = 'P';
constexpr uint8_t kAnswer = 'R';
constexpr uint8_t kFormat = 1;  // of these two datagrams, not the game protocol
constexpr size_t kPingHeaderBytes = 4 + 1 + 1 + 4;
// magic, type, format, nonce, instance, protocol, port, players, max, bots, two strings.
constexpr size_t kMaxAnswerBytes =
    4 + 1 + 1 + 4 + 8 + 2 + 2 + 3 + 1 + kMaxDiscoveryNameBytes + 1 + kMaxDiscoveryLevelBytes;
static_assert(kMaxAnswerBytes <= kDiscoveryPingBytes, "an answer must not outgrow its ping");

void Put16(std::vector<uint8_t>* out, uint16_t v) {
  out->push_back(static_cast<uint8_t>(v));
  out->push_back(static_cast<uint8_t>(v >> 8));
}
void Put32(std::vector<uint8_t>* out, uint32_t v) {
  Put16(out, static_cast<uint16_t>(v));
  Put16(out, static_cast<uint16_t>(v >> 16));
}
void Put64(std::vector<uint8_t>* out, uint64_t v) {
  Put32(out, static_cast<uint32_t>(v));
  Put32(out, static_cast<uint32_t>(v >> 32));
}
// Cut to `max_bytes` before a UTF-8 continuation byte, so no character is split.
void PutString(std::vector<uint8_t>* out, const std::string& s, size_t max_bytes) {
  size_t n = s.size() < max_bytes ? s.size() : max_bytes;
  while (n > 0 && n < s.size() && (static_cast<uint8_t>(s[n]) & 0xC0) == 0x80)
    --n;
  out->push_back(static_cast<uint8_t>(n));
  out->insert(out->end(), s.begin(), s.begin() + static_cast<std::ptrdiff_t>(n));
}

uint64_t Get(std::span<const uint8_t> bytes, size_t at, int n) {
  uint64_t v = 0;
  for (int i = 0; i < n; ++i)
    v |= static_cast<uint64_t>(bytes[at + static_cast<size_t>(i)]) << (8 * i);
  return v;
}

bool StartsWith(std::span<const uint8_t> bytes, uint8_t type) {
  return bytes.size() >= 6 && std::memcmp(bytes.data(), kMagic, 4) == 0 && bytes[4] == type &&
         bytes[5] == kFormat;
}

}  // namespace

std::vector<uint8_t> BuildDiscoveryPing(uint32_t nonce) {
  std::vector<uint8_t> out(kMagic, kMagic + 4);
  out.push_back(kPing);
  out.push_back(kFormat);
  Put32(&out, nonce);
  out.resize(kDiscoveryPingBytes, 0);
  return out;
}

bool ParseDiscoveryPing(std::span<const uint8_t> datagram, uint32_t* nonce) {
  if (datagram.size() != kDiscoveryPingBytes || !StartsWith(datagram, kPing)) return false;
  for (size_t i = kPingHeaderBytes; i < datagram.size(); ++i) {
    if (datagram[i] != 0) return false;
  }
  *nonce = static_cast<uint32_t>(Get(datagram, 6, 4));
  return true;
}

std::vector<uint8_t> BuildDiscoveryAnswer(const DiscoveryAnswer& a) {
  std::vector<uint8_t> out(kMagic, kMagic + 4);
  out.reserve(kMaxAnswerBytes);
  out.push_back(kAnswer);
  out.push_back(kFormat);
  Put32(&out, a.nonce);
  Put64(&out, a.instance);
  Put16(&out, a.protocol_version);
  Put16(&out, a.game_port);
  out.push_back(a.players);
  out.push_back(a.max_players);
  out.push_back(a.bots);
  PutString(&out, a.name, kMaxDiscoveryNameBytes);
  PutString(&out, a.level, kMaxDiscoveryLevelBytes);
  return out;
}

bool ParseDiscoveryAnswer(std::span<const uint8_t> d, DiscoveryAnswer* out) {
  constexpr size_t kFixed = 4 + 1 + 1 + 4 + 8 + 2 + 2 + 3;
  if (d.size() < kFixed + 2 || d.size() > kMaxAnswerBytes || !StartsWith(d, kAnswer)) return false;
  DiscoveryAnswer a;
  a.nonce = static_cast<uint32_t>(Get(d, 6, 4));
  a.instance = Get(d, 10, 8);
  a.protocol_version = static_cast<uint16_t>(Get(d, 18, 2));
  a.game_port = static_cast<uint16_t>(Get(d, 20, 2));
  a.players = d[22];
  a.max_players = d[23];
  a.bots = d[24];
  size_t at = kFixed;
  const size_t name_bytes = d[at++];
  if (name_bytes > kMaxDiscoveryNameBytes || d.size() - at < name_bytes + 1) return false;
  a.name.assign(reinterpret_cast<const char*>(d.data() + at), name_bytes);
  at += name_bytes;
  const size_t level_bytes = d[at++];
  if (level_bytes > kMaxDiscoveryLevelBytes || d.size() - at != level_bytes) return false;
  a.level.assign(reinterpret_cast<const char*>(d.data() + at), level_bytes);
  if (a.bots > a.players) return false;
  *out = std::move(a);
  return true;
}

DiscoveryAnswer AnswerFromInfo(const ServerInfo& info, uint64_t instance,
                               uint16_t protocol_version) {
  DiscoveryAnswer a;
  a.instance = instance;
  a.protocol_version = protocol_version;
  a.game_port = info.game_port;
  a.players = info.players;
  a.max_players = info.max_players;
  a.bots = info.bots;
  a.name = info.name;
  a.level = info.map;
  return a;
}

DiscoveryResponder::DiscoveryResponder(uint64_t instance, uint16_t protocol_version,
                                       const RateLimiter::Limits& limits)
    : instance_(instance), protocol_version_(protocol_version), limiter_(limits) {}

void DiscoveryResponder::Handle(std::span<const uint8_t> datagram, uint32_t host, double now_s,
                                const std::function<ServerInfo()>& info,
                                std::vector<uint8_t>* reply) {
  reply->clear();
  uint32_t nonce = 0;
  if (!ParseDiscoveryPing(datagram, &nonce) || !limiter_.Allow(host, now_s)) {
    ++dropped_;
    return;
  }
  DiscoveryAnswer answer = AnswerFromInfo(info(), instance_, protocol_version_);
  answer.nonce = nonce;
  *reply = BuildDiscoveryAnswer(answer);
  ++answered_;
}

}  // namespace howl
