#include "common/net/snapshot_codec.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/net/bitstream.hpp"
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

void WriteVec(BitWriter& w, const int16_t value[3], const int16_t base[3]) {
  for (int i = 0; i < 3; ++i)
    w.WriteDelta(static_cast<int32_t>(value[i]) - base[i]);
}

bool ReadVec(BitReader& r, const int32_t base[3], int16_t out[3]) {
  for (int i = 0; i < 3; ++i) {
    int32_t d = 0;
    if (!r.ReadDelta(&d)) return false;
    const int64_t v = static_cast<int64_t>(base[i]) + d;
    if (!FitsInt16(v)) return false;
    out[i] = static_cast<int16_t>(v);
  }
  return true;
}

int DeltaBits(int32_t d) {
  if (d == 0) return 1;
  const uint32_t z = (static_cast<uint32_t>(d) << 1) ^ static_cast<uint32_t>(d >> 31);
  return z < (1u << 6) ? 8 : (z < (1u << 11) ? 14 : 35);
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

void EncodeSnapshotFrame(const SnapshotFrame& frame, const SnapshotFrame* baseline, uint8_t own_id,
                         int tick_rate, std::vector<uint8_t>* payload,
                         std::span<const TargetSnap> rail_prediction) {
  BitWriter w(payload);
  const uint32_t age = baseline != nullptr ? frame.tick - baseline->tick : 0;
  w.WriteDelta(static_cast<int32_t>(frame.last_input - (baseline ? baseline->last_input : 0)));
  w.WriteDelta(static_cast<int32_t>(frame.round) - (baseline ? baseline->round : 0));
  w.WriteBool(frame.phase == RoundPhase::kIntermission);
  if (frame.phase == RoundPhase::kIntermission) w.Write(frame.phase_ms_left, 16);
  const bool mask_changed = baseline == nullptr || baseline->active_targets != frame.active_targets;
  w.WriteBool(mask_changed);
  if (mask_changed) w.Write(frame.active_targets, 32);

  w.Write(static_cast<uint32_t>(frame.entities.size()), 7);
  int prev_id = -1;
  for (const EntityState& e : frame.entities) {
    w.WriteDelta(e.id - prev_id - 1);
    prev_id = e.id;
    const EntityState* found = FindEntity(baseline, e.id);
    const EntityState& base = found != nullptr ? *found : kZeroEntity;
    const uint32_t base_age = found != nullptr ? age : 0;
    int16_t predicted[3];
    for (int i = 0; i < 3; ++i) {
      const int64_t p = PredictCoord(base.pos[i], base.vel[i], base_age, tick_rate);
      predicted[i] = static_cast<int16_t>(FitsInt16(p) ? p : base.pos[i]);
    }
    const bool own = e.id == own_id;
    uint32_t mask = 0;
    if (!SameVec(e.pos, predicted)) mask |= 1u << kFieldPos;
    if (!SameVec(e.vel, base.vel)) mask |= 1u << kFieldVel;
    if (e.yaw != base.yaw) mask |= 1u << kFieldYaw;
    if (!SameVec(e.aim, base.aim)) mask |= 1u << kFieldAim;
    if (e.score != base.score || e.round_score != base.round_score) mask |= 1u << kFieldScore;
    if (own && !SameVec(e.normal, base.normal)) mask |= 1u << kFieldNormal;
    w.Write(mask, own ? 6 : 5);
    w.Write(e.flags & kSnapGrounded, 1);
    if (mask & (1u << kFieldPos)) WriteVec(w, e.pos, predicted);
    if (mask & (1u << kFieldVel)) WriteVec(w, e.vel, base.vel);
    if (mask & (1u << kFieldYaw)) w.WriteDelta(static_cast<int16_t>(e.yaw - base.yaw));
    if (mask & (1u << kFieldAim)) {
      // Against the baseline aim or the aim carried along with the player, whichever is cheaper.
      int32_t carried[3];
      CarriedAim(base, e.pos, carried);
      int plain_bits = 0, carried_bits = 0;
      for (int i = 0; i < 3; ++i) {
        plain_bits += DeltaBits(static_cast<int32_t>(e.aim[i]) - base.aim[i]);
        carried_bits += DeltaBits(static_cast<int32_t>(e.aim[i]) - carried[i]);
      }
      const bool use_carried = carried_bits < plain_bits;
      w.WriteBool(use_carried);
      for (int i = 0; i < 3; ++i) {
        w.WriteDelta(static_cast<int32_t>(e.aim[i]) - (use_carried ? carried[i] : base.aim[i]));
      }
    }
    if (mask & (1u << kFieldScore)) {
      w.WriteDelta(static_cast<int32_t>(e.score) - base.score);
      w.WriteDelta(static_cast<int32_t>(e.round_score) - base.round_score);
    }
    if (mask & (1u << kFieldNormal)) WriteVec(w, e.normal, base.normal);
  }

  w.Write(static_cast<uint32_t>(frame.targets.size()), 6);
  for (size_t i = 0; i < frame.targets.size(); ++i) {
    const TargetSnap& base = TargetBase(baseline, rail_prediction, i);
    const bool changed = !SameVec(frame.targets[i].pos, base.pos);
    w.WriteBool(changed);
    if (changed) WriteVec(w, frame.targets[i].pos, base.pos);
  }
}

bool DecodeSnapshotFrame(std::span<const uint8_t> payload, uint32_t tick,
                         const SnapshotFrame* baseline, uint8_t own_id, int tick_rate,
                         SnapshotFrame* out, const char** error,
                         std::span<const TargetSnap> rail_prediction) {
  *error = "corrupt snapshot";
  if (tick_rate <= 0) return false;
  BitReader r(payload);
  SnapshotFrame f;
  f.tick = tick;
  const uint32_t age = baseline != nullptr ? tick - baseline->tick : 0;
  int32_t d = 0;
  if (!r.ReadDelta(&d)) return false;
  f.last_input = (baseline ? baseline->last_input : 0) + static_cast<uint32_t>(d);
  if (!r.ReadDelta(&d)) return false;
  const int64_t round = static_cast<int64_t>(baseline ? baseline->round : 0) + d;
  if (round < 0 || round > 0xFFFF) return false;
  f.round = static_cast<uint16_t>(round);
  bool intermission = false;
  if (!r.ReadBool(&intermission)) return false;
  f.phase = intermission ? RoundPhase::kIntermission : RoundPhase::kPlaying;
  uint32_t v = 0;
  if (intermission) {
    if (!r.Read(16, &v)) return false;
    f.phase_ms_left = static_cast<uint16_t>(v);
  }
  bool mask_changed = false;
  if (!r.ReadBool(&mask_changed)) return false;
  if (mask_changed) {
    if (!r.Read(32, &f.active_targets)) return false;
  } else {
    if (baseline == nullptr) return false;
    f.active_targets = baseline->active_targets;
  }

  uint32_t count = 0;
  if (!r.Read(7, &count) || count > kMaxPlayers) return false;
  f.entities.resize(count);
  int prev_id = -1;
  for (EntityState& e : f.entities) {
    if (!r.ReadDelta(&d) || d < 0 || d > kMaxEntityId) return false;
    const int id = prev_id + 1 + d;
    if (id > kMaxEntityId) return false;
    prev_id = id;
    e.id = static_cast<uint8_t>(id);
    const EntityState* found = FindEntity(baseline, e.id);
    const EntityState& base = found != nullptr ? *found : kZeroEntity;
    const uint32_t base_age = found != nullptr ? age : 0;
    int32_t predicted[3];
    int32_t base_vel[3], base_aim[3], base_normal[3];
    for (int i = 0; i < 3; ++i) {
      const int64_t p = PredictCoord(base.pos[i], base.vel[i], base_age, tick_rate);
      predicted[i] = FitsInt16(p) ? static_cast<int32_t>(p) : base.pos[i];
      base_vel[i] = base.vel[i];
      base_aim[i] = base.aim[i];
      base_normal[i] = base.normal[i];
    }
    const bool own = e.id == own_id;
    uint32_t mask = 0, flags = 0;
    if (!r.Read(own ? 6 : 5, &mask) || !r.Read(1, &flags)) return false;
    e.flags = static_cast<uint8_t>(flags);
    for (int i = 0; i < 3; ++i) {
      e.pos[i] = static_cast<int16_t>(predicted[i]);
      e.vel[i] = base.vel[i];
      e.aim[i] = base.aim[i];
      e.normal[i] = base.normal[i];
    }
    e.yaw = base.yaw;
    e.score = base.score;
    e.round_score = base.round_score;
    if ((mask & (1u << kFieldPos)) && !ReadVec(r, predicted, e.pos)) return false;
    if ((mask & (1u << kFieldVel)) && !ReadVec(r, base_vel, e.vel)) return false;
    if (mask & (1u << kFieldYaw)) {
      if (!r.ReadDelta(&d) || !FitsInt16(d)) return false;
      e.yaw = static_cast<uint16_t>(base.yaw + static_cast<uint16_t>(static_cast<int16_t>(d)));
    }
    if (mask & (1u << kFieldAim)) {
      bool use_carried = false;
      if (!r.ReadBool(&use_carried)) return false;
      int32_t carried[3];
      CarriedAim(base, e.pos, carried);
      if (!ReadVec(r, use_carried ? carried : base_aim, e.aim)) return false;
    }
    if (mask & (1u << kFieldScore)) {
      int32_t ds = 0, dr = 0;
      if (!r.ReadDelta(&ds) || !r.ReadDelta(&dr)) return false;
      const int64_t s = static_cast<int64_t>(base.score) + ds;
      const int64_t rs = static_cast<int64_t>(base.round_score) + dr;
      if (s < 0 || s > 0xFFFF || rs < 0 || rs > 0xFFFF) return false;
      e.score = static_cast<uint16_t>(s);
      e.round_score = static_cast<uint16_t>(rs);
    }
    if ((mask & (1u << kFieldNormal)) && !ReadVec(r, base_normal, e.normal)) return false;
  }

  uint32_t targets = 0;
  if (!r.Read(6, &targets) || targets > kMaxTargets) return false;
  f.targets.resize(targets);
  for (size_t i = 0; i < targets; ++i) {
    const TargetSnap& base = TargetBase(baseline, rail_prediction, i);
    bool changed = false;
    if (!r.ReadBool(&changed)) return false;
    f.targets[i] = base;
    if (changed) {
      const int32_t b[3] = {base.pos[0], base.pos[1], base.pos[2]};
      if (!ReadVec(r, b, f.targets[i].pos)) return false;
    }
  }
  if (!r.AtEnd()) {
    *error = "trailing snapshot bits";
    return false;
  }
  *out = std::move(f);
  return true;
}

}  // namespace howl
