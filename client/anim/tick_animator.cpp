#include "client/anim/tick_animator.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "client/core/session.hpp"
#include "client/rig/scripted_walk.hpp"

namespace howl {

bool AnimateTick(const CharacterRig& rig, const CollisionWorld& world, const PlayerView& v,
                 uint32_t tick, int tick_rate, bool measure, AnimatedPlayer* player,
                 std::vector<Footfall>* landed) {
  const float dt = 1.0f / static_cast<float>(std::max(tick_rate, 1));
  AnimatedPlayer& p = *player;
  CharacterAnimator& anim = p.animator;
  const bool fresh = p.current_world.empty();
  // A new placement in the slot (kSnapSpawnParity) is a teleport however near it lands: the
  // planted feet, the tail and the figures belong to the player that was there before.
  const bool teleported =
      !fresh &&
      (v.spawn_parity != p.spawn_parity ||
       glm::length(v.position - glm::vec3(anim.CharacterToWorld()[3])) > TickAnimator::kTeleport_m);
  p.spawn_parity = v.spawn_parity;
  const bool boundary = tick % TickAnimator::kSyncTicks == 0;
  const bool resync = tick % TickAnimator::ResyncTicks(tick_rate) == 0;
  if (teleported || (!p.synced && boundary) || resync || fresh) {
    // Starting over plants the feet under the body: the same on every client that starts here.
    // A player already shown in place fades to it from the animation it had.
    if (!fresh && !teleported) {
      p.fading = anim;
      p.fade_ticks = 0;
    } else {
      p.fading.reset();
    }
    anim.Reset();
    p.meter.Break();
    if (!p.synced && boundary) p.synced = true;
  }
  AnimateInput in;
  in.root_position = v.position;
  in.yaw = v.yaw;
  in.velocity = v.velocity;
  in.aim_point = v.aim_point;
  in.dt = dt;
  in.world = &world;
  if (!anim.Update(in)) return false;
  if (p.fading && !p.fading->Update(in)) p.fading.reset();
  p.tick = tick;
  p.previous_world = fresh ? std::vector<glm::mat4>(anim.JointWorldMatrices().begin(),
                                                    anim.JointWorldMatrices().end())
                           : std::move(p.current_world);
  p.current_world.assign(anim.JointWorldMatrices().begin(), anim.JointWorldMatrices().end());
  const std::span<const glm::mat4> skin = anim.SkinningMatrices();
  if (fresh)
    p.previous_skin.assign(skin.begin(), skin.end());
  else
    p.previous_skin.swap(p.current_skin);
  if (p.fading) {
    const uint32_t fade = TickAnimator::FadeTicks(tick_rate);
    p.fade_ticks = std::min(p.fade_ticks + 1, fade);
    BlendPoses(p.fading->SkinningMatrices(), skin,
               static_cast<float>(p.fade_ticks) / static_cast<float>(fade), &p.current_skin);
    if (p.fade_ticks == fade) p.fading.reset();
  } else {
    p.current_skin.assign(skin.begin(), skin.end());
  }

  const std::span<const FootState> legs = anim.Feet();
  if (p.landings.size() != legs.size()) p.landings.assign(legs.size(), 0);
  for (size_t i = 0; i < legs.size(); ++i) {
    // A reset zeroes the count; only a count that went up is a landing.
    if (legs[i].landings > p.landings[i] && p.synced && landed != nullptr) {
      landed->push_back({p.id, static_cast<uint8_t>(i), tick, legs[i].position});
    }
    p.landings[i] = legs[i].landings;
  }
  if (!p.synced) return true;
  if (!measure) {
    // A stance that spans unmeasured ticks is not measured as one.
    p.meter.Break();
    return true;
  }
  WalkFrame frame;
  frame.frame = static_cast<int>(tick);
  frame.dt = dt;
  CaptureWalkFrame(rig, anim, in, world, &frame);
  p.meter.Add(frame);
  ++p.ticks;
  return true;
}

uint32_t TickAnimator::ResyncTicks(int tick_rate) {
  const double boundaries = std::round(kResync_s * std::max(tick_rate, 1) / kSyncTicks);
  return kSyncTicks * static_cast<uint32_t>(std::max(boundaries, 1.0));
}

uint32_t TickAnimator::FadeTicks(int tick_rate) {
  return static_cast<uint32_t>(std::max(1.0, std::round(kResyncFade_s * std::max(tick_rate, 1))));
}

TickAnimator::TickAnimator(const CharacterRig* rig, const CollisionWorld* world, TickPlayers which)
    : rig_(rig), world_(world), which_(which) {}

void TickAnimator::Advance(const ClientSession& session, uint32_t up_to_tick) {
  up_to_tick = std::min(up_to_tick, session.NewestSnapshotTick());
  // Far behind the last tick animated: the view went back (a demo seeking back). The view's
  // tick estimate wobbles by a tick or two, which is no reason to start over.
  if (started_ && up_to_tick + kSyncTicks < tick_) {
    players_.clear();
    started_ = false;
  }
  if (started_ && up_to_tick <= tick_) return;
  const int rate = session.TickRate();
  if (!started_ || up_to_tick - tick_ > kMaxCatchUpTicks) {
    // Nothing to carry across a jump: every player starts over at the next sync boundary.
    for (auto& [id, p] : players_)
      p->synced = false;
    tick_ = up_to_tick > 0 ? up_to_tick - 1 : 0;
    started_ = true;
  }
  WorldView view;
  for (uint32_t t = tick_ + 1; t <= up_to_tick; ++t) {
    if (!session.SampleTick(t, &view, which_)) continue;
    Step(view, rate);
  }
  tick_ = up_to_tick;
}

void TickAnimator::Step(const WorldView& view, int tick_rate) {
  const uint32_t tick = static_cast<uint32_t>(view.render_tick);
  for (const PlayerView& v : view.players) {
    auto it = players_.find(v.id);
    if (it != players_.end() && !it->second->current_world.empty() &&
        it->second->spawn_parity != v.spawn_parity) {
      // Another player in the slot: the one before it has left.
      Depart(*it->second);
      players_.erase(it);
      it = players_.end();
    }
    if (it == players_.end()) {
      auto p = std::make_unique<AnimatedPlayer>(rig_, world_);
      p->id = v.id;
      it = players_.emplace(v.id, std::move(p)).first;
    }
    AnimatedPlayer& p = *it->second;
    // The interpolator's placeholder once the name is gone (the player's last snapshots come
    // after the server said it left).
    if (p.name.empty() || v.name != "?") p.name = v.name;
    AnimateTick(*rig_, *world_, v, tick, tick_rate, measure_, &p,
                record_footfalls_ ? &footfalls_ : nullptr);
  }
  // Those no longer in the snapshots have left.
  for (auto it = players_.begin(); it != players_.end();) {
    const bool here = std::any_of(view.players.begin(), view.players.end(),
                                  [&](const PlayerView& v) { return v.id == it->first; });
    if (here) {
      ++it;
      continue;
    }
    Depart(*it->second);
    it = players_.erase(it);
  }
  tick_ = std::max(tick_, tick);
  started_ = true;
}

void TickAnimator::Depart(const AnimatedPlayer& p) {
  if (p.ticks > 0) departed_.push_back({p.id, p.name, p.ticks, p.meter.Result()});
}

bool TickAnimator::BlendedSkin(uint8_t id, double tick, std::vector<glm::mat4>* skin) const {
  const AnimatedPlayer* p = Find(id);
  if (p == nullptr || p->current_skin.empty()) return false;
  BlendSkin(*p, tick, skin);
  return true;
}

void BlendSkin(const AnimatedPlayer& p, double tick, std::vector<glm::mat4>* skin) {
  const float t =
      static_cast<float>(std::clamp(tick - (static_cast<double>(p.tick) - 1.0), 0.0, 1.0));
  BlendPoses(p.previous_skin, p.current_skin, t, skin);
}

void BlendPoses(std::span<const glm::mat4> from, std::span<const glm::mat4> to, float t,
                std::vector<glm::mat4>* out) {
  out->resize(std::min(from.size(), to.size()));
  for (size_t j = 0; j < out->size(); ++j) {
    const glm::mat4& a = from[j];
    const glm::mat4& b = to[j];
    // Rotation (with the rig's unit scale) slerped, translation lerped: between close poses
    // (one tick apart, or the two animations of a fade) this stays near the path they took.
    const glm::vec3 scale_a(glm::length(glm::vec3(a[0])), glm::length(glm::vec3(a[1])),
                            glm::length(glm::vec3(a[2])));
    const glm::vec3 scale_b(glm::length(glm::vec3(b[0])), glm::length(glm::vec3(b[1])),
                            glm::length(glm::vec3(b[2])));
    const glm::mat3 ra = glm::mat3(glm::vec3(a[0]) / scale_a.x, glm::vec3(a[1]) / scale_a.y,
                                   glm::vec3(a[2]) / scale_a.z);
    const glm::mat3 rb = glm::mat3(glm::vec3(b[0]) / scale_b.x, glm::vec3(b[1]) / scale_b.y,
                                   glm::vec3(b[2]) / scale_b.z);
    const glm::mat3 r = glm::mat3_cast(glm::slerp(glm::quat_cast(ra), glm::quat_cast(rb), t));
    const glm::vec3 scale = glm::mix(scale_a, scale_b, t);
    glm::mat4 m(1.0f);
    m[0] = glm::vec4(r[0] * scale.x, 0.0f);
    m[1] = glm::vec4(r[1] * scale.y, 0.0f);
    m[2] = glm::vec4(r[2] * scale.z, 0.0f);
    m[3] = glm::mix(a[3], b[3], t);
    (*out)[j] = m;
  }
}

std::vector<Footfall> TickAnimator::TakeFootfalls() {
  std::vector<Footfall> out;
  out.swap(footfalls_);
  return out;
}

std::vector<PlayerFidelity> TickAnimator::Fidelity() const {
  std::vector<PlayerFidelity> out = departed_;
  for (const auto& [id, p] : players_) {
    if (p->ticks > 0) out.push_back({p->id, p->name, p->ticks, p->meter.Result()});
  }
  return out;
}

}  // namespace howl
