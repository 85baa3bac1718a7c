#include "common/net/snapshot_codec.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/net/bit_stream_serialize.hpp"
#include "common/world/level.hpp"

namespace howl {
namespace {

constexpr int kFieldPos = 0;
constexpr int kFieldVel = 1;
constexpr int kFieldYaw = 2;
constexpr int kFieldAim = 3;
constexpr int kFieldScore = 4;
constexpr int kFieldNormal = 5;  // own player only

const EntityState kZeroEntity{};

const EntityState* FindEntity(const SnapshotFrame* frame, uint8_t id) {
  if (frame == nullptr) return nullptr;
  for (const EntityState& e : frame->entities) {
    if (e.id == id) return &e;
  }
  return nullptr;
}

// Where the baseline's velocity would have carried it after `age_ticks`, in position units.
// May be far outside int16 for a hostile age; callers check with FitsInt16.
int64_t PredictCoord(int16_t pos, int16_t vel, uint32_t age_ticks, int tick_rate) {
  const int64_t moved = static_cast<int64_t>(vel) * static_cast<int64_t>(age_ticks) / tick_rate;
  return static_cast<int64_t>(pos) + moved;
}

bool FitsInt16(int64_t v) {
  return v >= std::numeric_limits<int16_t>::min() && v <= std::numeric_limits<int16_t>::max();
}

// The aim point carried along by the player's own motion since the baseline (players mostly
// aim where they look, and their view moves with them). Aim units are 1/kAimScale m, positions
// 1/kCoordScale m.
void CarriedAim(const EntityState& base, const int16_t pos[3], int32_t out[3]) {
  for (int i = 0; i < 3; ++i) {
    out[i] = static_cast<int32_t>(base.aim[i]) +
             (static_cast<int32_t>(pos[i]) - base.pos[i]) / kCoordPerAimStep;
  }
}

const TargetSnap kZeroTarget{};

// What target i is encoded against: its rail position when predicted, else the baseline's.
const TargetSnap& TargetBase(const SnapshotFrame* baseline, std::span<const TargetSnap> rails,
                             size_t i) {
  if (i < rails.size()) return rails[i];
  if (baseline != nullptr && i < baseline->targets.size()) return baseline->targets[i];
  return kZeroTarget;
}

bool SameVec(const int16_t a[3], const int16_t b[3]) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

}  // namespace

int16_t QuantizeAim(float metres) {
  if (!std::isfinite(metres)) return 0;
  const float q = std::fmax(-32767.0f, std::fmin(32767.0f, std::round(metres * kAimScale)));
  return static_cast<int16_t>(q);
}
float DequantizeAim(int16_t q) {
  return static_cast<float>(q) / kAimScale;
}

int16_t QuantizeNormal(float c) {
  if (!std::isfinite(c)) return 0;
  return static_cast<int16_t>(std::lround(std::fmax(-1.0f, std::fmin(1.0f, c)) * 32767.0f));
}
float DequantizeNormal(int16_t q) {
  return static_cast<float>(q) / 32767.0f;
}

void PredictTargets(const Level& level, uint32_t tick, int tick_rate,
                    std::vector<TargetSnap>* out) {
  out->resize(level.targets.size());
  const double time_s = static_cast<double>(tick) / std::max(tick_rate, 1);
  for (size_t i = 0; i < level.targets.size(); ++i) {
    const glm::vec3 p = TargetPositionAt(level.targets[i], time_s);
    for (int k = 0; k < 3; ++k)
      (*out)[i].pos[k] = QuantizeCoord(p[k]);
  }
}

namespace {

// The frame's header: input ack, round, phase and the active-target mask.
template <class S>
bool SerializeHeader(S& s, SnapshotFrame& f, const SnapshotFrame* baseline) {
  constexpr bool kReading = S::kReading;
  if (!SerializeWrappingDelta(s, f.last_input, baseline ? baseline->last_input : 0u)) return false;
  if (!SerializeDelta(s, f.round, baseline ? baseline->round : 0, 0, 0xFFFF)) return false;
  bool intermission = f.phase == RoundPhase::kIntermission;
  if (!s.Bool(intermission)) return false;
  if (kReading) f.phase = intermission ? RoundPhase::kIntermission : RoundPhase::kPlaying;
  if (intermission && !SerializeBits(s, f.phase_ms_left, 16)) return false;
  bool mask_changed = baseline == nullptr || baseline->active_targets != f.active_targets;
  if (!s.Bool(mask_changed)) return false;
  if (mask_changed) {
    if (!s.Bits(f.active_targets, 32)) return false;
  } else if (kReading) {
    if (baseline == nullptr) return false;
    f.active_targets = baseline->active_targets;
  }
  return true;
}

// One player after the one with id `prev_id` (-1 for the first), against its state in the
// baseline (`age` ticks old; `base_override` instead when given). The recipient's own player
// (id `own_id`) also carries its ground normal.
template <class S>
bool SerializeEntity(S& s, EntityState& e, const SnapshotFrame* baseline, uint32_t age,
                     uint8_t own_id, int prev_id, int tick_rate,
                     const EntityState* base_override = nullptr) {
  constexpr bool kReading = S::kReading;
  // Ids ascend: each is sent as the gap after the previous one.
  int32_t gap = kReading ? 0 : e.id - prev_id - 1;
  if (!s.Delta(gap)) return false;
  if (kReading) {
    if (gap < 0 || gap > kMaxEntityId || prev_id + 1 + gap > kMaxEntityId) return false;
    e.id = static_cast<uint8_t>(prev_id + 1 + gap);
  }
  const bool own = e.id == own_id;
  const EntityState* found = base_override != nullptr ? base_override : FindEntity(baseline, e.id);
  const EntityState& base = found != nullptr ? *found : kZeroEntity;
  const uint32_t base_age = found != nullptr ? age : 0;
  // Positions against where the baseline's velocity carried them.
  int16_t predicted[3];
  for (int i = 0; i < 3; ++i) {
    const int64_t p = PredictCoord(base.pos[i], base.vel[i], base_age, tick_rate);
    predicted[i] = static_cast<int16_t>(FitsInt16(p) ? p : base.pos[i]);
  }
  uint32_t mask = 0;
  if (!kReading) {
    if (!SameVec(e.pos, predicted)) mask |= 1u << kFieldPos;
    if (!SameVec(e.vel, base.vel)) mask |= 1u << kFieldVel;
    if (e.yaw != base.yaw) mask |= 1u << kFieldYaw;
    if (!SameVec(e.aim, base.aim)) mask |= 1u << kFieldAim;
    if (e.score != base.score || e.round_score != base.round_score) mask |= 1u << kFieldScore;
    if (own && !SameVec(e.normal, base.normal)) mask |= 1u << kFieldNormal;
  }
  if (!s.Bits(mask, own ? 6 : 5)) return false;
  uint8_t flags = e.flags & kSnapFlags;
  if (!SerializeBits(s, flags, 2)) return false;
  if (kReading) {
    const uint8_t id = e.id;
    e = base;
    e.id = id;
    e.flags = flags;
    for (int i = 0; i < 3; ++i)
      e.pos[i] = predicted[i];
  }
  if ((mask & (1u << kFieldPos)) && !SerializeDeltaVec(s, e.pos, predicted)) return false;
  if ((mask & (1u << kFieldVel)) && !SerializeDeltaVec(s, e.vel, base.vel)) return false;
  if ((mask & (1u << kFieldYaw)) && !SerializeWrappingDelta(s, e.yaw, base.yaw)) return false;
  if (mask & (1u << kFieldAim)) {
    // Against the baseline aim or the aim carried along with the player, whichever is cheaper.
    int32_t carried[3];
    CarriedAim(base, e.pos, carried);
    bool use_carried = false;
    if (!kReading) {
      int plain_bits = 0, carried_bits = 0;
      for (int i = 0; i < 3; ++i) {
        plain_bits += DeltaCodeBits(static_cast<int32_t>(e.aim[i]) - base.aim[i]);
        carried_bits += DeltaCodeBits(static_cast<int32_t>(e.aim[i]) - carried[i]);
      }
      use_carried = carried_bits < plain_bits;
    }
    if (!s.Bool(use_carried)) return false;
    if (use_carried ? !SerializeDeltaVec(s, e.aim, carried)
                    : !SerializeDeltaVec(s, e.aim, base.aim)) {
      return false;
    }
  }
  if (mask & (1u << kFieldScore)) {
    if (!SerializeDelta(s, e.score, base.score, 0, 0xFFFF) ||
        !SerializeDelta(s, e.round_score, base.round_score, 0, 0xFFFF)) {
      return false;
    }
  }
  if ((mask & (1u << kFieldNormal)) && !SerializeDeltaVec(s, e.normal, base.normal)) return false;
  return true;
}

template <class S>
bool SerializeTargets(S& s, SnapshotFrame& f, const SnapshotFrame* baseline,
                      std::span<const TargetSnap> rails) {
  constexpr bool kReading = S::kReading;
  uint32_t targets = static_cast<uint32_t>(f.targets.size());
  if (!s.Bits(targets, 6)) return false;
  if (kReading) {
    if (targets > kMaxTargets) return false;
    f.targets.resize(targets);
  }
  for (size_t i = 0; i < targets; ++i) {
    // Against the rail position when predicted, else the baseline's.
    const TargetSnap& base = TargetBase(baseline, rails, i);
    bool changed = !SameVec(f.targets[i].pos, base.pos);
    if (!s.Bool(changed)) return false;
    if (kReading) f.targets[i] = base;
    if (changed && !SerializeDeltaVec(s, f.targets[i].pos, base.pos)) return false;
  }
  return true;
}

constexpr int kEntityCountBits = 7;

// The whole frame, once for writing, reading and measuring. Reading fills `f` (whose tick the
// caller has set) from the baseline and the stream.
template <class S>
bool SerializeFrame(S& s, SnapshotFrame& f, const SnapshotFrame* baseline, uint8_t own_id,
                    int tick_rate, std::span<const TargetSnap> rails) {
  if (!SerializeHeader(s, f, baseline)) return false;
  uint32_t count = static_cast<uint32_t>(f.entities.size());
  if (!s.Bits(count, kEntityCountBits)) return false;
  if (S::kReading) {
    if (count > kMaxPlayers) return false;
    f.entities.resize(count);
  }
  const uint32_t age = baseline != nullptr ? f.tick - baseline->tick : 0;
  int prev_id = -1;
  for (EntityState& e : f.entities) {
    if (!SerializeEntity(s, e, baseline, age, own_id, prev_id, tick_rate)) return false;
    prev_id = e.id;
  }
  return SerializeTargets(s, f, baseline, rails);
}

}  // namespace

void EncodeSnapshotFrame(const SnapshotFrame& frame, const SnapshotFrame* baseline, uint8_t own_id,
                         int tick_rate, std::vector<uint8_t>* payload,
                         std::span<const TargetSnap> rail_prediction) {
  WriteBitStream s(payload);
  SnapshotFrame copy = frame;  // the writer reads the fields through the same references
  SerializeFrame(s, copy, baseline, own_id, tick_rate, rail_prediction);
}

size_t MeasureSnapshotFrame(const SnapshotFrame& frame, const SnapshotFrame* baseline,
                            uint8_t own_id, int tick_rate,
                            std::span<const TargetSnap> rail_prediction) {
  MeasureBitStream s;
  SnapshotFrame copy = frame;
  SerializeFrame(s, copy, baseline, own_id, tick_rate, rail_prediction);
  return s.BitCount();
}

namespace {

// The scalar fields of `from`, without its players and targets.
void CopyHeader(const SnapshotFrame& from, uint32_t last_input, SnapshotFrame* to) {
  to->tick = from.tick;
  to->last_input = last_input;
  to->round = from.round;
  to->phase = from.phase;
  to->phase_ms_left = from.phase_ms_left;
  to->active_targets = from.active_targets;
}

// No player has this id, so every player is encoded as another's.
constexpr uint8_t kNobody = 0xFF;
static_assert(kNobody > kMaxEntityId);

}  // namespace

void SnapshotFanout::Begin(const SnapshotFrame& world, int tick_rate,
                           std::span<const TargetSnap> rail_prediction) {
  world_ = &world;
  tick_rate_ = tick_rate;
  rails_ = rail_prediction;
  shared_used_ = 0;
}

const SnapshotFanout::Shared& SnapshotFanout::SharedFor(const SnapshotFrame* baseline) {
  for (size_t i = 0; i < shared_used_; ++i) {
    if (shared_[i].baseline == baseline) return shared_[i];
  }
  if (shared_used_ == shared_.size()) shared_.emplace_back();
  Shared& sh = shared_[shared_used_++];
  sh.baseline = baseline;
  sh.entity_begin.clear();
  WriteBitStream s(&sh.bits);
  const uint32_t age = baseline != nullptr ? world_->tick - baseline->tick : 0;
  int prev_id = -1;
  for (const EntityState& entity : world_->entities) {
    sh.entity_begin.push_back(s.Writer().BitCount());
    EntityState e = entity;
    SerializeEntity(s, e, baseline, age, kNobody, prev_id, tick_rate_);
    prev_id = e.id;
  }
  sh.entity_begin.push_back(s.Writer().BitCount());
  SnapshotFrame& targets_only = header_;  // SerializeTargets reads only the targets
  targets_only.targets = world_->targets;
  SerializeTargets(s, targets_only, baseline, rails_);
  sh.bit_count = s.Writer().BitCount();
  return sh;
}

void SnapshotFanout::Encode(uint8_t own_id, const RecipientState& self,
                            const SnapshotFrame* baseline, const RecipientState& baseline_self,
                            std::vector<uint8_t>* payload) {
  const Shared& sh = SharedFor(baseline);
  WriteBitStream s(payload);
  CopyHeader(*world_, self.last_input, &header_);
  const SnapshotFrame* header_base = nullptr;
  if (baseline != nullptr) {
    CopyHeader(*baseline, baseline_self.last_input, &baseline_header_);
    header_base = &baseline_header_;
  }
  SerializeHeader(s, header_, header_base);
  uint32_t count = static_cast<uint32_t>(world_->entities.size());
  s.Bits(count, kEntityCountBits);
  const std::vector<EntityState>& entities = world_->entities;
  size_t own = entities.size();
  for (size_t i = 0; i < entities.size(); ++i) {
    if (entities[i].id == own_id) own = i;
  }
  if (own == entities.size()) {
    s.Writer().AppendBits(sh.bits, 0, sh.bit_count);
    return;
  }
  s.Writer().AppendBits(sh.bits, 0, sh.entity_begin[own]);
  EntityState e = entities[own];
  std::copy(self.own_normal, self.own_normal + 3, e.normal);
  const EntityState* found = FindEntity(baseline, own_id);
  EntityState base;
  if (found != nullptr) {
    base = *found;
    std::copy(baseline_self.own_normal, baseline_self.own_normal + 3, base.normal);
  }
  const uint32_t age = baseline != nullptr ? world_->tick - baseline->tick : 0;
  const int prev_id = own > 0 ? entities[own - 1].id : -1;
  SerializeEntity(s, e, baseline, age, own_id, prev_id, tick_rate_,
                  found != nullptr ? &base : nullptr);
  s.Writer().AppendBits(sh.bits, sh.entity_begin[own + 1], sh.bit_count);
}

namespace {

// `newer`'s players carried back `gap` ticks along their velocity: where each older position
// is predicted, so a player walking straight costs a few bits per history frame.
void BackPredict(const SnapshotFrame& newer, uint32_t gap, int tick_rate, SnapshotFrame* out) {
  out->tick = newer.tick - gap;
  out->entities = newer.entities;
  for (EntityState& e : out->entities) {
    for (int i = 0; i < 3; ++i) {
      const int64_t p = e.pos[i] - (static_cast<int64_t>(e.vel[i]) * gap) / tick_rate;
      if (FitsInt16(p)) e.pos[i] = static_cast<int16_t>(p);
    }
  }
}

constexpr int kHistoryCountBits = 2;
static_assert(kMaxHistoryFrames < (1u << kHistoryCountBits));

template <class S>
bool SerializeHistory(S& s, const SnapshotFrame& current, std::vector<SnapshotFrame>& older,
                      int tick_rate) {
  uint32_t count = static_cast<uint32_t>(older.size());
  if (!s.Bits(count, kHistoryCountBits)) return false;
  if (S::kReading) {
    if (count > kMaxHistoryFrames) return false;
    older.resize(count);
  }
  SnapshotFrame base;
  const SnapshotFrame* newer = &current;
  for (SnapshotFrame& f : older) {
    int32_t gap = S::kReading ? 0 : static_cast<int32_t>(newer->tick - f.tick);
    if (!s.Delta(gap)) return false;
    if (gap < 1 || static_cast<uint32_t>(gap) > newer->tick) return false;
    BackPredict(*newer, static_cast<uint32_t>(gap), tick_rate, &base);
    if (S::kReading) f.tick = base.tick;
    uint32_t entities = static_cast<uint32_t>(f.entities.size());
    if (!s.Bits(entities, kEntityCountBits)) return false;
    if (S::kReading) {
      if (entities > kMaxPlayers) return false;
      f.entities.resize(entities);
    }
    int prev_id = -1;
    for (EntityState& e : f.entities) {
      if (!SerializeEntity(s, e, &base, 0, kNobody, prev_id, tick_rate)) return false;
      prev_id = e.id;
    }
    newer = &f;
  }
  return true;
}

}  // namespace

void EncodeSnapshotHistory(const SnapshotFrame& current, std::span<const SnapshotFrame> older,
                           int tick_rate, std::vector<uint8_t>* out) {
  WriteBitStream s(out);
  std::vector<SnapshotFrame> copy(older.begin(),
                                  older.begin() + std::min(older.size(), kMaxHistoryFrames));
  SerializeHistory(s, current, copy, tick_rate);
}

bool DecodeSnapshotHistory(std::span<const uint8_t> bytes, const SnapshotFrame& current,
                           int tick_rate, std::vector<SnapshotFrame>* older, const char** error) {
  *error = "corrupt snapshot history";
  older->clear();
  if (bytes.empty()) return true;  // a server that keeps none
  if (tick_rate <= 0) return false;
  ReadBitStream s(bytes);
  std::vector<SnapshotFrame> frames;
  if (!SerializeHistory(s, current, frames, tick_rate) || !s.AtEnd()) return false;
  *older = std::move(frames);
  return true;
}

bool DecodeSnapshotFrame(std::span<const uint8_t> payload, uint32_t tick,
                         const SnapshotFrame* baseline, uint8_t own_id, int tick_rate,
                         SnapshotFrame* out, const char** error,
                         std::span<const TargetSnap> rail_prediction) {
  *error = "corrupt snapshot";
  if (tick_rate <= 0) return false;
  ReadBitStream s(payload);
  SnapshotFrame f;
  f.tick = tick;
  if (!SerializeFrame(s, f, baseline, own_id, tick_rate, rail_prediction)) return false;
  if (!s.AtEnd()) {
    *error = "trailing snapshot bits";
    return false;
  }
  *out = std::move(f);
  return true;
}

}  // namespace howl
