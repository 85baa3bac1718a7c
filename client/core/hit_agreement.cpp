#include "client/core/hit_agreement.hpp"

#include <vector>

#include "common/sim/hitscan.hpp"
#include "common/world/level.hpp"

namespace howl {
namespace {

constexpr size_t kMaxRemembered = 64;

}  // namespace

void HitAgreement::OnFire(const CollisionWorld& world, const MoveParams& params, const Level* level,
                          const WorldView& view, const GunPose& gun, const InputCmd& cmd) {
  std::vector<ShotTarget> targets;
  for (size_t i = 0; i < view.targets.size(); ++i) {
    const bool known = level != nullptr && i < level->targets.size();
    targets.push_back({view.targets[i].position,
                       known ? level->targets[i].radius : TargetSpec::kDefaultTargetRadius});
  }
  std::vector<ShotPlayer> players;
  for (const PlayerView& p : view.players) {
    if (!p.is_local) players.push_back({p.id, p.position});
  }
  ShotResult result;
  if (!ResolveShot(world, params, gun, targets, players, &result)) return;
  if (result.hit != HitKind::kTarget && result.hit != HitKind::kPlayer) return;
  ++view_hits_;
  shots_.push_back({cmd.sequence, result.hit, result.index});
  while (shots_.size() > kMaxRemembered)
    shots_.pop_front();
}

void HitAgreement::OnServerShot(const ShotEvent& shot) {
  for (const ViewShot& v : shots_) {
    if (v.sequence == shot.input_sequence && v.hit == shot.hit && v.index == shot.hit_index) {
      ++confirmed_;
    }
  }
}

}  // namespace howl
