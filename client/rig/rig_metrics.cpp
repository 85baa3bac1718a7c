#include "client/rig/rig_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/geometric.hpp>

#include "common/anim/character.hpp"
#include "common/core/finite.hpp"
#include "common/world/collision.hpp"

namespace howl {
namespace {

constexpr float kDegPerRad = 57.2957795f;

float AngleBetween(const glm::vec3& a, const glm::vec3& b) {
  const float la = glm::length(a), lb = glm::length(b);
  if (la < 1e-9f || lb < 1e-9f) return 0.0f;
  return std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0f, 1.0f));
}

bool FrameFinite(const WalkFrame& f) {
  if (!f.finite || !std::isfinite(f.roll_error_rad) || !std::isfinite(f.aim_error_rad) ||
      !std::isfinite(f.grip_error_m) || !std::isfinite(f.grip_reach_m)) {
    return false;
  }
  for (const WalkLegFrame& leg : f.legs) {
    if (!Finite(leg.foot_up)) return false;
    for (const glm::vec3& p : leg.joints)
      if (!Finite(p)) return false;
  }
  return true;
}

std::string WhereName(const RigShape::Leg& leg, int where) {
  if (where < 0) return "";
  const size_t k = static_cast<size_t>(where / 2);
  if (where % 2 == 0) return k < leg.joint_names.size() ? leg.joint_names[k] : "?";
  if (k + 1 >= leg.joint_names.size()) return "?";
  return "bone " + leg.joint_names[k] + "-" + leg.joint_names[k + 1];
}

}  // namespace

RigShape ShapeOf(const CharacterRig& rig) {
  RigShape s;
  const Skeleton& sk = rig.skeleton();
  for (const ChainRuntime& c : rig.legs()) {
    RigShape::Leg leg;
    leg.name = c.name;
    for (int j : c.joints)
      leg.joint_names.push_back(sk.joint_names[j]);
    s.legs.push_back(std::move(leg));
  }
  s.has_muzzle = rig.profile().has_muzzle;
  if (const ChainRuntime* support = rig.support_arm()) {
    s.has_support_arm = true;
    s.support_length_m = support->length;
  }
  return s;
}

float ChainPenetration(const CollisionWorld& world, std::span<const glm::vec3> joints, int* where) {
  float deepest = 0.0f;
  int at = -1;
  auto probe = [&](const glm::vec3& p, int code) {
    const float d = world.PointDepth(p, kPenetrationSearch_m);
    if (d > deepest) {
      deepest = d;
      at = code;
    }
  };
  for (size_t k = 0; k < joints.size(); ++k) {
    probe(joints[k], static_cast<int>(2 * k));
    if (k + 1 == joints.size()) break;
    const glm::vec3 a = joints[k], b = joints[k + 1];
    const int n = static_cast<int>(std::ceil(glm::length(b - a) / kBoneSampleSpacing_m));
    for (int s = 1; s < n; ++s) {
      probe(a + (b - a) * (static_cast<float>(s) / static_cast<float>(n)),
            static_cast<int>(2 * k + 1));
    }
  }
  if (where) *where = at;
  return deepest;
}

RigMeter::RigMeter(RigShape shape, const CollisionWorld* world)
    : shape_(std::move(shape)), world_(world) {
  m_.has_aim = shape_.has_muzzle;
  m_.has_support_arm = shape_.has_support_arm;
  const size_t legs = shape_.legs.size();
  m_.legs.resize(legs);
  for (size_t i = 0; i < legs; ++i)
    m_.legs[i].name = shape_.legs[i].name;
  m_.overall.name = "all legs";
  stance_start_.resize(legs);
  planted_before_.assign(legs, 0);
}

void RigMeter::Break() {
  std::fill(planted_before_.begin(), planted_before_.end(), 0);
}

