// Per-player character animation for drawing: turns a GamePlayer into a posed, skinned model
// (joint matrices), the gun muzzle and the IK debug data, backed by the animation library's
// skinned wolf.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "client/anim/tick_animator.hpp"
#include "client/app/game_view.hpp"
#include "client/app/renderer.hpp"
#include "common/anim/gait.hpp"

namespace howl {

class CollisionWorld;

// The result of animating one player this frame.
struct CharacterPose {
  // Applied after `joints` when drawing; identity, as `joints` already end in world space.
  glm::mat4 model{1.0f};
  // Skinning matrices, one per joint: bind-space mesh vertex -> world space, metres.
  std::vector<glm::mat4> joints;
  glm::vec3 muzzle{0.0f};  // gun muzzle, world metres
  glm::vec3 head{0.0f};    // top of the head, world metres (name tags)
  // False for a rig with no aim arm: its model holds no gun, and the frame draws one at the
  // simulation's gun pose, on a post from `body` (the root joint, world metres).
  bool holds_gun = true;
  glm::vec3 body{0.0f};
  // The gait's feet, one per leg (where each last landed, world metres, and how many times).
  std::vector<FootState> feet;
  // IK debug view, world metres.
  std::vector<glm::vec3> ik_targets;
  std::vector<glm::vec3> poles;
  std::vector<std::pair<glm::vec3, glm::vec3>> chain_segments;
};

// One animated character kind (the wolf), shared by all players; per-player state lives in the
// instances it creates.
class CharacterSet {
 public:
  virtual ~CharacterSet() = default;
  // The bind-pose mesh to upload to the renderer.
  virtual const SkinnedMeshData& mesh() const = 0;
  // Animates the other players on every server tick up to the view's `render_tick` from
  // `session`'s snapshots (TickAnimator): Animate then draws them between their last two ticks.
  // The local player is animated on its confirmed and predicted ticks (OwnAnimator) and drawn
  // `own_fraction` of the way from its second newest predicted tick to its newest, as the
  // session's view places its body.
  virtual void AdvanceTicks(const ClientSession& session, double render_tick,
                            double own_fraction) = 0;
  // Writes player `id`'s pose: from the ticks AdvanceTicks animated; anyone not animated on
  // ticks yet advanced by `dt_s` here. Creates state for new ids.
  virtual void Animate(const GamePlayer& player, float dt_s, CharacterPose* pose) = 0;
  // The live fidelity figures of the players animated on ticks, over the ticks measured while
  // MeasureFidelity was on (it is on at the start).
  virtual std::vector<PlayerFidelity> Fidelity() const = 0;
  virtual void MeasureFidelity(bool on) = 0;
  // Drops state of players no longer in the game.
  virtual void Retain(const std::vector<GamePlayer>& players) = 0;
};

// The animation library's wolf from the rig profile at `profile_path` (which names its glTF
// model), animated against `world`. On failure returns null and sets *error naming the file.
std::unique_ptr<CharacterSet> LoadWolf(const std::string& profile_path, const CollisionWorld* world,
                                       std::string* error);

}  // namespace howl
