// Rig metrics: what a scripted walk's frame record says about a rig (feet sliding in stance,
// legs inside the level, bone roll, aim, support grip, feet against sloped ground), and the bars
// a rig must meet. World space, metres and radians unless a name says otherwise.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "client/rig/scripted_walk.hpp"

namespace howl {

class CharacterRig;
class CollisionWorld;

// What the metrics need to know of the rig besides the frame record.
struct RigShape {
  struct Leg {
    std::string name;
    std::vector<std::string> joint_names;  // the chain's joints, root first (WalkLegFrame order)
  };
  std::vector<Leg> legs;
  bool has_muzzle = false;
  bool has_support_arm = false;
  float support_length_m = 0.0f;  // sum of the support chain's bone lengths, metres
};
RigShape ShapeOf(const CharacterRig& rig);

// Sample spacing along a bone for the penetration metric, metres (a bone of length L gets
// ceil(L / kBoneSampleSpacing_m) - 1 inner samples besides its two joints).
inline constexpr float kBoneSampleSpacing_m = 0.02f;
// PointDepth's search radius, metres: deeper than any penetration worth reporting.
inline constexpr float kPenetrationSearch_m = 0.5f;
// Ground more than this far off vertical counts as a ramp, radians (2 degrees).
inline constexpr float kRampMinSlope_rad = 0.034906585f;
// The foot's ground ray starts this far above the foot joint, metres.
inline constexpr float kGroundRayAbove_m = 0.3f;
inline constexpr float kGroundRayLength_m = 2.0f;

// Per leg, per frame: what MeasureWalk derived from the world.
struct LegFrameMeasure {
  float depth_m = 0.0f;         // deepest joint or bone sample inside the level's solids
  int depth_point = -1;         // where: joint k of the chain is 2k, the bone from k to k+1 is 2k+1
  bool on_ramp = false;         // planted on ground steeper than kRampMinSlope_rad
  float foot_angle_rad = 0.0f;  // foot up vs ground normal, while planted (0 otherwise)
  glm::vec3 ground_normal{0.0f};  // under the foot (zero when the ray found nothing), world
  bool ground_found = false;
};

struct LegMetrics {
  std::string name;
  int stances = 0;
  float max_slide_m = 0.0f;  // worst planted-foot drift from where its stance began
  int max_slide_frame = -1;
  float max_penetration_m = 0.0f;
  int max_penetration_frame = -1;
  std::string max_penetration_where;     // joint name, or "bone A-B" for a sample between joints
  glm::vec3 max_penetration_root{0.0f};  // the character's feet then, world metres
  int ramp_planted_frames = 0;           // frames planted on a ramp
  float max_ramp_foot_angle_rad = 0.0f;  // worst foot-to-ground angle over those frames
  int max_ramp_foot_angle_frame = -1;
};

struct RigMetrics {
  int frames = 0;
  std::vector<LegMetrics> legs;
  // Over every leg: the worst of the per-leg figures, or their sum for counts.
  LegMetrics overall;
  int max_penetration_leg = -1;
  float max_roll_rad = 0.0f;
  int max_roll_frame = -1;
  bool has_aim = false;  // the rig has a muzzle
  int aiming_frames = 0;
  float max_aim_rad = 0.0f;  // over aiming frames
  int max_aim_frame = -1;
  bool has_support_arm = false;
  int held_frames = 0;       // support hand held its grip
  float max_grip_m = 0.0f;   // over every held frame
  int reachable_frames = 0;  // held, and the grip within the support chain's length of its root
  float max_grip_reachable_m = 0.0f;
  int max_grip_reachable_frame = -1;
  int non_finite_frames = 0;
};

// The metrics measured frame by frame, for a record too long to keep (a live match).
class RigMeter {
 public:
  // `world` must outlive the meter.
  RigMeter(RigShape shape, const CollisionWorld* world);
  // Measures one frame; writes its per-leg figures to *per_leg when it is not null.
  void Add(const WalkFrame& frame, std::vector<LegFrameMeasure>* per_leg = nullptr);
  // The record breaks here (the character was reset or went unanimated): the next planted frame
  // begins a new stance.
  void Break();
  RigMetrics Result() const;

 private:
  RigShape shape_;
  const CollisionWorld* world_;
  RigMetrics m_;                         // without `overall`, which Result() sums
  std::vector<glm::vec3> stance_start_;  // where each leg's current stance began, world metres
  std::vector<char> planted_before_;     // each leg was planted in the frame before
};

// Measures `frames` (one scripted walk of a rig shaped `shape`) against `world`. Writes the
// per-frame, per-leg figures to *per_frame (frames.size() rows of shape.legs.size()) when it is
// not null. Frames whose legs do not match the shape are counted as non-finite and skipped.
RigMetrics MeasureWalk(const RigShape& shape, const CollisionWorld& world,
                       std::span<const WalkFrame> frames,
                       std::vector<std::vector<LegFrameMeasure>>* per_frame = nullptr);

// Deepest point of a chain (joints and samples along each bone at most kBoneSampleSpacing_m
// apart) inside `world`'s solids, metres; *where gets the point's code as in
// LegFrameMeasure::depth_point (-1 when nothing is inside).
float ChainPenetration(const CollisionWorld& world, std::span<const glm::vec3> joints, int* where);

// One bar a rig must meet.
struct Bar {
  std::string name;  // e.g. "penetration"
  std::string unit;  // of value and limit, e.g. "mm"
  float value = 0.0f;
  float limit = 0.0f;
  bool inclusive = true;  // value may equal the limit
  bool applies = true;    // false: the rig has nothing this bar measures
  bool pass = true;
};

// The bars: penetration <= 10 mm; slide <= 1 mm per stance; roll < 0.1 deg; aim < 0.1 deg when
// the rig aims; foot-to-ground angle <= 5 deg planted on ramps; grip <= 10 mm where reachable
// (rigs with a support arm); no non-finite frames.
std::vector<Bar> EvaluateBars(const RigMetrics& m);

}  // namespace howl
