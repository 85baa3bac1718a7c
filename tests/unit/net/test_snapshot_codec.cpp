#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>
#include <vector>

#include "common/net/bitstream.hpp"
#include "common/net/snapshot_codec.hpp"

namespace howl {
namespace {

SnapshotFrame MakeFrame(uint32_t tick, size_t players, uint32_t seed) {
  std::mt19937 rng(seed);
  SnapshotFrame f;
  f.tick = tick;
  f.last_input = tick * 2 + 5;
  f.round = 2;
  f.active_targets = 0x15;
  for (size_t i = 0; i < players; ++i) {
    EntityState e;
    e.id = static_cast<uint8_t>(i * 2 + 1);
    for (int k = 0; k < 3; ++k) {
      e.pos[k] = static_cast<int16_t>(rng() % 20000) - 10000;
      e.vel[k] = static_cast<int16_t>(rng() % 2000) - 1000;
      e.aim[k] = static_cast<int16_t>(rng() % 4000) - 2000;
    }
    e.yaw = static_cast<uint16_t>(rng());
    e.flags = rng() % 2;
    e.score = static_cast<uint16_t>(rng() % 50);
    f.entities.push_back(e);
  }
  for (int t = 0; t < 10; ++t) {
    TargetSnap ts;
    ts.pos[0] = static_cast<int16_t>(t * 300);
    ts.pos[1] = 400;
    f.targets.push_back(ts);
  }
  return f;
}

// Moves every entity along its velocity for `ticks`, as the server's simulation would.
SnapshotFrame Advance(const SnapshotFrame& base, uint32_t ticks, int tick_rate) {
  SnapshotFrame f = base;
  f.tick += ticks;
  f.last_input += ticks;
  for (EntityState& e : f.entities) {
    for (int k = 0; k < 3; ++k) {
      e.pos[k] = static_cast<int16_t>(e.pos[k] + e.vel[k] * static_cast<int>(ticks) / tick_rate);
    }
  }
  f.targets[3].pos[0] += 40;
  return f;
}

SnapshotFrame RoundTrip(const SnapshotFrame& f, const SnapshotFrame* base, uint8_t own,
                        size_t* bytes = nullptr) {
  std::vector<uint8_t> payload;
  EncodeSnapshotFrame(f, base, own, 60, &payload);
  if (bytes) *bytes = payload.size();
  SnapshotFrame out;
  const char* error = nullptr;
  EXPECT_TRUE(DecodeSnapshotFrame(payload, f.tick, base, own, 60, &out, &error)) << error;
  return out;
}

TEST(BitStream, DeltaClassesRoundTrip) {
  std::vector<uint8_t> bytes;
  BitWriter w(&bytes);
  const int32_t values[] = {0, 1, -1, 31, -32, 32, 1023, -1024, 1024, 40000, -2147483647, 7};
  for (int32_t v : values)
    w.WriteDelta(v);
  w.Write(0x5, 3);
  BitReader r(bytes);
  for (int32_t v : values) {
    int32_t got = 0;
    ASSERT_TRUE(r.ReadDelta(&got));
    EXPECT_EQ(got, v);
  }
  uint32_t tail = 0;
  ASSERT_TRUE(r.Read(3, &tail));
  EXPECT_EQ(tail, 5u);
  EXPECT_TRUE(r.AtEnd());
  EXPECT_FALSE(r.Read(9, &tail));
}

TEST(SnapshotCodec, FullRoundTrip) {
  const SnapshotFrame f = MakeFrame(100, 16, 1);
  EXPECT_EQ(RoundTrip(f, nullptr, 3), f);
}

TEST(SnapshotCodec, DeltaRoundTripAndSize) {
  const SnapshotFrame base = MakeFrame(100, 16, 2);
  const SnapshotFrame next = Advance(base, 6, 60);
  size_t full_bytes = 0, delta_bytes = 0;
  RoundTrip(next, nullptr, 5, &full_bytes);
  EXPECT_EQ(RoundTrip(next, &base, 5, &delta_bytes), next);
  // Players moving at constant velocity cost a few bits each against a baseline.
  EXPECT_LT(delta_bytes * 4, full_bytes);
  EXPECT_LT(delta_bytes, 40u);
}

TEST(SnapshotCodec, JoinLeaveAndChangedFields) {
  const SnapshotFrame base = MakeFrame(100, 8, 3);
  SnapshotFrame next = Advance(base, 2, 60);
  next.entities.erase(next.entities.begin() + 2);
  EntityState joined;
  joined.id = 100;
  joined.pos[1] = 77;
  next.entities.push_back(joined);
  next.entities[0].yaw += 30000;
  next.entities[1].score += 1;
  next.entities[3].normal[0] = 1200;           // sent only for the own player (id 7)
  next.entities[4].flags ^= kSnapSpawnParity;  // a new player in that slot
  next.phase = RoundPhase::kIntermission;
  next.phase_ms_left = 4321;
  next.active_targets = 0x3FF;
  const SnapshotFrame out = RoundTrip(next, &base, next.entities[3].id);
  EXPECT_EQ(out, next);
}

// The server encodes one world frame for every client through SnapshotFanout; each payload must
// be the bytes EncodeSnapshotFrame gives for that client's own frame (its ack and ground normal
// folded in), whatever mix of baselines the clients hold, joins and leaves included.
TEST(SnapshotFanout, SameBytesAsEncodingEachClientsFrame) {
  std::mt19937 rng(9);
  // World frames, as the server keeps them: every ground normal at its default.
  std::vector<SnapshotFrame> worlds{MakeFrame(100, 12, 5)};
  for (int i = 1; i < 6; ++i) {
    SnapshotFrame next = Advance(worlds.back(), 2, 60);
    next.entities[static_cast<size_t>(i)].yaw += 1000;
    if (i == 3) next.entities.erase(next.entities.begin() + 4);  // a player left
    if (i == 4) {
      EntityState joined;
      joined.id = 120;
      next.entities.push_back(joined);
    }
    worlds.push_back(next);
  }
  const SnapshotFrame& world = worlds.back();
  const std::vector<TargetSnap> rails(world.targets.begin(), world.targets.end());
  SnapshotFanout fanout;
  fanout.Begin(world, 60, rails);
  const auto with_self = [](const SnapshotFrame& w, uint8_t id, const RecipientState& self) {
    SnapshotFrame f = w;
    f.last_input = self.last_input;
    for (EntityState& e : f.entities) {
      if (e.id == id) std::copy(self.own_normal, self.own_normal + 3, e.normal);
    }
    return f;
  };
  int compared = 0;
  for (const EntityState& recipient : worlds[0].entities) {
    // Every older world frame as the baseline, and none (b == the newest frame's index).
    for (size_t b = 0; b < worlds.size(); ++b) {
      const SnapshotFrame* baseline = b + 1 < worlds.size() ? &worlds[b] : nullptr;
      RecipientState self, base_self;
      self.last_input = static_cast<uint32_t>(rng() % 1000);
      base_self.last_input = static_cast<uint32_t>(rng() % 1000);
      self.own_normal[0] = static_cast<int16_t>(rng() % 2000);
      base_self.own_normal[2] = static_cast<int16_t>(rng() % 2000);
      std::vector<uint8_t> shared, expected;
      fanout.Encode(recipient.id, self, baseline, base_self, &shared);
      const SnapshotFrame own = with_self(world, recipient.id, self);
      if (baseline != nullptr) {
        const SnapshotFrame own_base = with_self(*baseline, recipient.id, base_self);
        EncodeSnapshotFrame(own, &own_base, recipient.id, 60, &expected, rails);
      } else {
        EncodeSnapshotFrame(own, nullptr, recipient.id, 60, &expected, rails);
      }
      ASSERT_EQ(shared, expected) << "recipient " << int(recipient.id) << " baseline " << b;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 12 * 6);
}

TEST(BitStream, AppendBitsAtAnyOffset) {
  std::vector<uint8_t> source;
  BitWriter src(&source);
  for (uint32_t i = 0; i < 40; ++i)
    src.Write(i * 2654435761u, static_cast<int>(1 + i % 32));
  for (size_t shift = 0; shift < 9; ++shift) {
    for (size_t begin : {size_t{0}, size_t{3}, size_t{17}, size_t{64}}) {
      const size_t end = src.BitCount() - begin / 2;
      std::vector<uint8_t> appended, expected;
      BitWriter a(&appended), e(&expected);
      a.Write(0x1FF, static_cast<int>(shift));
      e.Write(0x1FF, static_cast<int>(shift));
      a.AppendBits(source, begin, end);
      BitReader r(source);
      uint32_t skip = 0;
      for (size_t k = 0; k < begin; ++k)
        ASSERT_TRUE(r.Read(1, &skip));
      for (size_t k = begin; k < end; ++k) {
        uint32_t bit = 0;
        ASSERT_TRUE(r.Read(1, &bit));
        e.Write(bit, 1);
      }
      // Writing goes on at the bit after the appended ones.
      a.Write(0x5A5, 11);
      e.Write(0x5A5, 11);
      EXPECT_EQ(appended, expected) << shift << " " << begin;
      EXPECT_EQ(a.BitCount(), e.BitCount());
    }
  }
}

TEST(SnapshotCodec, RejectsTruncationAndGarbage) {
  const SnapshotFrame base = MakeFrame(100, 8, 4);
  const SnapshotFrame next = Advance(base, 2, 60);
  std::vector<uint8_t> payload;
  EncodeSnapshotFrame(next, &base, 1, 60, &payload);
  SnapshotFrame out;
  const char* error = nullptr;
  for (size_t len = 0; len < payload.size(); ++len) {
    EXPECT_FALSE(DecodeSnapshotFrame(std::span<const uint8_t>(payload.data(), len), next.tick,
                                     &base, 1, 60, &out, &error));
  }
  std::vector<uint8_t> longer = payload;
  longer.push_back(0xFF);
  EXPECT_FALSE(DecodeSnapshotFrame(longer, next.tick, &base, 1, 60, &out, &error));
  // A delta that leaves the active-target mask unchanged needs its baseline.
  EXPECT_FALSE(DecodeSnapshotFrame(payload, next.tick, nullptr, 1, 60, &out, &error));

  std::mt19937 rng(9);
  for (int i = 0; i < 20000; ++i) {
    std::vector<uint8_t> junk(rng() % 300);
    for (auto& b : junk)
      b = static_cast<uint8_t>(rng());
    SnapshotFrame o;
    if (DecodeSnapshotFrame(junk, 5, &base, 1, 60, &o, &error)) {
      EXPECT_LE(o.entities.size(), kMaxPlayers);
      EXPECT_LE(o.targets.size(), kMaxTargets);
    }
  }
}

TEST(InputCodec, RoundTripAndRejects) {
  std::vector<InputCmd> in(6);
  for (size_t i = 0; i < in.size(); ++i) {
    in[i].sequence = 1000 + static_cast<uint32_t>(i);
    in[i].forward = 127;
    in[i].right = static_cast<int8_t>(i == 3 ? -40 : 0);
    in[i].yaw = static_cast<uint16_t>(65500 + i * 20);
    in[i].aim[0] = static_cast<int16_t>(-300 + static_cast<int>(i) * 7);
    in[i].buttons = i == 4 ? kButtonFire : 0;
    in[i].view_time =
        5000u * kViewTimeScale + static_cast<uint32_t>(i) * kViewTimeScale + (i == 2 ? 77u : 0u);
  }
  std::vector<uint8_t> payload;
  EncodeInputs(in, &payload);
  std::vector<InputCmd> out;
  const char* error = nullptr;
  ASSERT_TRUE(DecodeInputs(payload, &out, &error)) << error;
  EXPECT_EQ(out, in);
  EXPECT_LT(payload.size(), 48u);  // six inputs; the first alone takes 17 bytes
  for (size_t len = 0; len < payload.size(); ++len) {
    EXPECT_FALSE(DecodeInputs(std::span<const uint8_t>(payload.data(), len), &out, &error));
  }
  const std::vector<uint8_t> zero_count = {0x00};
  EXPECT_FALSE(DecodeInputs(zero_count, &out, &error));
}

// A steady turn and sweep (the yaw and the aim point moving on by the same step each tick, as a
// mouse drawn across the screen moves them): from the third input on nothing but the field mask
// is sent, in both directions of the yaw's wrap and near the coordinate range's ends.
TEST(InputCodec, ASteadyTurnCostsItsMaskAlone) {
  auto sweep = [](int yaw_step, int aim_step, int16_t aim_start) {
    std::vector<InputCmd> in(6);
    for (size_t i = 0; i < in.size(); ++i) {
      const int k = static_cast<int>(i);
      in[i].sequence = 77 + static_cast<uint32_t>(i);
      in[i].yaw = static_cast<uint16_t>(65500 + k * yaw_step);
      for (int c = 0; c < 3; ++c)
        in[i].aim[c] = static_cast<int16_t>(aim_start + (c + 1) * k * aim_step);
      in[i].view_time = 9000u * kViewTimeScale + static_cast<uint32_t>(i) * kViewTimeScale;
    }
    return in;
  };
  std::vector<uint8_t> still, steady;
  EncodeInputs(sweep(0, 0, 100), &still);
  for (const auto& [yaw_step, aim_step, aim_start] :
       std::vector<std::tuple<int, int, int16_t>>{{40, 9, 100}, {-40, -9, 100}, {40, 9, 32000}}) {
    const std::vector<InputCmd> in = sweep(yaw_step, aim_step, aim_start);
    EncodeInputs(in, &steady);
    std::vector<InputCmd> out;
    const char* error = nullptr;
    ASSERT_TRUE(DecodeInputs(steady, &out, &error)) << error;
    EXPECT_EQ(out, in);
    // The second input's step, then masks: within 6 bytes of standing still.
    EXPECT_LE(steady.size(), still.size() + 6) << yaw_step << " " << aim_step;
  }
}

}  // namespace
}  // namespace howl
