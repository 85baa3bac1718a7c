#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/net/protocol.hpp"

namespace howl {
namespace {

Snapshot MakeSnapshot(size_t players) {
  Snapshot s;
  s.server_tick = 1234;
  s.last_input = 77;
  s.round = 3;
  s.phase = RoundPhase::kIntermission;
  s.phase_ms_left = 4200;
  s.active_targets = 0x2A5;
  s.own_position = {1.5f, 0.25f, -3.0f};
  s.own_velocity = {0.1f, -2.0f, 4.0f};
  s.own_grounded = 1;
  for (size_t i = 0; i < players; ++i) {
    PlayerSnap p;
    p.id = static_cast<uint8_t>(i);
    p.pos[0] = static_cast<int16_t>(i * 100);
    p.yaw = static_cast<uint16_t>(i * 999);
    p.score = static_cast<uint16_t>(i);
    s.players.push_back(p);
  }
  s.targets.resize(10);
  s.targets[4].pos[1] = 512;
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
}

TEST(Protocol, SnapshotRoundTrip) {
  const Snapshot in = MakeSnapshot(16);
  const Snapshot out = RoundTrip(in);
  EXPECT_EQ(out.server_tick, 1234u);
  EXPECT_EQ(out.last_input, 77u);
  EXPECT_EQ(out.phase, RoundPhase::kIntermission);
  EXPECT_EQ(out.active_targets, 0x2A5u);
  EXPECT_EQ(out.own_position, in.own_position);
  ASSERT_EQ(out.players.size(), 16u);
  EXPECT_EQ(out.players[7].pos[0], 700);
  EXPECT_EQ(out.players[7].yaw, 7 * 999);
  ASSERT_EQ(out.targets.size(), 10u);
  EXPECT_EQ(out.targets[4].pos[1], 512);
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
  for (uint32_t i = 0; i < kMaxInputsPerPacket; ++i) {
    InputCmd c;
    c.sequence = 10 + i;
    c.forward = -127;
    c.aim_point = {0.5f, 1.0f, 2.0f};
    c.buttons = kButtonFire;
    ip.inputs.push_back(c);
  }
  const InputPacket io = RoundTrip(ip);
  ASSERT_EQ(io.inputs.size(), kMaxInputsPerPacket);
  EXPECT_EQ(io.inputs.back().sequence, 10 + kMaxInputsPerPacket - 1);
  EXPECT_EQ(io.inputs[3].forward, -127);
}

TEST(Protocol, RejectsEveryTruncation) {
  const std::vector<uint8_t> bytes = Encode(MakeSnapshot(8));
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

  // An input packet claiming more inputs than allowed.
  std::vector<uint8_t> input = {static_cast<uint8_t>(MsgType::kInput),
                                static_cast<uint8_t>(kMaxInputsPerPacket + 1)};
  input.resize(2 + (kMaxInputsPerPacket + 1) * 26, 0);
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