void RigMeter::Add(const WalkFrame& f, std::vector<LegFrameMeasure>* per_leg) {
  const CollisionWorld& world = *world_;
  const size_t legs = shape_.legs.size();
  ++m_.frames;
  if (per_leg) per_leg->assign(legs, LegFrameMeasure{});
  bool shaped = f.legs.size() == legs;
  for (size_t i = 0; shaped && i < legs; ++i) {
    shaped =
        !f.legs[i].joints.empty() && f.legs[i].joints.size() == shape_.legs[i].joint_names.size();
  }
  if (!shaped || !FrameFinite(f)) {
    ++m_.non_finite_frames;
    Break();
    return;
  }
  for (size_t i = 0; i < legs; ++i) {
    const WalkLegFrame& leg = f.legs[i];
    LegMetrics& lm = m_.legs[i];
    LegFrameMeasure fm;
    const glm::vec3 foot = leg.joints.back();
    if (leg.planted && !planted_before_[i]) {
      stance_start_[i] = foot;
      ++lm.stances;
    } else if (leg.planted) {
      const float slide = glm::length(foot - stance_start_[i]);
      if (slide > lm.max_slide_m) {
        lm.max_slide_m = slide;
        lm.max_slide_frame = f.frame;
      }
    }
    planted_before_[i] = leg.planted ? 1 : 0;

    fm.depth_m = ChainPenetration(world, leg.joints, &fm.depth_point);
    if (fm.depth_m > lm.max_penetration_m) {
      lm.max_penetration_m = fm.depth_m;
      lm.max_penetration_frame = f.frame;
      lm.max_penetration_where = WhereName(shape_.legs[i], fm.depth_point);
      lm.max_penetration_root = f.root;
    }

    if (leg.planted) {
      RayHit hit;
      const glm::vec3 origin = foot + glm::vec3(0.0f, kGroundRayAbove_m, 0.0f);
      if (world.Raycast(origin, glm::vec3(0, -1, 0), kGroundRayLength_m, &hit)) {
        fm.ground_found = true;
        fm.ground_normal = hit.normal.y >= 0.0f ? hit.normal : -hit.normal;
        fm.foot_angle_rad = AngleBetween(leg.foot_up, fm.ground_normal);
        fm.on_ramp = AngleBetween(fm.ground_normal, glm::vec3(0, 1, 0)) > kRampMinSlope_rad;
        if (fm.on_ramp) {
          ++lm.ramp_planted_frames;
          if (fm.foot_angle_rad > lm.max_ramp_foot_angle_rad) {
            lm.max_ramp_foot_angle_rad = fm.foot_angle_rad;
            lm.max_ramp_foot_angle_frame = f.frame;
          }
        }
      }
    }
    if (per_leg) (*per_leg)[i] = fm;
  }

  if (f.roll_error_rad > m_.max_roll_rad) {
    m_.max_roll_rad = f.roll_error_rad;
    m_.max_roll_frame = f.frame;
  }
  if (shape_.has_muzzle && f.aiming) {
    ++m_.aiming_frames;
    if (f.aim_error_rad > m_.max_aim_rad) {
      m_.max_aim_rad = f.aim_error_rad;
      m_.max_aim_frame = f.frame;
    }
  }
  if (shape_.has_support_arm && f.support_held) {
    ++m_.held_frames;
    m_.max_grip_m = std::max(m_.max_grip_m, f.grip_error_m);
    if (f.grip_reach_m <= shape_.support_length_m) {
      ++m_.reachable_frames;
      if (f.grip_error_m > m_.max_grip_reachable_m) {
        m_.max_grip_reachable_m = f.grip_error_m;
        m_.max_grip_reachable_frame = f.frame;
      }
    }
  }
}

RigMetrics RigMeter::Result() const {
  RigMetrics m = m_;
  LegMetrics& all = m.overall;
  for (size_t i = 0; i < m.legs.size(); ++i) {
    const LegMetrics& lm = m.legs[i];
    all.stances += lm.stances;
    all.ramp_planted_frames += lm.ramp_planted_frames;
    if (lm.max_slide_m > all.max_slide_m) {
      all.max_slide_m = lm.max_slide_m;
      all.max_slide_frame = lm.max_slide_frame;
    }
    if (lm.max_penetration_m > all.max_penetration_m) {
      all.max_penetration_m = lm.max_penetration_m;
      all.max_penetration_frame = lm.max_penetration_frame;
      all.max_penetration_where = lm.max_penetration_where;
      all.max_penetration_root = lm.max_penetration_root;
      m.max_penetration_leg = static_cast<int>(i);
    }
    if (lm.max_ramp_foot_angle_rad > all.max_ramp_foot_angle_rad) {
      all.max_ramp_foot_angle_rad = lm.max_ramp_foot_angle_rad;
      all.max_ramp_foot_angle_frame = lm.max_ramp_foot_angle_frame;
    }
  }
  return m;
}

RigMetrics MeasureWalk(const RigShape& shape, const CollisionWorld& world,
                       std::span<const WalkFrame> frames,
                       std::vector<std::vector<LegFrameMeasure>>* per_frame) {
  RigMeter meter(shape, &world);
  if (per_frame) per_frame->assign(frames.size(), {});
  for (size_t fi = 0; fi < frames.size(); ++fi)
    meter.Add(frames[fi], per_frame ? &(*per_frame)[fi] : nullptr);
  return meter.Result();
}

std::vector<Bar> EvaluateBars(const RigMetrics& m) {
  std::vector<Bar> bars;
  auto add = [&](const char* name, const char* unit, float value, float limit, bool inclusive,
                 bool applies) {
    Bar b;
    b.name = name;
    b.unit = unit;
    b.value = value;
    b.limit = limit;
    b.inclusive = inclusive;
    b.applies = applies;
    b.pass = !applies || (inclusive ? value <= limit : value < limit);
    bars.push_back(std::move(b));
  };
  add("penetration", "mm", m.overall.max_penetration_m * 1e3f, 10.0f, true, true);
  add("slide", "mm", m.overall.max_slide_m * 1e3f, 1.0f, true, true);
  add("roll", "deg", m.max_roll_rad * kDegPerRad, 0.1f, false, true);
  add("aim", "deg", m.max_aim_rad * kDegPerRad, 0.1f, false, m.has_aim && m.aiming_frames > 0);
  add("foot_angle", "deg", m.overall.max_ramp_foot_angle_rad * kDegPerRad, 5.0f, true, true);
  add("grip", "mm", m.max_grip_reachable_m * 1e3f, 10.0f, true, m.has_support_arm);
  add("non_finite", "frames", static_cast<float>(m.non_finite_frames), 0.0f, true, true);
  return bars;
}

}  // namespace howl
