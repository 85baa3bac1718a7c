#include "client/core/interpolation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/common.hpp>

#include "common/world/level.hpp"

namespace howl {
namespace {

float LerpAngle(float a, float b, float t) {
  constexpr float kPi = std::numbers::pi_v<float>;
  float d = std::fmod(b - a, 2.0f * kPi);
  if (d > kPi) d -= 2.0f * kPi;
  if (d < -kPi) d += 2.0f * kPi;
  return a + d * t;
}

glm::vec3 Dequantize(const int16_t q[3]) {
  return glm::vec3(DequantizeCoord(q[0]), DequantizeCoord(q[1]), DequantizeCoord(q[2]));
}

}  // namespace

void Interpolator::Sample(const InterpolationInput& in, WorldView* view) {
  const std::deque<SnapshotFrame>& frames = *in.frames;
  const double render_tick = in.render_tick;
  const double tick_rate = in.tick_rate;
  // Bracketing snapshots a <= render_tick <= b.
  const SnapshotFrame* a = &frames.front();
  const SnapshotFrame* b = &frames.front();
  double t = 0.0;
  double extrapolate_s = 0.0;
  if (render_tick >= frames.back().tick) {
    a = b = &frames.back();
    extrapolate_s = std::min((render_tick - a->tick) / tick_rate, in.max_extrapolation_s);
    // One underrun per episode of running past the newest snapshot while a remote player is
    // moving in it. When nobody moves the server sends only heartbeats and there is nothing to
    // show between them.
    bool moving = false;
    for (const EntityState& e : a->entities) {
      if (e.id != in.own_id && (e.vel[0] != 0 || e.vel[1] != 0 || e.vel[2] != 0)) moving = true;
    }
    const bool underrun = moving && render_tick > a->tick + 1e-6;
    if (underrun && !in_underrun_) ++underruns_;
    in_underrun_ = underrun;
  } else if (render_tick > frames.front().tick) {
    for (size_t i = 1; i < frames.size(); ++i) {
      if (frames[i].tick >= render_tick) {
        a = &frames[i - 1];
        b = &frames[i];
        break;
      }
    }
    // After a quiet gap (the server skips snapshots when nothing moves) the change happened
    // within the last snapshot interval, so interpolate over that interval only.
    const double interval =
        tick_rate / std::max<double>(in.snapshot_rate > 0 ? in.snapshot_rate : 30, 1);
    const double start = std::max<double>(a->tick, static_cast<double>(b->tick) - interval);
    t = std::clamp((render_tick - start) / std::max(1e-9, b->tick - start), 0.0, 1.0);
    in_underrun_ = false;
  }
  const float tf = static_cast<float>(t);

  for (const EntityState& eb : b->entities) {
    if (eb.id == in.own_id) continue;
    const EntityState* ea = &eb;
    for (const EntityState& candidate : a->entities) {
      // Not across a new placement (another player in the slot): the newer state alone.
      if (candidate.id == eb.id && ((candidate.flags ^ eb.flags) & kSnapSpawnParity) == 0) {
        ea = &candidate;
      }
    }
    PlayerView p;
    p.id = eb.id;
    p.name = "?";
    if (in.names != nullptr) {
      const auto name = in.names->find(eb.id);
      if (name != in.names->end()) p.name = name->second;
    }
    const glm::vec3 vel_b = Dequantize(eb.vel);
    p.position = glm::mix(Dequantize(ea->pos), Dequantize(eb.pos), tf) +
                 vel_b * static_cast<float>(extrapolate_s);
    p.velocity = glm::mix(Dequantize(ea->vel), vel_b, tf);
    p.yaw = LerpAngle(DequantizeYaw(ea->yaw), DequantizeYaw(eb.yaw), tf);
    const glm::vec3 aim_a(DequantizeAim(ea->aim[0]), DequantizeAim(ea->aim[1]),
                          DequantizeAim(ea->aim[2]));
    const glm::vec3 aim_b(DequantizeAim(eb.aim[0]), DequantizeAim(eb.aim[1]),
                          DequantizeAim(eb.aim[2]));
    p.aim_point = glm::mix(aim_a, aim_b, tf);
    p.grounded = (eb.flags & kSnapGrounded) != 0;
    p.spawn_parity = (eb.flags & kSnapSpawnParity) != 0;
    p.score = eb.score;
    p.round_score = eb.round_score;
    view->players.push_back(p);
  }
  const size_t target_count = std::min(a->targets.size(), b->targets.size());
  for (size_t i = 0; i < target_count; ++i) {
    TargetView tv;
    // With the level, rail targets are placed exactly for the view time (snapshots may be a
    // heartbeat apart); without it, interpolated between snapshots.
    if (in.level != nullptr && i < in.level->targets.size()) {
      tv.position = TargetPositionAt(in.level->targets[i], render_tick / tick_rate);
    } else {
      tv.position = glm::mix(Dequantize(a->targets[i].pos), Dequantize(b->targets[i].pos), tf);
    }
    tv.active = ((in.active_targets >> i) & 1u) != 0;
    view->targets.push_back(tv);
  }
}

}  // namespace howl
