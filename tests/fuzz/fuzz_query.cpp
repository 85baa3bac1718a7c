// libFuzzer harness for the server query protocols (common/net/a2s.hpp, query_responder.hpp,
// discovery.hpp): the same bytes as a datagram reaching the game port (QueryResponder::Handle, as
// howl-server runs it before ENet) or the discovery port (DiscoveryResponder::Handle), and as a
// reply reaching the client's server browser (the Parse*Reply functions, ParseDiscoveryAnswer).
//
// Beyond "never crashes":
// - a parsed request rebuilds to exactly the bytes it came from;
// - no reply is larger than one datagram (kMaxQueryReplyBytes), and a datagram that is not a
//   request gets none;
// - a challenge reply, which goes to an address nobody has proved, is never larger than the
//   datagram that caused it;
// - a parsed reply, built again, parses again, and fits one datagram;
// - a discovery ping is answered with no more bytes than it has, anything else not at all, and a
//   parsed ping or answer rebuilds to exactly its bytes.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "common/net/a2s.hpp"
#include "common/net/discovery.hpp"
#include "common/net/query_responder.hpp"

namespace {

[[noreturn]] void Fail(const char* what) {
  std::fprintf(stderr, "fuzz_query: %s\n", what);
  std::abort();
}

howl::ServerInfo SampleInfo() {
  howl::ServerInfo info;
  info.name = "fuzz den";
  info.map = "arena";
  info.version = "2";
  info.players = 2;
  info.max_players = 16;
  info.bots = 1;
  info.game_port = 7777;
  info.player_list = {{0, "wolf", 3, 12.5f, false}, {1, "bot-0", 1, 2.0f, true}};
  info.rules = {{"tick_rate", "60"}};
  return info;
}

void CheckRequest(std::span<const uint8_t> bytes) {
  howl::QueryRequest request;
  if (!howl::ParseQueryRequest(bytes, &request)) return;
  // A2S_INFO carrying kNoChallenge explicitly is accepted, but the builder leaves it out.
  if (request.kind == howl::QueryKind::kInfo && request.has_challenge &&
      request.challenge == howl::kNoChallenge) {
    return;
  }
  const std::vector<uint8_t> again = howl::BuildQueryRequest(
      request.kind, request.has_challenge ? request.challenge : howl::kNoChallenge);
  if (again.size() != bytes.size() || std::memcmp(again.data(), bytes.data(), bytes.size()) != 0)
    Fail("a parsed request does not rebuild to its bytes");
}

void CheckResponder(std::span<const uint8_t> bytes) {
  howl::QueryResponder responder(1, 2, howl::RateLimiter::Limits{});
  std::vector<uint8_t> reply;
  const bool consumed = responder.Handle(bytes, 0x0100007F, 27015, 10.0, SampleInfo, &reply);
  if (consumed != howl::IsQueryDatagram(bytes)) Fail("consumed a datagram that is ENet's");
  if (reply.size() > howl::kMaxQueryReplyBytes) Fail("reply larger than one datagram");
  howl::QueryRequest request;
  if (!howl::ParseQueryRequest(bytes, &request) && !reply.empty()) Fail("answered garbage");
  uint32_t challenge = 0;
  if (howl::ParseChallengeReply(reply, &challenge) && reply.size() > bytes.size())
    Fail("challenge reply larger than its request");
}

void CheckReplies(std::span<const uint8_t> bytes) {
  howl::ServerInfo info;
  if (howl::ParseInfoReply(bytes, &info)) {
    const std::vector<uint8_t> again = howl::BuildInfoReply(info);
    howl::ServerInfo reparsed;
    if (again.size() > howl::kMaxQueryReplyBytes || !howl::ParseInfoReply(again, &reparsed))
      Fail("a parsed info reply does not build and parse again");
  }
  if (howl::ParsePlayersReply(bytes, &info)) {
    const std::vector<uint8_t> again = howl::BuildPlayersReply(info);
    howl::ServerInfo reparsed;
    if (again.size() > howl::kMaxQueryReplyBytes || !howl::ParsePlayersReply(again, &reparsed))
      Fail("a parsed players reply does not build and parse again");
  }
  if (howl::ParseRulesReply(bytes, &info)) {
    const std::vector<uint8_t> again = howl::BuildRulesReply(info);
    howl::ServerInfo reparsed;
    if (again.size() > howl::kMaxQueryReplyBytes || !howl::ParseRulesReply(again, &reparsed))
      Fail("a parsed rules reply does not build and parse again");
  }
  uint32_t challenge = 0;
  howl::ParseChallengeReply(bytes, &challenge);
}

void CheckDiscovery(std::span<const uint8_t> bytes) {
  auto same = [&](const std::vector<uint8_t>& again) {
    return again.size() == bytes.size() &&
           std::memcmp(again.data(), bytes.data(), bytes.size()) == 0;
  };
  uint32_t nonce = 0;
  const bool is_ping = howl::ParseDiscoveryPing(bytes, &nonce);
  if (is_ping && !same(howl::BuildDiscoveryPing(nonce))) Fail("a parsed ping does not rebuild");
  howl::DiscoveryAnswer answer;
  if (howl::ParseDiscoveryAnswer(bytes, &answer) && !same(howl::BuildDiscoveryAnswer(answer)))
    Fail("a parsed discovery answer does not rebuild");
  howl::DiscoveryResponder responder(3, 2, howl::RateLimiter::Limits{});
  std::vector<uint8_t> reply;
  responder.Handle(bytes, 0x0100007F, 10.0, SampleInfo, &reply);
  if (is_ping != !reply.empty()) Fail("a discovery ping unanswered, or garbage answered");
  if (reply.size() > bytes.size()) Fail("a discovery answer larger than its ping");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> bytes(data, size);
  CheckRequest(bytes);
  CheckResponder(bytes);
  CheckReplies(bytes);
  CheckDiscovery(bytes);
  return 0;
}
