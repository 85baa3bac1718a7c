#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/net/protocol.hpp"

namespace howl {
namespace {

Snapshot MakeSnapshot(size_t payload_bytes) {
  Snapshot s;
  s.server_tick = 1234;
  s.baseline_tick = 1230;
  for (size_t i = 0; i < payload_bytes; ++i)
    s.payload.push_back(static_cast<uint8_t>(i * 7));
  return s;
}

template <class M>
M RoundTrip(const M& in) {
  const std::vector<uint8_t> bytes = Encode(in);
  Message out;
  const char* error = nullptr;
  EXPECT_TRUE(Decode(bytes, &out, &error)) << error;
  EXPECT_TRUE(std::holds_alternative<M>(out));
  return std::get<M>(out);
}

TEST(Protocol, HelloRoundTrip) {
  Hello h;
  h.name = "wolf";
  const Hello out = RoundTrip(h);
  EXPECT_EQ(out.magic, kProtocolMagic);
  EXPECT_EQ(out.version, kProtocolVersion);
  EXPECT_EQ(out.name, "wolf");
  EXPECT_EQ(out.flags, 0);
  h.flags = kHelloBot;
  EXPECT_EQ(RoundTrip(h).flags, kHelloBot);
}

TEST(Protocol, HelloWithUnknownFlagsIsRefused) {
  Hello h;
  h.name = "wolf";
  std::vector<uint8_t> bytes = Encode(h);
  bytes.back() = 0x80;  // the flags byte comes last
  Message out;
  const char* error = nullptr;
  EXPECT_FALSE(Decode(bytes, &out, &error));
  ASSERT_NE(error, nullptr);
}

TEST(Protocol, PingTableRoundTripAndBound) {
  PingTable t;
  t.players = {{3, 48}, {7, 151}};
  const PingTable out = RoundTrip(t);
  ASSERT_EQ(out.players.size(), 2u);
  EXPECT_EQ(out.players[1].id, 7);
  EXPECT_EQ(out.players[1].rtt_ms, 151);
  EXPECT_EQ(ChannelOf(MsgType::kPings), kChannelUnreliable);
  // A count above the player limit is a bad packet, whatever follows it.
  std::vector<uint8_t> bytes = Encode(t);
  bytes[1] = static_cast<uint8_t>(kMaxPlayers + 1);  // after the type byte
  bytes.resize(bytes.size() + 3 * kMaxPlayers);
  Message m;
  const char* error = nullptr;
  EXPECT_FALSE(Decode(bytes, &m, &error));
}

TEST(Protocol, SnapshotRoundTrip) {
  const Snapshot in = MakeSnapshot(300);  // over 255: a two-byte length
  const Snapshot out = RoundTrip(in);
  EXPECT_EQ(out.server_tick, 1234u);
  EXPECT_EQ(out.baseline_tick, 1230u);
  EXPECT_EQ(out.payload, in.payload);
}

TEST(Protocol, WelcomeAndEventsRoundTrip) {
  Welcome w;
  w.player_id = 5;
  w.server_name = "arena night";
  w.level = "arena.gltf";
  w.roster = {{1, "a", 3}, {5, "b", 0}};
  const Welcome wo = RoundTrip(w);
  EXPECT_EQ(wo.server_name, "arena night");
  ASSERT_EQ(wo.roster.size(), 2u);
  EXPECT_EQ(wo.roster[0].score, 3);

  ShotEvent shot;
  shot.shooter = 2;
  shot.origin = {1, 2, 3};
  shot.end = {4, 5, 6};
  shot.hit = HitKind::kTarget;
  shot.hit_index = 9;
  const ShotEvent so = RoundTrip(shot);
  EXPECT_EQ(so.end, shot.end);
  EXPECT_EQ(so.hit, HitKind::kTarget);

  InputPacket ip;
  ip.ack_tick = 99;
  ip.payload = {1, 2, 3, 4};
  const InputPacket io = RoundTrip(ip);
  EXPECT_EQ(io.ack_tick, 99u);
  EXPECT_EQ(io.payload, ip.payload);
}

TEST(Protocol, RejectsEveryTruncation) {
  const std::vector<uint8_t> bytes = Encode(MakeSnapshot(40));
  for (size_t len = 0; len < bytes.size(); ++len) {
    Message out;
    const char* error = nullptr;
    EXPECT_FALSE(Decode(std::span<const uint8_t>(bytes.data(), len), &out, &error))
        << "accepted a " << len << "-byte prefix";
  }
}

TEST(Protocol, RejectsTrailingBytesUnknownTypeAndOversize) {
  std::vector<uint8_t> bytes = Encode(Hello{});
  bytes.push_back(0);
  Message out;
  const char* error = nullptr;
  EXPECT_FALSE(Decode(bytes, &out, &error));
  EXPECT_STREQ(error, "trailing bytes");

  const std::vector<uint8_t> unknown = {200, 1, 2, 3};
  EXPECT_FALSE(Decode(unknown, &out, &error));
  EXPECT_STREQ(error, "unknown message type");

  const std::vector<uint8_t> huge(kMaxPacketBytes + 1, static_cast<uint8_t>(MsgType::kHello));
  EXPECT_FALSE(Decode(huge, &out, &error));
  EXPECT_STREQ(error, "packet too large");
}

TEST(Protocol, RejectsLengthsOverTheirLimitBeforeAllocating) {
  // A Hello claiming a 255-byte name (limit kMaxNameBytes) followed by enough bytes.
  std::vector<uint8_t> bytes = {static_cast<uint8_t>(MsgType::kHello)};
  const std::vector<uint8_t> head = Encode(Hello{});
  bytes.insert(bytes.end(), head.begin() + 1, head.begin() + 5);  // magic + version
  bytes.push_back(255);
  bytes.insert(bytes.end(), 255, 'a');
  Message out;
  const char* error = nullptr;
  EXPECT_FALSE(Decode(bytes, &out, &error));
  EXPECT_STREQ(error, "string too long");

  // An input packet claiming a payload longer than allowed (two-byte length, little endian).
  std::vector<uint8_t> input = {static_cast<uint8_t>(MsgType::kInput), 0, 0, 0, 0};
  const uint16_t claimed = static_cast<uint16_t>(kMaxInputPayloadBytes + 1);
  input.push_back(static_cast<uint8_t>(claimed & 0xFF));
  input.push_back(static_cast<uint8_t>(claimed >> 8));
  input.resize(input.size() + claimed, 0);
  EXPECT_FALSE(Decode(input, &out, &error));
  EXPECT_STREQ(error, "array too long");
}

TEST(Protocol, RejectsInvalidEnumValues) {
  ShotEvent shot;
  std::vector<uint8_t> bytes = Encode(shot);
  bytes[bytes.size() - 2] = 77;  // the HitKind byte
  Message out;
  const char* error = nullptr;
  EXPECT_FALSE(Decode(bytes, &out, &error));
}

TEST(Protocol, GarbageNeverCrashes) {
  std::mt19937 rng(42);
  int accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    std::vector<uint8_t> bytes(rng() % 200);
    for (auto& b : bytes)
      b = static_cast<uint8_t>(rng());
    if (!bytes.empty()) bytes[0] = static_cast<uint8_t>(1 + rng() % 9);
    Message out;
    const char* error = nullptr;
    if (Decode(bytes, &out, &error)) ++accepted;
  }
  // Random bytes almost never form a whole, exact message.
  EXPECT_LT(accepted, 200);
}

TEST(Protocol, Quantization) {
  EXPECT_NEAR(DequantizeCoord(QuantizeCoord(12.3456f)), 12.3456f, 1.0f / 512.0f);
  EXPECT_NEAR(DequantizeCoord(QuantizeCoord(-99.0f)), -99.0f, 1.0f / 512.0f);
  EXPECT_EQ(QuantizeCoord(NAN), 0);
  EXPECT_EQ(QuantizeCoord(1e9f), 32767);
  EXPECT_NEAR(DequantizeYaw(QuantizeYaw(1.0f)), 1.0f, 1e-4f);
  EXPECT_NEAR(DequantizeYaw(QuantizeYaw(-1.0f)), 2.0f * 3.14159265f - 1.0f, 1e-4f);
  EXPECT_EQ(QuantizeAxis(5.0f), 127);
  EXPECT_EQ(QuantizeAxis(-5.0f), -127);
  EXPECT_EQ(QuantizeAxis(NAN), 0);
  EXPECT_FLOAT_EQ(DequantizeAxis(-128), -1.0f);
}

}  // namespace
}  // namespace howl
