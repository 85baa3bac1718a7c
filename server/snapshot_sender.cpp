// Snapshots: the world quantized once per snapshot tick, then per client its own view (input
// ack, own ground normal) delta-encoded against the newest snapshot it acknowledged. When nothing
// but the ack changed, only a heartbeat goes out.
#include "server/server.hpp"

namespace howl {
namespace {

// Snapshots kept per client as possible delta baselines (as Quake 3's PACKET_BACKUP).
constexpr size_t kSnapshotHistory = 32;
constexpr double kQuietSnapshotInterval_s = 0.25;

}  // namespace

SnapshotFrame Server::WorldFrame() const {
  SnapshotFrame frame;
  frame.tick = static_cast<uint32_t>(tick_);
  frame.round = match_->Round();
  frame.phase = match_->Phase();
  frame.phase_ms_left = static_cast<uint16_t>(match_->PhaseTimeLeft(Now()) * 1000.0);
  frame.active_targets = match_->ActiveMask();
  for (const Client& c : clients_) {
    if (!c.Playing()) continue;
    EntityState e;
    e.id = c.id;
    for (int i = 0; i < 3; ++i) {
      e.pos[i] = QuantizeCoord(c.move.position[i]);
      e.vel[i] = QuantizeCoord(c.move.velocity[i]);
      e.aim[i] = QuantizeAim(c.aim_point[i]);
    }
    e.yaw = QuantizeYaw(c.yaw);
    e.flags = c.move.grounded ? kSnapGrounded : 0;
    const PlayerScore score = match_->ScoreOf(c.id);
    e.score = score.total;
    e.round_score = score.round;
    frame.entities.push_back(e);
  }
  for (const TargetSpec& t : level_.targets) {
    const glm::vec3 pos = TargetPositionAt(t, Now());
    TargetSnap ts;
    for (int i = 0; i < 3; ++i)
      ts.pos[i] = QuantizeCoord(pos[i]);
    frame.targets.push_back(ts);
  }
  return frame;
}

void Server::SendSnapshots() {
  const SnapshotFrame frame = WorldFrame();
  std::vector<TargetSnap> rails;
  PredictTargets(level_, frame.tick, config_.tick_rate, &rails);
  const EntityState default_entity{};
  for (Client& c : clients_) {
    if (!c.Playing()) continue;
    SnapshotFrame own = frame;
    own.last_input = c.last_input;
    for (EntityState& e : own.entities) {
      for (int i = 0; i < 3; ++i) {
        e.normal[i] =
            e.id == c.id ? QuantizeNormal(c.move.ground_normal[i]) : default_entity.normal[i];
      }
    }
    // When nothing but the input ack changed since the last snapshot to this client, a
    // heartbeat every kQuietSnapshotInterval_s is enough (idle matches cost little).
    if (!c.sent.empty()) {
      const SnapshotFrame& prev = c.sent.back();
      // Targets on their rails do not count: clients compute rail positions from the level.
      const bool targets_on_rails = own.targets == rails;
      const bool quiet = prev.entities == own.entities &&
                         (prev.targets == own.targets || targets_on_rails) &&
                         prev.active_targets == own.active_targets && prev.round == own.round &&
                         prev.phase == own.phase && prev.phase_ms_left == own.phase_ms_left;
      if (quiet && static_cast<double>(own.tick - prev.tick) <
                       kQuietSnapshotInterval_s * config_.tick_rate) {
        continue;
      }
    }
    // The newest snapshot the client acknowledged is the baseline, if it is still kept.
    const SnapshotFrame* baseline = nullptr;
    for (const SnapshotFrame& sent : c.sent) {
      if (sent.tick == c.acked_tick) baseline = &sent;
    }
    Snapshot msg;
    msg.server_tick = own.tick;
    msg.baseline_tick = baseline != nullptr ? baseline->tick : 0;
    EncodeSnapshotFrame(own, baseline, c.id, config_.tick_rate, &msg.payload, rails);
    if (baseline == nullptr) ++stats_.full_snapshots;
    stats_.snapshot_bytes += msg.payload.size();
    SendTo(c, msg);
    ++stats_.snapshots_sent;
    c.sent.push_back(std::move(own));
    while (c.sent.size() > kSnapshotHistory)
      c.sent.pop_front();
  }
}

}  // namespace howl
