#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/net/discovery.hpp"

namespace howl {
namespace {

ServerInfo SampleInfo() {
  ServerInfo info;
  info.name = "Test Den";
  info.map = "arena";
  info.players = 3;
  info.max_players = 16;
  info.bots = 2;
  info.game_port = 7777;
  return info;
}

TEST(Discovery, PingRoundTripsAndIsStrict) {
  const std::vector<uint8_t> ping = BuildDiscoveryPing(0xA1B2C3D4);
  ASSERT_EQ(ping.size(), kDiscoveryPingBytes);
  uint32_t nonce = 0;
  ASSERT_TRUE(ParseDiscoveryPing(ping, &nonce));
  EXPECT_EQ(nonce, 0xA1B2C3D4u);
  std::vector<uint8_t> bad = ping;
  bad.back() = 1;  // padding must be zeros
  EXPECT_FALSE(ParseDiscoveryPing(bad, &nonce));
  bad = ping;
  bad.pop_back();  // short
  EXPECT_FALSE(ParseDiscoveryPing(bad, &nonce));
  bad = ping;
  bad[5] = 2;  // another format
  EXPECT_FALSE(ParseDiscoveryPing(bad, &nonce));
  bad = ping;
  bad[0] = 'X';
  EXPECT_FALSE(ParseDiscoveryPing(bad, &nonce));
}

TEST(Discovery, AnswerRoundTripsAndNeverOutgrowsThePing) {
  DiscoveryAnswer a = AnswerFromInfo(SampleInfo(), 0x1122334455667788ull, 2);
  a.nonce = 42;
  DiscoveryAnswer out;
  ASSERT_TRUE(ParseDiscoveryAnswer(BuildDiscoveryAnswer(a), &out));
  EXPECT_EQ(out.nonce, 42u);
  EXPECT_EQ(out.instance, 0x1122334455667788ull);
  EXPECT_EQ(out.protocol_version, 2);
  EXPECT_EQ(out.game_port, 7777);
  EXPECT_EQ(out.players, 3);
  EXPECT_EQ(out.max_players, 16);
  EXPECT_EQ(out.bots, 2);
  EXPECT_EQ(out.name, "Test Den");
  EXPECT_EQ(out.level, "arena");

  a.name = std::string(200, 'n');
  a.level = std::string(kMaxDiscoveryLevelBytes - 1, 'l') + "\xC3\xA9";  // split by the cut
  const std::vector<uint8_t> longest = BuildDiscoveryAnswer(a);
  EXPECT_LE(longest.size(), kDiscoveryPingBytes);
  ASSERT_TRUE(ParseDiscoveryAnswer(longest, &out));
  EXPECT_EQ(out.name, std::string(kMaxDiscoveryNameBytes, 'n'));
  EXPECT_EQ(out.level, std::string(kMaxDiscoveryLevelBytes - 1, 'l'));
  // Truncated and padded answers are refused.
  for (size_t n = 0; n < longest.size(); ++n)
    EXPECT_FALSE(ParseDiscoveryAnswer(std::span(longest.data(), n), &out)) << n;
  std::vector<uint8_t> padded = BuildDiscoveryAnswer(a);
  padded.push_back(0);
  EXPECT_FALSE(ParseDiscoveryAnswer(padded, &out));
}

TEST(Discovery, ResponderAnswersPingsWithinItsLimits) {
  RateLimiter::Limits limits;
  limits.rate_per_s = 2.0;
  limits.burst = 5.0;
  limits.global_rate_per_s = 16.0;
  limits.global_burst = 8.0;
  DiscoveryResponder responder(7, 2, limits);
  int info_calls = 0;
  auto info = [&] {
    ++info_calls;
    return SampleInfo();
  };
  std::vector<uint8_t> reply;
  responder.Handle(std::vector<uint8_t>(kDiscoveryPingBytes, 0), 1, 0.0, info, &reply);
  EXPECT_TRUE(reply.empty());
  EXPECT_EQ(info_calls, 0);

  const std::vector<uint8_t> ping = BuildDiscoveryPing(9);
  responder.Handle(ping, 1, 0.0, info, &reply);
  DiscoveryAnswer out;
  ASSERT_TRUE(ParseDiscoveryAnswer(reply, &out));
  EXPECT_EQ(out.nonce, 9u);
  EXPECT_EQ(out.instance, 7u);
  EXPECT_LE(reply.size(), ping.size());

  int answered = 1;
  for (int i = 0; i < 100; ++i) {
    responder.Handle(ping, 1, 0.001 * i, info, &reply);
    answered += reply.empty() ? 0 : 1;
  }
  EXPECT_EQ(answered, 5);  // one source: its burst
  for (uint32_t host = 2; host < 50; ++host) {
    responder.Handle(ping, host, 0.1, info, &reply);
    answered += reply.empty() ? 0 : 1;
  }
  EXPECT_LE(answered, 8 + 2);  // every source: the shared burst plus 0.1 s of its refill
  EXPECT_EQ(responder.answered(), static_cast<uint64_t>(answered));
}

}  // namespace
}  // namespace howl
