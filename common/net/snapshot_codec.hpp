// Snapshot compression: quantized world state, delta-encoded against the last snapshot the client
// acknowledged (as Quake 3 does), sending only fields that changed. Positions are predicted from
// the baseline's velocity, so a player walking straight costs a few bits.
//
// One serialize function (SerializeFrame, in the .cpp) writes, reads and measures a frame, so
// the encoder and decoder cannot disagree. The decoder is bounded and rejects garbage: counts are
// capped, ids must ascend, every value must fit its field, and the payload must end exactly (up
// to byte padding).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "common/net/protocol.hpp"

namespace howl {

struct Level;

// One player, quantized: positions and velocities in 1/kCoordScale m (m/s) steps (QuantizeCoord),
// aim in 1/kAimScale m steps (QuantizeAim), yaw in 1/65536 turns, ground normal in 1/32767 steps.
struct EntityState {
  uint8_t id = 0;
  int16_t pos[3] = {0, 0, 0};
  int16_t vel[3] = {0, 0, 0};
  int16_t normal[3] = {0, 32767, 0};  // only sent for the recipient's own player
  uint16_t yaw = 0;
  int16_t aim[3] = {0, 0, 0};
  uint8_t flags = 0;  // kSnapGrounded, kSnapSpawnParity
  uint16_t score = 0;
  uint16_t round_score = 0;
  bool operator==(const EntityState&) const = default;
};

struct SnapshotFrame {
  uint32_t tick = 0;
  uint32_t last_input = 0;  // the recipient's last simulated input sequence
  uint16_t round = 0;
  RoundPhase phase = RoundPhase::kPlaying;
  uint16_t phase_ms_left = 0;
  uint32_t active_targets = 0;
  std::vector<EntityState> entities;  // ascending id
  std::vector<TargetSnap> targets;
  bool operator==(const SnapshotFrame&) const = default;
};

constexpr uint8_t kMaxEntityId = 127;
// Aim points travel in 1/kAimScale m steps: coarser than positions, since they lie far away.
constexpr float kAimScale = 32.0f;
constexpr int32_t kCoordPerAimStep = static_cast<int32_t>(kCoordScale / kAimScale);
static_assert(kCoordScale / kAimScale == static_cast<float>(kCoordPerAimStep));

// Encodes `frame` for the client whose player is `own_id`, against `baseline` (nullptr: full).
// `tick_rate` converts the baseline's velocity into the predicted position. Targets are encoded
// against `rail_prediction` (where the level's rails put them at this tick, PredictTargets) when
// given, so targets that follow their rails cost one bit each; both sides must agree on it.
void EncodeSnapshotFrame(const SnapshotFrame& frame, const SnapshotFrame* baseline, uint8_t own_id,
                         int tick_rate, std::vector<uint8_t>* payload,
                         std::span<const TargetSnap> rail_prediction = {});

// What a snapshot carries for its recipient alone: its input ack and its own player's ground
// normal (every other player's normal is sent as the default).
struct RecipientState {
  uint32_t last_input = 0;
  int16_t own_normal[3] = {0, 32767, 0};
};

// Encodes one world frame (every ground normal at its default) for many recipients, byte for
// byte as EncodeSnapshotFrame encodes each recipient's own frame. What recipients with the same
// baseline share, the other players and the targets, is encoded once per baseline and copied as
// bits; only the header and the recipient's own player are encoded per recipient. Buffers are
// reused from one snapshot to the next.
class SnapshotFanout {
 public:
  // `world` and `rail_prediction` must outlive the Encode calls that follow.
  void Begin(const SnapshotFrame& world, int tick_rate,
             std::span<const TargetSnap> rail_prediction = {});
  // `baseline` is a world frame this recipient acknowledged, with `baseline_self` as it was
  // then; nullptr for a full snapshot.
  void Encode(uint8_t own_id, const RecipientState& self, const SnapshotFrame* baseline,
              const RecipientState& baseline_self, std::vector<uint8_t>* payload);

 private:
  // Every player (as seen by others) and the targets, against one baseline.
  struct Shared {
    const SnapshotFrame* baseline = nullptr;
    std::vector<uint8_t> bits;
    std::vector<size_t> entity_begin;  // bit offset of player i; [size] = start of the targets
    size_t bit_count = 0;
  };
  const Shared& SharedFor(const SnapshotFrame* baseline);

  const SnapshotFrame* world_ = nullptr;
  int tick_rate_ = 0;
  std::span<const TargetSnap> rails_;
  std::vector<Shared> shared_;
  size_t shared_used_ = 0;
  SnapshotFrame header_;           // the world's scalar fields with the recipient's ack
  SnapshotFrame baseline_header_;  // the same for the baseline
};

// Bits EncodeSnapshotFrame would write, without writing them.
size_t MeasureSnapshotFrame(const SnapshotFrame& frame, const SnapshotFrame* baseline,
                            uint8_t own_id, int tick_rate,
                            std::span<const TargetSnap> rail_prediction = {});

// Inverse of EncodeSnapshotFrame; `tick` is the snapshot's tick from the message header.
bool DecodeSnapshotFrame(std::span<const uint8_t> payload, uint32_t tick,
                         const SnapshotFrame* baseline, uint8_t own_id, int tick_rate,
                         SnapshotFrame* out, const char** error,
                         std::span<const TargetSnap> rail_prediction = {});

// Snapshot history: the players at the world's previous snapshot ticks, newest first, so a
// client that lost a snapshot still has every tick's state (the animation advances from
// them, and must see what every other client sees). Each older frame is encoded against the
// one after it, carried back along its velocities. Only players (without ground normals) are
// kept; the other fields stay at their defaults.
constexpr size_t kMaxHistoryFrames = 3;
// Encodes at most kMaxHistoryFrames of `older` (ticks below current.tick, descending).
void EncodeSnapshotHistory(const SnapshotFrame& current, std::span<const SnapshotFrame> older,
                           int tick_rate, std::vector<uint8_t>* out);
// Inverse of EncodeSnapshotHistory against the decoded `current`; empty bytes are no history.
bool DecodeSnapshotHistory(std::span<const uint8_t> bytes, const SnapshotFrame& current,
                           int tick_rate, std::vector<SnapshotFrame>* older, const char** error);

// The level's targets where their rails put them at `tick`, quantized.
void PredictTargets(const Level& level, uint32_t tick, int tick_rate, std::vector<TargetSnap>* out);

int16_t QuantizeAim(float metres);
float DequantizeAim(int16_t q);
int16_t QuantizeNormal(float component);
float DequantizeNormal(int16_t q);

}  // namespace howl
