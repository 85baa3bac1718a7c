#include "common/anim/rig_profile.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "common/core/finite.hpp"

namespace howl {
namespace {

using nlohmann::json;

// Parsing context: remembers the files so every error names them.
struct Parser {
  const std::string& path;
  const Skeleton& skeleton;
  const std::string& skeleton_path;
  std::string* error;

  bool Fail(const std::string& what) {
    if (error) *error = path + ": " + what;
    return false;
  }

  bool Vec3(const json& j, const char* key, glm::vec3* out, const std::string& where) {
    if (!j.contains(key)) return true;
    const json& v = j[key];
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
        !v[2].is_number()) {
      return Fail(where + ": '" + key + "' must be an array of 3 numbers");
    }
    *out = glm::vec3(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
    if (!Finite(*out)) {
      return Fail(where + ": '" + key + "' is not finite");
    }
    return true;
  }

  bool Number(const json& j, const char* key, float* out, const std::string& where, float lo,
              float hi) {
    if (!j.contains(key)) return true;
    if (!j[key].is_number()) return Fail(where + ": '" + key + "' must be a number");
    const float v = j[key].get<float>();
    if (!(v >= lo && v <= hi)) {
      return Fail(where + ": '" + key + "' = " + std::to_string(v) + " is outside [" +
                  std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    *out = v;
    return true;
  }

  bool Joint(const json& j, int* out, const std::string& where) {
    if (!j.is_string()) return Fail(where + ": joint names must be strings");
    const std::string name = j.get<std::string>();
    *out = skeleton.FindJoint(name);
    if (*out < 0) return Fail(where + ": joint '" + name + "' not found in " + skeleton_path);
    return true;
  }

  bool JointList(const json& j, const char* key, std::vector<int>* out, const std::string& where,
                 size_t min_count) {
    if (!j.contains(key) || !j[key].is_array()) {
      return Fail(where + ": '" + key + "' must be an array of joint names");
    }
    out->clear();
    for (const json& name : j[key]) {
      int index;
      if (!Joint(name, &index, where)) return false;
      if (!out->empty() && skeleton.parents[index] != out->back()) {
        return Fail(where + ": joint '" + skeleton.joint_names[index] + "' is not a child of '" +
                    skeleton.joint_names[out->back()] + "' in " + skeleton_path);
      }
      out->push_back(index);
    }
    if (out->size() < min_count) {
      return Fail(where + ": needs at least " + std::to_string(min_count) + " joints");
    }
    return true;
  }

  bool Chain(const json& j, const std::string& where, size_t min_joints, ChainProfile* out) {
    if (!j.is_object()) return Fail(where + " must be an object");
    out->name = j.value("name", where);
    if (!JointList(j, "joints", &out->joints, where, min_joints)) return false;
    if (!Number(j, "tolerance", &out->tolerance, where, 0.0f, 1.0f)) return false;
    if (j.contains("max_iterations")) {
      if (!j["max_iterations"].is_number_integer()) {
        return Fail(where + ": 'max_iterations' must be an integer");
      }
      out->max_iterations = j["max_iterations"].get<int>();
      if (out->max_iterations < 1 || out->max_iterations > 1000) {
        return Fail(where + ": 'max_iterations' must be in 1..1000");
      }
    }
    if (j.contains("pole")) {
      out->use_pole = true;
      if (!Vec3(j, "pole", &out->pole_offset, where)) return false;
    }
    out->bend_signs.clear();
    if (j.contains("bend_signs")) {
      const json& b = j["bend_signs"];
      if (!b.is_array() || b.size() + 2 != out->joints.size()) {
        return Fail(where + ": 'bend_signs' needs one entry per inner joint (" +
                    std::to_string(out->joints.size() - 2) + ")");
      }
      for (const json& s : b) {
        if (!s.is_number_integer() || (s.get<int>() != 1 && s.get<int>() != -1)) {
          return Fail(where + ": 'bend_signs' entries must be 1 or -1");
        }
        out->bend_signs.push_back(static_cast<int8_t>(s.get<int>()));
      }
    }
    return true;
  }

  // A chain that turns toward the aim (look, spine). The look's weights sum to 1: the head ends
  // up facing the aim. The spine's sum to at most 1: the share of the aim the body takes.
  bool TurnChain(const json& l, const std::string& where, bool full_turn, LookProfile* lp) {
    if (!l.is_object()) return Fail(where + " must be an object");
    if (!JointList(l, "joints", &lp->joints, where, 1)) return false;
    float max_yaw_deg = glm::degrees(lp->max_yaw), max_pitch_deg = glm::degrees(lp->max_pitch);
    if (!Number(l, "max_yaw_deg", &max_yaw_deg, where, 0.0f, 180.0f) ||
        !Number(l, "max_pitch_deg", &max_pitch_deg, where, 0.0f, 90.0f)) {
      return false;
    }
    lp->max_yaw = glm::radians(max_yaw_deg);
    lp->max_pitch = glm::radians(max_pitch_deg);
    const float default_sum = full_turn ? 1.0f : 0.5f;
    lp->weights.assign(lp->joints.size(), default_sum / static_cast<float>(lp->joints.size()));
    if (!l.contains("weights")) return true;
    const json& w = l["weights"];
    if (!w.is_array() || w.size() != lp->joints.size()) {
      return Fail(where + ": 'weights' needs one number per joint");
    }
    float sum = 0.0f;
    for (size_t i = 0; i < w.size(); ++i) {
      if (!w[i].is_number() || !(w[i].get<float>() >= 0.0f)) {
        return Fail(where + ": 'weights' must be non-negative numbers");
      }
      lp->weights[i] = w[i].get<float>();
      sum += lp->weights[i];
    }
    if (full_turn && std::abs(sum - 1.0f) > 1e-3f) return Fail(where + ": 'weights' must sum to 1");
    if (!full_turn && sum > 1.0f + 1e-3f) return Fail(where + ": 'weights' must sum to at most 1");
    return true;
  }

  bool Socket(const json& j, const std::string& where, SocketProfile* out) {
    if (!j.is_object() || !j.contains("joint")) return Fail(where + " needs a 'joint'");
    if (!Joint(j["joint"], &out->joint, where)) return false;
    if (!Vec3(j, "offset", &out->offset, where)) return false;
    if (!Vec3(j, "forward", &out->forward, where)) return false;
    if (glm::length(out->forward) < 1e-6f) return Fail(where + ": 'forward' is zero");
    out->forward = glm::normalize(out->forward);
    return true;
  }
};

}  // namespace

bool ModelToCharacter(glm::vec3 up, glm::vec3 forward, const glm::vec3& origin,
                      float metres_per_unit, glm::mat4* out, std::string* why) {
  if (!Finite(up) || !Finite(forward) || glm::length(up) < 1e-6f || glm::length(forward) < 1e-6f ||
      std::abs(glm::dot(glm::normalize(up), glm::normalize(forward))) > 1e-3f) {
    if (why) *why = "'up' and 'forward' must be non-zero and perpendicular";
    return false;
  }
  if (!Finite(origin) || !std::isfinite(metres_per_unit) || !(metres_per_unit > 0.0f)) {
    if (why) *why = "'origin' must be finite and 'metres_per_unit' positive";
    return false;
  }
  up = glm::normalize(up);
  forward = glm::normalize(forward);
  const glm::vec3 right = glm::cross(up, forward);  // character +X = cross(+Y, +Z)
  const glm::mat3 rows = glm::transpose(glm::mat3(right, up, forward));
  *out = glm::scale(glm::mat4(1.0f), glm::vec3(metres_per_unit)) * glm::mat4(rows) *
         glm::translate(glm::mat4(1.0f), -origin);
  return true;
}

bool ReadRigProfileModelPath(const std::string& path, std::string* model_path, std::string* error) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    if (error) *error = path + ": is a folder, not a rig profile";
    return false;
  }
  std::ifstream file(path);
  if (!file) {
    if (error) *error = path + ": cannot open rig profile";
    return false;
  }
  std::stringstream text;
  text << file.rdbuf();
  const json j = json::parse(text.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    if (error) *error = path + ": not a JSON object";
    return false;
  }
  if (!j.contains("model") || !j["model"].is_string()) {
    if (error) *error = path + ": 'model' (the glTF file, relative to the profile) is missing";
    return false;
  }
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  *model_path = (dir / j["model"].get<std::string>()).lexically_normal().string();
  return true;
}

namespace {
bool ParseRigProfileUnchecked(const std::string& json_text, const std::string& path,
                              const Skeleton& skeleton, const std::string& skeleton_path,
                              RigProfile* out, std::string* error) {
  Parser p{path, skeleton, skeleton_path, error};
  const json j = json::parse(json_text, nullptr, false);
  if (j.is_discarded()) return p.Fail("not valid JSON");
  if (!j.is_object()) return p.Fail("the profile must be a JSON object");

  RigProfile r;
  r.path = path;
  r.model_path = skeleton_path;

  // Model space -> character space.
  glm::vec3 up(0, 1, 0), forward(0, 0, 1), origin(0.0f);
  float metres_per_unit = 1.0f;
  if (j.contains("model_space")) {
    const json& ms = j["model_space"];
    if (!ms.is_object()) return p.Fail("'model_space' must be an object");
    if (!p.Vec3(ms, "up", &up, "model_space") || !p.Vec3(ms, "forward", &forward, "model_space") ||
        !p.Vec3(ms, "origin", &origin, "model_space") ||
        !p.Number(ms, "metres_per_unit", &metres_per_unit, "model_space", 1e-6f, 1e6f)) {
      return false;
    }
  }
  std::string why;
  if (!ModelToCharacter(up, forward, origin, metres_per_unit, &r.model_to_character, &why)) {
    return p.Fail("model_space: " + why);
  }

  if (!j.contains("pelvis")) return p.Fail("'pelvis' (the body joint) is missing");
  if (!p.Joint(j["pelvis"], &r.pelvis, "pelvis")) return false;

  if (!j.contains("legs") || !j["legs"].is_array() || j["legs"].empty()) {
    return p.Fail("'legs' must be a non-empty array");
  }
  int max_group = -1;
  for (size_t i = 0; i < j["legs"].size(); ++i) {
    const json& lj = j["legs"][i];
    LegProfile leg;
    const std::string where = "legs[" + std::to_string(i) + "]";
    if (!p.Chain(lj, where, 3, &leg.chain)) return false;
    if (!lj.contains("phase_group") || !lj["phase_group"].is_number_integer()) {
      return p.Fail(where + ": 'phase_group' (integer) is missing");
    }
    leg.phase_group = lj["phase_group"].get<int>();
    if (leg.phase_group < 0 || leg.phase_group >= kMaxPhaseGroups) {
      return p.Fail(where + ": 'phase_group' must be in 0.." + std::to_string(kMaxPhaseGroups - 1));
    }
    if (lj.contains("toe")) {
      if (!p.Joint(lj["toe"], &leg.toe, where)) return false;
      if (skeleton.parents[leg.toe] != leg.chain.joints.back()) {
        return p.Fail(where + ": toe '" + skeleton.joint_names[leg.toe] + "' is not a child of '" +
                      skeleton.joint_names[leg.chain.joints.back()] + "' in " + skeleton_path);
      }
    }
    max_group = std::max(max_group, leg.phase_group);
    r.legs.push_back(std::move(leg));
  }
  r.phase_group_count = max_group + 1;
  for (int g = 0; g < r.phase_group_count; ++g) {
    bool used = false;
    for (const LegProfile& leg : r.legs)
      used = used || leg.phase_group == g;
    if (!used) return p.Fail("phase group " + std::to_string(g) + " has no legs");
  }

  if (j.contains("gait")) {
    const json& g = j["gait"];
    GaitProfile& gp = r.gait;
    if (!g.is_object()) return p.Fail("'gait' must be an object");
    if (!p.Number(g, "step_height", &gp.step_height, "gait", 0.0f, 2.0f) ||
        !p.Number(g, "swing_time_slow", &gp.swing_time_slow, "gait", 0.05f, 2.0f) ||
        !p.Number(g, "swing_time_fast", &gp.swing_time_fast, "gait", 0.05f, 2.0f) ||
        !p.Number(g, "run_speed", &gp.run_speed, "gait", 0.1f, 100.0f) ||
        !p.Number(g, "idle_threshold", &gp.idle_threshold, "gait", 0.0f, 2.0f) ||
        !p.Number(g, "stop_speed", &gp.stop_speed, "gait", 0.0f, 10.0f) ||
        !p.Number(g, "body_rate", &gp.body_rate, "gait", 0.1f, 1000.0f) ||
        !p.Number(g, "max_lift", &gp.max_lift, "gait", 0.0f, 5.0f) ||
        !p.Number(g, "max_drop", &gp.max_drop, "gait", 0.0f, 5.0f) ||
        !p.Number(g, "fall_speed", &gp.fall_speed, "gait", 0.01f, 100.0f) ||
        !p.Number(g, "ray_up", &gp.ray_up, "gait", 0.0f, 10.0f) ||
        !p.Number(g, "ray_down", &gp.ray_down, "gait", 0.01f, 10.0f) ||
        !p.Number(g, "reach", &gp.reach, "gait", 0.1f, 1.0f) ||
        !p.Number(g, "min_leg_height", &gp.min_leg_height, "gait", 0.0f, 1.0f) ||
        !p.Number(g, "swing_clearance", &gp.swing_clearance, "gait", 0.0f, 1.0f) ||
        !p.Number(g, "tread_margin", &gp.tread_margin, "gait", 0.0f, 1.0f)) {
      return false;
    }
    float tilt_deg = glm::degrees(gp.foot_max_tilt);
    if (!p.Number(g, "foot_max_tilt_deg", &tilt_deg, "gait", 0.0f, 90.0f)) return false;
    gp.foot_max_tilt = glm::radians(tilt_deg);
  }

  if (j.contains("aim_arm")) {
    r.has_aim_arm = true;
    if (!p.Chain(j["aim_arm"], "aim_arm", 3, &r.aim_arm.chain)) return false;
    if (!p.Number(j["aim_arm"], "reach", &r.aim_arm.reach, "aim_arm", 0.1f, 1.0f)) return false;
  }
  if (j.contains("muzzle")) {
    r.has_muzzle = true;
    if (!p.Socket(j["muzzle"], "muzzle", &r.muzzle)) return false;
  }
  if (r.has_aim_arm != r.has_muzzle) return p.Fail("'aim_arm' and 'muzzle' go together");
  if (r.has_muzzle) {
    // The muzzle must ride on the aim hand: that joint or a descendant of it.
    int a = r.muzzle.joint;
    while (a >= 0 && a != r.aim_arm.chain.joints.back())
      a = skeleton.parents[a];
    if (a < 0) return p.Fail("muzzle: joint must be the aim arm's hand or below it");
  }
  if (j.contains("support_arm")) {
    r.has_support_arm = true;
    if (!r.has_aim_arm) return p.Fail("'support_arm' needs an 'aim_arm'");
    const json& s = j["support_arm"];
    if (!p.Chain(s, "support_arm", 3, &r.support_arm.chain)) return false;
    if (!s.contains("grip")) return p.Fail("support_arm: 'grip' is missing");
    if (!p.Socket(s["grip"], "support_arm.grip", &r.support_grip)) return false;
  }
  if (j.contains("tail")) {
    r.has_tail = true;
    const json& t = j["tail"];
    TailProfile& tp = r.tail;
    if (!p.Chain(t, "tail", 2, &tp.chain)) return false;
    if (tp.chain.joints.size() > static_cast<size_t>(kMaxTailJoints)) {
      return p.Fail("tail: at most " + std::to_string(kMaxTailJoints) + " joints");
    }
    if (t.contains("max_stretch")) {
      return p.Fail(
          "tail: 'max_stretch' is no longer read; 'max_deflection' (metres a joint may be from "
          "its rest place beside its parent) replaces it");
    }
    if (!p.Number(t, "stiffness", &tp.stiffness, "tail", 0.0f, 1e5f) ||
        !p.Number(t, "damping", &tp.damping, "tail", 0.0f, 1e4f) ||
        !p.Number(t, "max_deflection", &tp.max_deflection, "tail", 0.0f, 10.0f) ||
        !p.Number(t, "gravity", &tp.gravity, "tail", -100.0f, 100.0f) ||
        !p.Number(t, "vertical_inertia", &tp.vertical_inertia, "tail", 0.0f, 1.0f) ||
        !p.Number(t, "clearance", &tp.clearance, "tail", 0.0f, 1.0f) ||
        !p.Number(t, "substep", &tp.substep, "tail", 1e-4f, 0.1f)) {
      return false;
    }
    // Semi-implicit Euler's stability bound for the sub-step (tail_spring.hpp).
    const float h = tp.substep;
    if (!(h * tp.damping < 2.0f && h * h * tp.stiffness + 2.0f * h * tp.damping < 4.0f)) {
      return p.Fail("tail: substep " + std::to_string(h) + " s is unstable with stiffness " +
                    std::to_string(tp.stiffness) + " and damping " + std::to_string(tp.damping) +
                    " (needs substep * damping < 2 and substep^2 * stiffness + 2 * substep * "
                    "damping < 4)");
    }
  }
  if (j.contains("spine")) {
    r.has_spine = true;
    if (!p.TurnChain(j["spine"], "spine", false, &r.spine)) return false;
  }
  if (j.contains("look")) {
    r.has_look = true;
    if (!p.TurnChain(j["look"], "look", true, &r.look)) return false;
  }

  // A joint driven by two chains would be solved twice with different goals.
  std::vector<int> owner(skeleton.JointCount(), 0);
  auto claim = [&](const std::vector<int>& joints, const std::string& what) {
    for (int jt : joints) {
      if (owner[jt]++) {
        return p.Fail(what + ": joint '" + skeleton.joint_names[jt] + "' is in two chains");
      }
    }
    return true;
  };
  for (const LegProfile& leg : r.legs) {
    if (!claim(leg.chain.joints, leg.chain.name)) return false;
    if (leg.toe >= 0 && !claim({leg.toe}, leg.chain.name + ".toe")) return false;
  }
  if (r.has_aim_arm && !claim(r.aim_arm.chain.joints, "aim_arm")) return false;
  if (r.has_support_arm && !claim(r.support_arm.chain.joints, "support_arm")) return false;
  if (r.has_tail && !claim(r.tail.chain.joints, "tail")) return false;
  if (r.has_spine && !claim(r.spine.joints, "spine")) return false;
  if (r.has_look && !claim(r.look.joints, "look")) return false;

  *out = std::move(r);
  return true;
}
}  // namespace

bool ParseRigProfile(const std::string& json_text, const std::string& path,
                     const Skeleton& skeleton, const std::string& skeleton_path, RigProfile* out,
                     std::string* error) {
  // A value of the wrong JSON type makes nlohmann throw; that is a bad file, not a crash.
  try {
    return ParseRigProfileUnchecked(json_text, path, skeleton, skeleton_path, out, error);
  } catch (const nlohmann::json::exception& e) {
    *error = path + ": " + e.what();
    return false;
  }
}

}  // namespace howl
