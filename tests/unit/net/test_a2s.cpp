#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "common/net/a2s.hpp"
#include "common/net/query_responder.hpp"

namespace howl {
namespace {

std::vector<uint8_t> Bytes(const std::string& s) {
  return std::vector<uint8_t>(s.begin(), s.end());
}

ServerInfo SampleInfo() {
  ServerInfo info;
  info.name = "Test Den";
  info.map = "arena";
  info.version = "2";
  info.players = 2;
  info.max_players = 16;
  info.bots = 1;
  info.game_port = 7777;
  info.player_list = {{0, "wolf", 3, 12.5f, false}, {4, "bot-0", 7, 1.0f, true}};
  info.rules = {{"tick_rate", "60"}, {"round", "3"}};
  return info;
}

constexpr uint64_t kKey0 = 0x0706050403020100ull;
constexpr uint64_t kKey1 = 0x0f0e0d0c0b0a0908ull;

TEST(A2s, SipHashMatchesTheReferenceVector) {
  // The SipHash paper's test vector: key 00..0f, message 00..0e.
  std::vector<uint8_t> message(15);
  for (size_t i = 0; i < message.size(); ++i)
    message[i] = static_cast<uint8_t>(i);
  EXPECT_EQ(SipHash24(kKey0, kKey1, message), 0xa129ca6149be45e5ull);
}

TEST(A2s, ParsesTheThreeRequests) {
  QueryRequest r;
  const std::string info = std::string("\xFF\xFF\xFF\xFFTSource Engine Query", 24) + '\0';
  ASSERT_TRUE(ParseQueryRequest(Bytes(info), &r));
  EXPECT_EQ(r.kind, QueryKind::kInfo);
  EXPECT_FALSE(r.has_challenge);
  ASSERT_TRUE(ParseQueryRequest(Bytes(info + "\x01\x02\x03\x04"), &r));
  EXPECT_TRUE(r.has_challenge);
  EXPECT_EQ(r.challenge, 0x04030201u);
  ASSERT_TRUE(ParseQueryRequest(Bytes(std::string("\xFF\xFF\xFF\xFFU\xFF\xFF\xFF\xFF", 9)), &r));
  EXPECT_EQ(r.kind, QueryKind::kPlayers);
  EXPECT_EQ(r.challenge, kNoChallenge);
  ASSERT_TRUE(ParseQueryRequest(Bytes(std::string("\xFF\xFF\xFF\xFFV\x05\x00\x00\x00", 9)), &r));
  EXPECT_EQ(r.kind, QueryKind::kRules);
  EXPECT_EQ(r.challenge, 5u);
  // The builders make what the parser accepts.
  for (QueryKind kind : {QueryKind::kInfo, QueryKind::kPlayers, QueryKind::kRules}) {
    ASSERT_TRUE(ParseQueryRequest(BuildQueryRequest(kind, 99), &r));
    EXPECT_EQ(r.kind, kind);
    EXPECT_EQ(r.challenge, 99u);
  }
}

TEST(A2s, RefusesShortUnknownAndPaddedRequests) {
  QueryRequest r;
  const std::string info = std::string("\xFF\xFF\xFF\xFFTSource Engine Query", 24) + '\0';
  const std::vector<std::string> bad = {
      "",
      std::string("\xFF\xFF\xFF", 3),
      std::string("\xFF\xFF\xFF\xFF", 4),
      std::string("\xFF\xFF\xFF\xFFW", 5),                       // GETCHALLENGE: answer > request
      std::string("\xFF\xFF\xFF\xFFU", 5),                       // no challenge
      std::string("\xFF\xFF\xFF\xFFU\x01\x02\x03", 8),           // short challenge
      std::string("\xFF\xFF\xFF\xFFV\x01\x02\x03\x04\x05", 10),  // trailing byte
      std::string("\xFF\xFF\xFF\xFFTSource Engine Quer", 23),
      std::string("\xFF\xFF\xFF\xFFTSource Engine QueryX", 25),
      info + "\x01\x02",
      info + "\x01\x02\x03\x04\x05",
      std::string("\xFE\xFF\xFF\xFFU\xFF\xFF\xFF\xFF", 9),  // split header
      std::string("\xFF\xFF\xFF\xFF\x00\x00\x00\x00\x00", 9),
  };
  for (const std::string& b : bad)
    EXPECT_FALSE(ParseQueryRequest(Bytes(b), &r)) << b.size();
}

TEST(A2s, InfoReplyRoundTripsAndHasValvesLayout) {
  const ServerInfo in = SampleInfo();
  const std::vector<uint8_t> reply = BuildInfoReply(in);
  ASSERT_GE(reply.size(), 6u);
  EXPECT_EQ(std::memcmp(reply.data(), "\xFF\xFF\xFF\xFFI\x11Test Den", 14), 0);
  ServerInfo out;
  ASSERT_TRUE(ParseInfoReply(reply, &out));
  EXPECT_EQ(out.name, "Test Den");
  EXPECT_EQ(out.map, "arena");
  EXPECT_EQ(out.folder, "howl");
  EXPECT_EQ(out.game, "howl");
  EXPECT_EQ(out.players, 2);
  EXPECT_EQ(out.max_players, 16);
  EXPECT_EQ(out.bots, 1);
  EXPECT_EQ(out.server_type, 'd');
  EXPECT_EQ(out.environment, 'l');
  EXPECT_EQ(out.version, "2");
  EXPECT_EQ(out.game_port, 7777);
  // Extra data flag 0x80 and the port, little endian, end the reply.
  EXPECT_EQ(reply[reply.size() - 3], 0x80);
  EXPECT_EQ(reply[reply.size() - 2], 7777 & 0xFF);
  EXPECT_EQ(reply[reply.size() - 1], 7777 >> 8);
  // Every truncation fails to parse.
  for (size_t n = 0; n < reply.size(); ++n) {
    if (n == reply.size() - 3) continue;  // without the extra data: a valid older reply
    EXPECT_FALSE(ParseInfoReply(std::span(reply.data(), n), &out)) << n;
  }
}

TEST(A2s, PlayersAndRulesRoundTrip) {
  const ServerInfo in = SampleInfo();
  ServerInfo out;
  ASSERT_TRUE(ParsePlayersReply(BuildPlayersReply(in), &out));
  ASSERT_EQ(out.player_list.size(), 2u);
  EXPECT_EQ(out.player_list[1].index, 4);
  EXPECT_EQ(out.player_list[1].name, "bot-0");
  EXPECT_EQ(out.player_list[1].score, 7);
  EXPECT_FLOAT_EQ(out.player_list[0].duration_s, 12.5f);
  ASSERT_TRUE(ParseRulesReply(BuildRulesReply(in), &out));
  ASSERT_EQ(out.rules.size(), 2u);
  EXPECT_EQ(out.rules[0].first, "tick_rate");
  EXPECT_EQ(out.rules[1].second, "3");
  uint32_t challenge = 0;
  ASSERT_TRUE(ParseChallengeReply(BuildChallengeReply(0xDEADBEEF), &challenge));
  EXPECT_EQ(challenge, 0xDEADBEEFu);
  EXPECT_EQ(BuildChallengeReply(1).size(), 9u);
}

TEST(A2s, RepliesFitOneDatagram) {
  ServerInfo info = SampleInfo();
  info.name = std::string(300, 'n');
  // A two-byte UTF-8 character across the cut: it is left out whole.
  info.map = std::string(kMaxQueryStringBytes - 1, 'm') + "\xC3\xA9";
  info.player_list.clear();
  for (int i = 0; i < 255; ++i)
    info.player_list.push_back({static_cast<uint8_t>(i), std::string(40, 'p'), i, 1.0f, false});
  for (int i = 0; i < 500; ++i)
    info.rules.emplace_back("rule" + std::to_string(i), std::string(30, 'v'));
  const std::vector<uint8_t> i_reply = BuildInfoReply(info);
  const std::vector<uint8_t> p_reply = BuildPlayersReply(info);
  const std::vector<uint8_t> r_reply = BuildRulesReply(info);
  EXPECT_LE(i_reply.size(), kMaxQueryReplyBytes);
  EXPECT_LE(p_reply.size(), kMaxQueryReplyBytes);
  EXPECT_LE(r_reply.size(), kMaxQueryReplyBytes);
  ServerInfo out;
  ASSERT_TRUE(ParseInfoReply(i_reply, &out));
  EXPECT_EQ(out.name, std::string(kMaxQueryStringBytes, 'n'));
  EXPECT_EQ(out.map, std::string(kMaxQueryStringBytes - 1, 'm'));
  // The count says how many made it; the list was cut, not split.
  ASSERT_TRUE(ParsePlayersReply(p_reply, &out));
  EXPECT_GT(out.player_list.size(), 10u);
  EXPECT_LT(out.player_list.size(), 255u);
  EXPECT_EQ(out.player_list.back().name, std::string(40, 'p'));
  ASSERT_TRUE(ParseRulesReply(r_reply, &out));
  EXPECT_GT(out.rules.size(), 10u);
  EXPECT_LT(out.rules.size(), 500u);
}

TEST(A2s, ParsersRefuseLiesAndTrailingBytes) {
  ServerInfo out;
  std::vector<uint8_t> players = BuildPlayersReply(SampleInfo());
  players[5] = 3;  // one more player than follows
  EXPECT_FALSE(ParsePlayersReply(players, &out));
  std::vector<uint8_t> rules = BuildRulesReply(SampleInfo());
  rules[5] = 0xFF;
  rules[6] = 0xFF;
  EXPECT_FALSE(ParseRulesReply(rules, &out));
  std::vector<uint8_t> info = BuildInfoReply(SampleInfo());
  info.push_back(0);
  EXPECT_FALSE(ParseInfoReply(info, &out));
  EXPECT_FALSE(ParseInfoReply(BuildPlayersReply(SampleInfo()), &out));
  uint32_t challenge = 0;
  EXPECT_FALSE(ParseChallengeReply(BuildInfoReply(SampleInfo()), &challenge));
}

TEST(A2s, ChallengesAreBoundToTheAddressAndExpire) {
  const ChallengeIssuer issuer(kKey0, kKey1);
  const uint32_t c = issuer.Issue(0x0100007F, 5000, 100.0);
  EXPECT_NE(c, kNoChallenge);
  EXPECT_TRUE(issuer.Verify(0x0100007F, 5000, c, 100.0));
  EXPECT_TRUE(issuer.Verify(0x0100007F, 5000, c, 100.0 + ChallengeIssuer::kPeriod_s));
  EXPECT_FALSE(issuer.Verify(0x0100007F, 5000, c, 100.0 + 2.0 * ChallengeIssuer::kPeriod_s));
  EXPECT_FALSE(issuer.Verify(0x0200007F, 5000, c, 100.0));
  EXPECT_FALSE(issuer.Verify(0x0100007F, 5001, c, 100.0));
  EXPECT_FALSE(issuer.Verify(0x0100007F, 5000, kNoChallenge, 100.0));
  const ChallengeIssuer other(kKey0 + 1, kKey1);
  EXPECT_FALSE(other.Verify(0x0100007F, 5000, c, 100.0));
}

TEST(A2s, RateLimiterBoundsEachSourceAndTheTotal) {
  RateLimiter::Limits limits;
  limits.rate_per_s = 5.0;
  limits.burst = 10.0;
  limits.global_rate_per_s = 100.0;
  limits.global_burst = 20.0;
  limits.max_sources = 8;
  RateLimiter limiter(limits);
  int allowed = 0;
  for (int i = 0; i < 100; ++i)
    allowed += limiter.Allow(1, 0.0) ? 1 : 0;
  EXPECT_EQ(allowed, 10);
  // 1.1 simulated seconds at 1000 requests per second: the bucket is empty, so only the refill
  // (5.5 tokens) gets through.
  allowed = 0;
  for (int i = 1; i <= 1100; ++i)
    allowed += limiter.Allow(1, i * 0.001) ? 1 : 0;
  EXPECT_EQ(allowed, 5);
  // The shared bucket, full again at 100/s: fresh sources, each with 10 tokens of its own,
  // share its 20.
  allowed = 0;
  for (uint32_t s = 100; s < 107; ++s) {
    for (int i = 0; i < 10; ++i)
      allowed += limiter.Allow(s, 1.1) ? 1 : 0;
  }
  EXPECT_EQ(allowed, 20);
}

TEST(A2s, RateLimiterTableIsBounded) {
  RateLimiter::Limits limits;
  limits.max_sources = 4;
  limits.global_burst = 1e9;
  limits.global_rate_per_s = 1e9;
  RateLimiter limiter(limits);
  for (uint32_t s = 0; s < 4; ++s)
    EXPECT_TRUE(limiter.Allow(s, 0.0));
  // Full: a fifth source waits until the others have been idle long enough to forget.
  EXPECT_FALSE(limiter.Allow(99, 0.5));
  EXPECT_EQ(limiter.Sources(), 4u);
  EXPECT_TRUE(limiter.Allow(99, 0.5 + limits.burst / limits.rate_per_s + 1.0));
  EXPECT_LE(limiter.Sources(), 4u);
}

TEST(A2s, ResponderChallengesThenAnswers) {
  QueryResponder responder(kKey0, kKey1, RateLimiter::Limits{});
  int info_calls = 0;
  auto info = [&] {
    ++info_calls;
    return SampleInfo();
  };
  std::vector<uint8_t> reply;
  // Not a query: ENet's.
  EXPECT_FALSE(responder.Handle(Bytes("\x01\x02\x03\x04\x05"), 1, 2, 0.0, info, &reply));
  // Garbage with the query header: consumed, unanswered.
  EXPECT_TRUE(
      responder.Handle(Bytes(std::string("\xFF\xFF\xFF\xFFZ", 5)), 1, 2, 0.0, info, &reply));
  EXPECT_TRUE(reply.empty());
  EXPECT_EQ(responder.Stats().ignored, 1u);

  const std::vector<uint8_t> request = BuildQueryRequest(QueryKind::kInfo, kNoChallenge);
  ASSERT_TRUE(responder.Handle(request, 1, 2, 0.0, info, &reply));
  uint32_t challenge = 0;
  ASSERT_TRUE(ParseChallengeReply(reply, &challenge));
  EXPECT_LE(reply.size(), request.size());
  EXPECT_EQ(info_calls, 0);

  ASSERT_TRUE(
      responder.Handle(BuildQueryRequest(QueryKind::kInfo, challenge), 1, 2, 0.5, info, &reply));
  ServerInfo out;
  ASSERT_TRUE(ParseInfoReply(reply, &out));
  EXPECT_EQ(out.name, "Test Den");
  ASSERT_TRUE(
      responder.Handle(BuildQueryRequest(QueryKind::kPlayers, challenge), 1, 2, 0.5, info, &reply));
  ASSERT_TRUE(ParsePlayersReply(reply, &out));
  EXPECT_EQ(out.player_list.size(), 2u);
  EXPECT_EQ(info_calls, 2);

  // The same challenge from another address is answered with a challenge, not the data.
  const std::vector<uint8_t> players = BuildQueryRequest(QueryKind::kPlayers, challenge);
  ASSERT_TRUE(responder.Handle(players, 3, 2, 0.5, info, &reply));
  EXPECT_TRUE(ParseChallengeReply(reply, &challenge));
  EXPECT_LE(reply.size(), players.size());
  EXPECT_EQ(info_calls, 2);
}

TEST(A2s, ResponderIsRateLimitedPerSource) {
  RateLimiter::Limits limits;
  limits.rate_per_s = 4.0;
  limits.burst = 8.0;
  QueryResponder responder(kKey0, kKey1, limits);
  auto info = [] { return SampleInfo(); };
  const std::vector<uint8_t> request = BuildQueryRequest(QueryKind::kPlayers, kNoChallenge);
  std::vector<uint8_t> reply;
  int replies = 0;
  for (int i = 0; i < 1000; ++i) {
    ASSERT_TRUE(responder.Handle(request, 7, 9, 0.0001 * i, info, &reply));
    replies += reply.empty() ? 0 : 1;
  }
  EXPECT_EQ(replies, 8);  // the burst; 0.1 s refills less than one more
  EXPECT_EQ(responder.Stats().limited, 992u);
  // Another source is not held back by this one.
  ASSERT_TRUE(responder.Handle(request, 8, 9, 0.1, info, &reply));
  EXPECT_FALSE(reply.empty());
}

}  // namespace
}  // namespace howl
