// The animation library's skinned wolf behind the CharacterSet interface: one shared rig, one
// CharacterAnimator per player, GPU skinning from its world-space skinning matrices.
#include <cmath>
#include <map>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "client/anim/own_animator.hpp"
#include "client/app/character_set.hpp"
#include "common/anim/character.hpp"
#include "common/net/snapshot_codec.hpp"

namespace howl {

namespace {

class AnimWolf : public CharacterSet {
 public:
  AnimWolf(std::unique_ptr<CharacterRig> rig, const CollisionWorld* world)
      : rig_(std::move(rig)), world_(world), ticks_(rig_.get(), world), own_(rig_.get(), world) {
    const SkinnedMesh& m = rig_->model().mesh;
    mesh_.positions = m.positions;
    mesh_.normals = m.normals;
    mesh_.joints = m.joints;
    mesh_.weights = m.weights;
    mesh_.indices = m.indices;
    mesh_.uvs = m.uvs;
    // Opaque drawing: the vertex colours' alpha is not used.
    mesh_.colors.reserve(m.colors.size());
    for (const glm::vec4& c : m.colors)
      mesh_.colors.push_back(glm::vec3(c));
    // One part per glTF primitive, as each has its own base colour factor and texture.
    for (const SkinnedPrimitive& p : m.primitives) {
      mesh_.parts.push_back({p.first_index, p.index_count, p.base_color, p.texture});
    }
    for (const SkinnedTexture& t : m.textures) {
      mesh_.textures.push_back({t.width, t.height, t.rgba, t.wrap_s, t.wrap_t});
    }
    head_joint_ = TopJoint(*rig_);
  }

  const SkinnedMeshData& mesh() const override { return mesh_; }

  void AdvanceTicks(const ClientSession& session, double render_tick,
                    double own_fraction) override {
    render_tick_ = render_tick;
    own_fraction_ = own_fraction;
    // The tick after the view too, so the view falls between two animated ticks.
    if (render_tick > 0.0) ticks_.Advance(session, static_cast<uint32_t>(std::ceil(render_tick)));
    own_.Advance(session);
  }

  std::vector<PlayerFidelity> Fidelity() const override {
    std::vector<PlayerFidelity> out = ticks_.Fidelity();
    for (PlayerFidelity& f : own_.Confirmed().Fidelity())
      out.push_back(std::move(f));
    return out;
  }

  void MeasureFidelity(bool on) override {
    ticks_.MeasureFidelity(on);
    own_.MeasureFidelity(on);
  }

  void Animate(const GamePlayer& p, float dt_s, CharacterPose* pose) override {
    if (!p.is_local && p.id <= kMaxEntityId) {
      const AnimatedPlayer* ticked = ticks_.Find(static_cast<uint8_t>(p.id));
      if (ticked != nullptr && ticks_.BlendedSkin(ticked->id, render_tick_, &pose->joints)) {
        Describe(ticked->animator, pose);
        return;
      }
    }
    // The local player between its last two predicted ticks, where the session's view put its
    // body; shown only once a session has driven it (not in the local match's view).
    if (const AnimatedPlayer* shown = own_.Shown(); p.is_local && shown != nullptr) {
      BlendSkin(*shown, static_cast<double>(shown->tick) - 1.0 + own_fraction_, &pose->joints);
      Describe(shown->animator, pose);
      return;
    }
    auto it = animators_.find(p.id);
    if (it == animators_.end()) {
      it = animators_.emplace(p.id, std::make_unique<CharacterAnimator>(rig_.get())).first;
    }
    CharacterAnimator& anim = *it->second;
    AnimateInput in;
    in.root_position = p.feet;
    in.yaw = p.yaw;
    in.velocity = p.velocity;
    in.aim_point = p.aim_point;
    in.dt = dt_s;
    in.world = world_;
    // A teleport (respawn, first snapshot) would drag the planted feet across the arena.
    if (glm::length(p.feet - glm::vec3(anim.CharacterToWorld()[3])) > 3.0f) anim.Reset();
    anim.Update(in);
    const auto skin = anim.SkinningMatrices();
    pose->joints.assign(skin.begin(), skin.end());
    Describe(anim, pose);
  }

