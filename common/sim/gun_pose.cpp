#include "common/sim/gun_pose.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "common/core/finite.hpp"
#include "common/sim/movement.hpp"

namespace howl {

GunPose ComputeGunPose(const glm::vec3& feet, float yaw, const glm::vec3& aim_point,
                       const GunMount& mount) {
  const glm::vec3 forward = YawForward(yaw), right = YawRight(yaw), up(0.0f, 1.0f, 0.0f);
  GunPose g;
  g.pivot = feet + right * mount.pivot.x + up * mount.pivot.y + forward * mount.pivot.z;
  // The aim in the yaw frame as yaw (to the right of the facing) and pitch (up).
  const glm::vec3 to = aim_point - g.pivot;
  const float along = glm::dot(to, forward), across = glm::dot(to, right);
  const float horizontal = std::sqrt(along * along + across * across);
  float aim_yaw = 0.0f, aim_pitch = 0.0f;
  if (Finite(to) && (horizontal > 1e-4f || std::abs(to.y) > 1e-4f)) {
    aim_yaw = std::atan2(across, along);
    aim_pitch = std::atan2(to.y, horizontal);
  }
  aim_yaw = std::clamp(aim_yaw, -mount.max_yaw, mount.max_yaw);
  aim_pitch = std::clamp(aim_pitch, -mount.max_pitch, mount.max_pitch);
  const float cp = std::cos(aim_pitch), sp = std::sin(aim_pitch);
  const glm::vec3 flat = forward * std::cos(aim_yaw) + right * std::sin(aim_yaw);
  g.forward = glm::normalize(flat * cp + up * sp);
  g.up = glm::normalize(up * cp - flat * sp);
  g.muzzle = g.pivot + g.forward * mount.reach;
  return g;
}

float FacingForAim(const glm::vec3& feet, float yaw, const glm::vec3& aim_point,
                   const GunMount& mount, float margin) {
  // From the pivot's height over the feet; the pivot's own offset in the yaw frame is small
  // beside the margin.
  const glm::vec3 to = aim_point - feet;
  if (!Finite(to) || !std::isfinite(yaw) || to.x * to.x + to.z * to.z < 1e-4f) return yaw;
  const float aim_yaw = std::atan2(to.x, to.z);
  const float off = std::remainder(aim_yaw - yaw, 6.283185307179586f);
  const float limit = std::max(mount.max_yaw - margin, 0.0f);
  if (std::abs(off) <= limit) return yaw;
  return aim_yaw - std::copysign(limit, off);
}

}  // namespace howl
