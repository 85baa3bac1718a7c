// A wolf made of rigid boxes, each bound to one joint, with a sine-wave trot, wagging tail and a
// head and gun arm turned toward the aim point. Stands in when the animation library's skinned
// wolf is not available; it runs through the same GPU skinning path.
#include <algorithm>
#include <cmath>
#include <map>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "client/app/character.hpp"
#include "common/sim/hitscan.hpp"

namespace howl {

namespace {

enum Joint : uint16_t { kBody, kHead, kLegFL, kLegFR, kLegBL, kLegBR, kTail, kArm, kJointCount };

// Joint pivots in the bind pose, model space (x left, y up, z forward as the wolf faces +Z).
const glm::vec3 kPivot[kJointCount] = {
    {0.0f, 0.75f, 0.0f},      // body
    {0.0f, 1.05f, 0.45f},     // head (neck base)
    {0.18f, 0.62f, 0.35f},    // front left hip
    {-0.18f, 0.62f, 0.35f},   // front right hip
    {0.18f, 0.62f, -0.35f},   // back left hip
    {-0.18f, 0.62f, -0.35f},  // back right hip
    {0.0f, 0.85f, -0.48f},    // tail root
    {-0.28f, 1.25f, 0.15f},   // right shoulder holding the gun
};

const glm::vec3 kFur(0.46f, 0.44f, 0.50f);
const glm::vec3 kBelly(0.78f, 0.74f, 0.70f);
const glm::vec3 kDark(0.12f, 0.11f, 0.12f);
const glm::vec3 kGun(0.15f, 0.55f, 0.9f);

class BoxWolf : public CharacterSet {
 public:
  BoxWolf() {
    // Torso is tilted up at the front so the wolf sits like a sitting-up gunner.
    Box(kBody, {0.0f, 0.8f, 0.0f}, {0.22f, 0.22f, 0.5f}, kFur);
    Box(kBody, {0.0f, 0.66f, 0.0f}, {0.18f, 0.08f, 0.44f}, kBelly);
    Box(kHead, {0.0f, 1.15f, 0.58f}, {0.15f, 0.14f, 0.17f}, kFur);
    Box(kHead, {0.0f, 1.1f, 0.8f}, {0.08f, 0.07f, 0.1f}, kBelly);     // snout
    Box(kHead, {0.0f, 1.12f, 0.9f}, {0.035f, 0.03f, 0.02f}, kDark);   // nose
    Box(kHead, {0.08f, 1.33f, 0.55f}, {0.04f, 0.07f, 0.025f}, kFur);  // ears
    Box(kHead, {-0.08f, 1.33f, 0.55f}, {0.04f, 0.07f, 0.025f}, kFur);
    for (uint16_t leg = kLegFL; leg <= kLegBR; ++leg) {
      const glm::vec3 p = kPivot[leg];
      Box(leg, {p.x, p.y * 0.5f, p.z}, {0.06f, p.y * 0.5f, 0.06f}, kFur);
      Box(leg, {p.x, 0.03f, p.z + 0.03f}, {0.07f, 0.03f, 0.09f}, kDark);  // paw
    }
    Box(kTail, {0.0f, 0.8f, -0.75f}, {0.06f, 0.06f, 0.28f}, kFur);
    Box(kTail, {0.0f, 0.8f, -1.0f}, {0.05f, 0.05f, 0.06f}, kBelly);
    Box(kArm, {-0.28f, 1.25f, 0.4f}, {0.05f, 0.05f, 0.25f}, kFur);
    Box(kArm, {-0.28f, 1.3f, 0.6f}, {0.04f, 0.06f, 0.14f}, kGun);
  }

  const SkinnedMeshData& mesh() const override { return mesh_; }

