// CharacterRig: a skinned model and its rig profile turned into runtime chains.
#include "common/anim/character.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "common/anim/bone_math.hpp"
#include "common/core/finite.hpp"

namespace howl {
namespace {

using bone_math::ReferenceNormal;
using bone_math::Translation;

bool BuildChain(const ChainProfile& profile, const std::vector<glm::mat4>& rest,
                ChainRuntime* out) {
  out->name = profile.name;
  out->joints = profile.joints;
  out->tolerance = profile.tolerance;
  out->max_iterations = profile.max_iterations;
  out->use_pole = profile.use_pole;
  out->pole_offset = profile.pole_offset;
  out->bend_signs = profile.bend_signs;
  out->lengths.clear();
  out->rest_dirs.clear();
  out->rest_normals.clear();
  out->length = 0.0f;
  for (size_t i = 0; i + 1 < profile.joints.size(); ++i) {
    const glm::vec3 a = Translation(rest[profile.joints[i]]);
    const glm::vec3 b = Translation(rest[profile.joints[i + 1]]);
    const float len = glm::length(b - a);
    const glm::vec3 dir = len > 1e-6f ? (b - a) / len : glm::vec3(0, -1, 0);
    out->lengths.push_back(len);
    out->rest_dirs.push_back(dir);
    out->rest_normals.push_back(ReferenceNormal(dir));
    out->length += len;
  }
  return out->length > 0.0f;
}

}  // namespace

bool AnimateInput::Validate() const {
  return Finite(root_position) && std::isfinite(yaw) && Finite(velocity) && Finite(aim_point) &&
         std::isfinite(dt) && dt >= 0.0f && dt <= 10.0f;
}

bool CharacterRig::Load(const std::string& profile_path, CharacterRig* out, std::string* error) {
  std::string model_path;
  if (!ReadRigProfileModelPath(profile_path, &model_path, error)) return false;
  SkinnedModel model;
  if (!LoadSkinnedModel(model_path, &model, error)) return false;
  std::ifstream file(profile_path);
  std::stringstream text;
  text << file.rdbuf();
  return Build(std::move(model), text.str(), profile_path, out, error);
}

bool CharacterRig::Build(SkinnedModel model, const std::string& profile_json,
                         const std::string& profile_path, CharacterRig* out, std::string* error) {
  CharacterRig rig;
  rig.model_ = std::move(model);
  if (!ParseRigProfile(profile_json, profile_path, rig.model_.skeleton, rig.model_.path,
                       &rig.profile_, error)) {
    return false;
  }
  const Skeleton& sk = rig.model_.skeleton;
  const int n = sk.JointCount();
  rig.rest_character_.resize(n);
  rig.rest_linear_inverse_.resize(n);
  for (int j = 0; j < n; ++j) {
    rig.rest_character_[j] = rig.profile_.model_to_character * sk.rest_model[j];
    rig.rest_linear_inverse_[j] = glm::inverse(glm::mat3(rig.rest_character_[j]));
  }
  auto fail = [&](const std::string& chain) {
    if (error) *error = profile_path + ": chain '" + chain + "' has zero length";
    return false;
  };
  for (const LegProfile& leg : rig.profile_.legs) {
    ChainRuntime c;
    if (!BuildChain(leg.chain, rig.rest_character_, &c)) return fail(leg.chain.name);
    GaitLeg g;
    g.home = Translation(rig.rest_character_[c.joints.back()]);
    g.hip = Translation(rig.rest_character_[c.joints.front()]);
    g.length = c.length;
    g.phase_group = leg.phase_group;
    if (leg.toe >= 0) g.toe = Translation(rig.rest_character_[leg.toe]) - g.home;
    rig.legs_.push_back(std::move(c));
    rig.gait_legs_.push_back(g);
  }
  if (rig.profile_.has_aim_arm &&
      !BuildChain(rig.profile_.aim_arm.chain, rig.rest_character_, &rig.aim_arm_)) {
    return fail("aim_arm");
  }
  if (rig.profile_.has_support_arm &&
      !BuildChain(rig.profile_.support_arm.chain, rig.rest_character_, &rig.support_arm_)) {
    return fail("support_arm");
  }
  if (rig.profile_.has_tail &&
      !BuildChain(rig.profile_.tail.chain, rig.rest_character_, &rig.tail_)) {
    return fail("tail");
  }
  rig.pelvis_height_ = Translation(rig.rest_character_[rig.profile_.pelvis]).y;
  *out = std::move(rig);
  return true;
}

void CharacterRig::LinkChains() {
  chains_.clear();
  for (const ChainRuntime& c : legs_)
    chains_.push_back(&c);
  if (profile_.has_aim_arm) chains_.push_back(&aim_arm_);
  if (profile_.has_support_arm) chains_.push_back(&support_arm_);
  if (profile_.has_tail) chains_.push_back(&tail_);
}

CharacterRig& CharacterRig::operator=(const CharacterRig& o) {
  if (this == &o) return *this;
  model_ = o.model_;
  profile_ = o.profile_;
  rest_character_ = o.rest_character_;
  rest_linear_inverse_ = o.rest_linear_inverse_;
  legs_ = o.legs_;
  gait_legs_ = o.gait_legs_;
  aim_arm_ = o.aim_arm_;
  support_arm_ = o.support_arm_;
  tail_ = o.tail_;
  pelvis_height_ = o.pelvis_height_;
  LinkChains();
  return *this;
}

CharacterRig& CharacterRig::operator=(CharacterRig&& o) noexcept {
  if (this == &o) return *this;
  model_ = std::move(o.model_);
  profile_ = std::move(o.profile_);
  rest_character_ = std::move(o.rest_character_);
  rest_linear_inverse_ = std::move(o.rest_linear_inverse_);
  legs_ = std::move(o.legs_);
  gait_legs_ = std::move(o.gait_legs_);
  aim_arm_ = std::move(o.aim_arm_);
  support_arm_ = std::move(o.support_arm_);
  tail_ = std::move(o.tail_);
  pelvis_height_ = o.pelvis_height_;
  LinkChains();
  o.LinkChains();
  return *this;
}

}  // namespace howl