  void Retain(const std::vector<GamePlayer>& players) override {
    std::erase_if(animators_, [&](const auto& entry) {
      for (const GamePlayer& p : players) {
        if (p.id == entry.first) return false;
      }
      return true;
    });
  }

 private:
  // The joint standing highest in the rest pose, the tail's aside: the top of the head for a
  // biped or a quadruped alike, whatever the rig's height. -1 for a skeleton without joints.
  static int TopJoint(const CharacterRig& rig) {
    std::vector<bool> tail(rig.rest_character().size(), false);
    if (const ChainRuntime* t = rig.tail()) {
      for (int j : t->joints) {
        if (j >= 0 && static_cast<size_t>(j) < tail.size()) tail[static_cast<size_t>(j)] = true;
      }
    }
    int top = -1;
    for (size_t j = 0; j < rig.rest_character().size(); ++j) {
      if (tail[j]) continue;
      if (top < 0 ||
          rig.rest_character()[j][3].y > rig.rest_character()[static_cast<size_t>(top)][3].y)
        top = static_cast<int>(j);
    }
    return top;
  }

  // Everything of the pose but the skinning matrices, from the animator's latest update.
  void Describe(const CharacterAnimator& anim, CharacterPose* pose) const {
    pose->model = glm::mat4(1.0f);  // skinning matrices are already in world space
    pose->muzzle = glm::vec3(anim.MuzzleWorld()[3]);
    const auto joints = anim.JointWorldMatrices();
    pose->head = head_joint_ >= 0 && static_cast<size_t>(head_joint_) < joints.size()
                     ? glm::vec3(joints[static_cast<size_t>(head_joint_)][3])
                     : glm::vec3(anim.CharacterToWorld()[3]);
    pose->holds_gun = rig_->profile().has_aim_arm;
    pose->body = joints.empty() ? glm::vec3(anim.CharacterToWorld()[3]) : glm::vec3(joints[0][3]);
    pose->feet.assign(anim.Feet().begin(), anim.Feet().end());
    const AnimDebug& d = anim.Debug();
    pose->ik_targets.clear();
    pose->poles.clear();
    pose->chain_segments.clear();
    for (const ChainDebug& c : d.chains) {
      pose->ik_targets.push_back(c.target);
      if (c.has_pole) pose->poles.push_back(c.pole);
      for (uint32_t k = 1; k < c.point_count; ++k) {
        const uint32_t i = c.first_point + k;
        if (i < d.points.size()) pose->chain_segments.push_back({d.points[i - 1], d.points[i]});
      }
    }
  }

  std::unique_ptr<CharacterRig> rig_;
  int head_joint_ = -1;  // TopJoint: where name tags sit
  const CollisionWorld* world_;
  SkinnedMeshData mesh_;
  std::map<uint32_t, std::unique_ptr<CharacterAnimator>> animators_;
  TickAnimator ticks_;
  OwnAnimator own_;
  double render_tick_ = 0.0;
  double own_fraction_ = 1.0;
};

}  // namespace

std::unique_ptr<CharacterSet> LoadWolf(const std::string& profile_path, const CollisionWorld* world,
                                       std::string* error) {
  auto rig = std::make_unique<CharacterRig>();
  if (!CharacterRig::Load(profile_path, rig.get(), error)) return nullptr;
  if (rig->skeleton().JointCount() > kMaxJoints) {
    *error = profile_path + ": " + std::to_string(rig->skeleton().JointCount()) +
             " joints, the renderer skins at most " + std::to_string(kMaxJoints);
    return nullptr;
  }
  return std::make_unique<AnimWolf>(std::move(rig), world);
}

}  // namespace howl
