// Every remote player animated on fixed simulation ticks from replicated state: at each server
// tick the player's state is what the snapshots around that tick give (ClientSession::SampleTick)
// and the animator advances by exactly one tick. Every client holding the same snapshots thus
// computes the same poses and places the same footfalls on the same ticks, whatever its frame
// rate; rendering blends the poses of the two ticks around the view time.
//
// A player's animation starts on the first tick that is a multiple of kSyncTicks, and starts
// over after a teleport (a respawn) and on every resync boundary (ResyncTicks), so clients that
// first saw a player on different ticks agree from the next resync on. Starting over plants the
// feet under the body; so that it does not show as a jump, the pose shown fades from the old
// animation, run on beside the new one, to the new one over kResyncFade_s. Footfalls and figures
// are the new animation's alone. Each player also carries the live fidelity figures (RigMeter).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "client/core/session.hpp"
#include "client/rig/rig_metrics.hpp"
#include "common/anim/character.hpp"

namespace howl {

class CollisionWorld;

struct Footfall {
  uint8_t player = 0;
  uint8_t leg = 0;
  uint32_t tick = 0;         // the server tick whose step landed the foot
  glm::vec3 position{0.0f};  // the foot joint target, world metres
};

// One player's animation state, at its newest tick.
struct AnimatedPlayer {
  explicit AnimatedPlayer(const CharacterRig* rig, const CollisionWorld* world)
      : animator(rig), meter(ShapeOf(*rig), world) {}
  uint8_t id = 0;
  std::string name;
  CharacterAnimator animator;
  RigMeter meter;
  uint32_t tick = 0;          // the newest tick animated
  bool spawn_parity = false;  // the newest tick's PlayerView::spawn_parity
  bool synced = false;        // started on a kSyncTicks boundary: agrees with every other client
  uint32_t ticks = 0;         // ticks animated since it synced
  std::vector<uint32_t> landings;  // per leg, FootState::landings at the newest tick
  // The animation from before the last start-over while the shown pose fades from it (only
  // when the player was already shown in place: not on its first tick, not after a teleport).
  std::optional<CharacterAnimator> fading;
  uint32_t fade_ticks = 0;  // ticks of the fade shown so far
  // Joint transforms (joint local -> world) at the tick before the newest and at the newest,
  // and the skinning matrices (bind-space vertex -> world) likewise, for drawing in between;
  // the skinning matrices are the shown pose, the fade's blend while one runs.
  std::vector<glm::mat4> previous_world, current_world;
  std::vector<glm::mat4> previous_skin, current_skin;
};

struct PlayerFidelity {
  uint8_t id = 0;
  std::string name;
  uint32_t ticks = 0;  // synced ticks measured
  RigMetrics metrics;
};

// Advances `p` by the one tick `tick` (of `tick_rate` Hz) to the state `v` gives, starting it
// over on a teleport, at its first sync boundary and at every resync boundary. Appends the legs
// that landed to *landed when it is not null and the player is synced; measures the tick into
// `p.meter` when `measure` is set. False when the animator rejected the input (nothing changed).
bool AnimateTick(const CharacterRig& rig, const CollisionWorld& world, const PlayerView& v,
                 uint32_t tick, int tick_rate, bool measure, AnimatedPlayer* p,
                 std::vector<Footfall>* landed);

// Pose `a` turned `t` of the way toward pose `b`, matrix by matrix (joint local or bind space ->
// world, the rig's scale): rotations slerped, translations lerped. Both the same length.
void BlendPoses(std::span<const glm::mat4> a, std::span<const glm::mat4> b, float t,
                std::vector<glm::mat4>* out);

// `p`'s skinning matrices at fractional server tick `tick`, blended between its last two
// animated ticks (held at the newest beyond it, at the older before it); `p` must have been
// animated.
void BlendSkin(const AnimatedPlayer& p, double tick, std::vector<glm::mat4>* skin);

class TickAnimator {
 public:
  // A sync boundary every half second at 60 Hz; any multiple works, all clients use the same.
  static constexpr uint32_t kSyncTicks = 32;
  // The gait remembers where each foot was planted, so two clients that started a player on
  // different boundaries would disagree for as long as they watch. Every client starts every
  // player over on the resync boundaries too: about every kResync_s seconds, a multiple of
  // kSyncTicks. A client that came late agrees from the next one on.
  static constexpr double kResync_s = 10.0;
  static uint32_t ResyncTicks(int tick_rate);
  // How long the shown pose takes to fade from the old animation to the new one after a
  // start-over, seconds: long enough that a foot moved half a stride glides rather than jumps.
  static constexpr double kResyncFade_s = 0.25;
  static uint32_t FadeTicks(int tick_rate);
  // Farther than this between two ticks is a teleport (a respawn), metres.
  static constexpr float kTeleport_m = 3.0f;
  static constexpr uint32_t kMaxCatchUpTicks = 256;

  // `rig` and `world` must outlive the animator. `which`: the remote players, or the client's
  // own player as the snapshots replicate it (OwnAnimator's confirmed ticks).
  TickAnimator(const CharacterRig* rig, const CollisionWorld* world,
               TickPlayers which = TickPlayers::kOthers);

  // Animates every tick after the last one animated, up to `up_to_tick` and no further than
  // the newest snapshot, from `session`'s snapshots. Players gone from the snapshots are
  // dropped (their fidelity figures are kept). More than kMaxCatchUpTicks behind, it jumps
  // ahead and every player starts over.
  void Advance(const ClientSession& session, uint32_t up_to_tick);
  // Feeds one tick's state directly (what Advance does per tick), for callers with their own
  // per-tick source. `view.render_tick` is the tick; `tick_rate` in Hz.
  void Step(const WorldView& view, int tick_rate);

  uint32_t Tick() const { return tick_; }
  // The player's skinning matrices at fractional server tick `tick`, blended between its last
  // two animated ticks (held at the newest beyond it); false when the player is not animated.
  bool BlendedSkin(uint8_t id, double tick, std::vector<glm::mat4>* skin) const;
  const AnimatedPlayer* Find(uint8_t id) const {
    auto it = players_.find(id);
    return it != players_.end() ? it->second.get() : nullptr;
  }
  const std::map<uint8_t, std::unique_ptr<AnimatedPlayer>>& Players() const { return players_; }
  // Footfalls since the last call, in tick order; synced players only, and only while
  // RecordFootfalls is on.
  std::vector<Footfall> TakeFootfalls();
  void RecordFootfalls(bool on) { record_footfalls_ = on; }
  // Whether each tick is measured for the fidelity figures (on by default). Measuring costs
  // about as much again as animating (BM_TickAnimator), so the graphical client measures only
  // while the figures are shown or asked for.
  void MeasureFidelity(bool on) { measure_ = on; }
  // The fidelity figures of every player animated since the start, synced ticks only: those
  // that left first (in the order they left), then those still here.
  std::vector<PlayerFidelity> Fidelity() const;

 private:
  void Depart(const AnimatedPlayer& p);  // keeps its figures

  const CharacterRig* rig_;
  const CollisionWorld* world_;
  TickPlayers which_;
  std::map<uint8_t, std::unique_ptr<AnimatedPlayer>> players_;
  std::vector<Footfall> footfalls_;
  std::vector<PlayerFidelity> departed_;
  uint32_t tick_ = 0;
  bool started_ = false;
  bool record_footfalls_ = false;
  bool measure_ = true;
};

}  // namespace howl