  void Animate(const GamePlayer& p, float dt_s, CharacterPose* pose) override {
    State& s = states_[p.id];
    const float speed = glm::length(glm::vec2(p.velocity.x, p.velocity.z));
    s.phase += dt_s * speed * 3.2f;  // radians of stride per metre
    s.time += dt_s;
    pose->model = glm::rotate(glm::translate(glm::mat4(1.0f), p.feet), p.yaw, glm::vec3(0, 1, 0));
    const glm::mat4 inv_model = glm::inverse(pose->model);
    const glm::vec3 aim_local = glm::vec3(inv_model * glm::vec4(p.aim_point, 1.0f));
    const float swing = std::min(speed / 5.0f, 1.0f) * 0.6f;
    const float bob = std::abs(std::sin(s.phase)) * 0.04f * std::min(speed / 3.0f, 1.0f);
    pose->joints.assign(kJointCount, glm::mat4(1.0f));
    const glm::mat4 body = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, bob, 0.0f));
    pose->joints[kBody] = body;
    const float leg_phase[4] = {0.0f, 3.14159f, 3.14159f, 0.0f};
    for (int i = 0; i < 4; ++i) {
      const uint16_t leg = static_cast<uint16_t>(kLegFL + i);
      pose->joints[leg] =
          body * About(kPivot[leg], glm::angleAxis(std::sin(s.phase + leg_phase[i]) * swing,
                                                   glm::vec3(1, 0, 0)));
    }
    pose->joints[kTail] =
        body *
        About(kPivot[kTail], glm::angleAxis(std::sin(s.time * 7.0f) * 0.35f, glm::vec3(0, 1, 0)) *
                                 glm::angleAxis(-0.35f, glm::vec3(1, 0, 0)));
    pose->joints[kHead] =
        body * About(kPivot[kHead], LookRotation(aim_local - kPivot[kHead], 0.9f));
    pose->joints[kArm] = body * About(kPivot[kArm], LookRotation(aim_local - kPivot[kArm], 1.4f));
    const glm::vec3 muzzle_local =
        glm::vec3(pose->joints[kArm] * glm::vec4(-0.28f, 1.3f, 0.74f, 1));
    pose->muzzle = glm::vec3(pose->model * glm::vec4(muzzle_local, 1.0f));
    pose->head = glm::vec3(pose->model * glm::vec4(0.0f, 1.5f, 0.5f, 1.0f));
    pose->ik_targets.clear();
    pose->poles.clear();
    pose->chain_segments.clear();
    for (int i = 0; i < 4; ++i) {
      const uint16_t leg = static_cast<uint16_t>(kLegFL + i);
      const glm::vec3 hip = glm::vec3(pose->model * pose->joints[leg] * glm::vec4(kPivot[leg], 1));
      const glm::vec3 paw = glm::vec3(pose->model * pose->joints[leg] *
                                      glm::vec4(kPivot[leg].x, 0.0f, kPivot[leg].z, 1));
      pose->ik_targets.push_back(paw);
      pose->poles.push_back(
          glm::vec3(pose->model * glm::vec4(kPivot[leg] + glm::vec3(0, -0.3f, 0.5f), 1)));
      pose->chain_segments.push_back({hip, paw});
    }
    pose->ik_targets.push_back(p.aim_point);
  }

  void Retain(const std::vector<GamePlayer>& players) override {
    std::map<uint32_t, State> kept;
    for (const GamePlayer& p : players) {
      auto it = states_.find(p.id);
      if (it != states_.end()) kept.insert(*it);
    }
    states_.swap(kept);
  }

 private:
  struct State {
    float phase = 0.0f;  // stride phase, radians
    float time = 0.0f;   // seconds since first seen
  };

  static glm::mat4 About(const glm::vec3& pivot, const glm::quat& q) {
    return glm::translate(glm::mat4(1.0f), pivot) * glm::mat4_cast(q) *
           glm::translate(glm::mat4(1.0f), -pivot);
  }

  // Rotation turning +Z toward `dir` (model space), limited to `max_angle` radians.
  static glm::quat LookRotation(glm::vec3 dir, float max_angle) {
    if (glm::length(dir) < 1e-4f) return glm::quat(1, 0, 0, 0);
    dir = glm::normalize(dir);
    const float yaw = std::clamp(std::atan2(dir.x, dir.z), -max_angle, max_angle);
    const float pitch =
        std::clamp(std::asin(std::clamp(dir.y, -1.0f, 1.0f)), -max_angle, max_angle);
    return glm::angleAxis(yaw, glm::vec3(0, 1, 0)) * glm::angleAxis(-pitch, glm::vec3(1, 0, 0));
  }

  void Box(uint16_t joint, glm::vec3 center, glm::vec3 half, glm::vec3 color) {
    static const glm::vec3 kNormals[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                          {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    for (const glm::vec3& n : kNormals) {
      // Two tangents spanning the face.
      const glm::vec3 t = std::abs(n.y) > 0.5f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
      const glm::vec3 b = glm::cross(n, t);
      const uint32_t base = static_cast<uint32_t>(mesh_.positions.size());
      const float su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        mesh_.positions.push_back(center + half * (n + su[k] * t + sv[k] * b));
        mesh_.normals.push_back(n);
        mesh_.colors.push_back(color);
        mesh_.joints.push_back(glm::u16vec4(joint, 0, 0, 0));
        mesh_.weights.push_back(glm::vec4(1, 0, 0, 0));
      }
      mesh_.indices.insert(mesh_.indices.end(),
                           {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  }

  SkinnedMeshData mesh_;
  std::map<uint32_t, State> states_;
};

}  // namespace

std::unique_ptr<CharacterSet> MakeBoxWolf() {
  return std::make_unique<BoxWolf>();
}

}  // namespace howl
