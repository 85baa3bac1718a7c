// Snapshots: the world quantized once per snapshot tick and shared by every client's history;
// per client only its own view (input ack, own ground normal) is kept. Each client's snapshot is
// delta-encoded against the newest one it acknowledged, with what clients holding the same
// baseline share encoded once (SnapshotFanout). When nothing but the ack changed, only a
// heartbeat goes out.
#include "server/server.hpp"

#include <algorithm>
#include <memory>
#include <optional>
#include <span>

namespace howl {
namespace {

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
    e.flags = static_cast<uint8_t>((c.move.grounded ? kSnapGrounded : 0) |
                                   (c.spawn_parity ? kSnapSpawnParity : 0));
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
  const auto world = std::make_shared<const SnapshotFrame>(WorldFrame());
  PredictTargets(level_, world->tick, config_.tick_rate, &rails_);
  // Targets on their rails do not count as changes: clients compute rail positions themselves.
  const bool targets_on_rails = world->targets == rails_;
  fanout_.Begin(*world, config_.tick_rate, rails_);
  Snapshot msg;
  // The history a recipient needs holds the earlier snapshot ticks it has not acknowledged:
  // acknowledging a tick says it holds that snapshot and, through the histories that came with
  // the ones before, every earlier one. On a short round trip that is none or one; it is
  // encoded once per length, for every recipient that needs that many. A recording keeps them
  // all.
  for (auto& h : histories_)
    h.reset();
  auto history_of = [&](size_t count) -> const std::vector<uint8_t>& {
    std::optional<std::vector<uint8_t>>& h = histories_[count];
    if (!h) {
      h.emplace();
      if (count > 0) {
        EncodeSnapshotHistory(*world, std::span(recent_worlds_).first(count), config_.tick_rate,
                              &*h);
      }
    }
    return *h;
  };
  if (recorder_.Recording()) {
    recorder_.Snapshot(Now(), world, config_.tick_rate, rails_, history_of(recent_worlds_.size()));
  }
  const SnapshotFrame* quiet_frame = nullptr;
  bool world_quiet = false;
  for (Client& c : clients_) {
    if (!c.Playing()) continue;
    RecipientState self;
    self.last_input = c.last_input;
    for (int i = 0; i < 3; ++i)
      self.own_normal[i] = QuantizeNormal(c.move.ground_normal[i]);
    // When nothing but the input ack changed since the last snapshot to this client, a
    // heartbeat every kQuietSnapshotInterval_s is enough (idle matches cost little).
    if (!c.sent.empty()) {
      const SentSnapshot& last = c.sent.back();
      // Most clients got the same last frame, so the world's half of the test runs once.
      if (last.world.get() != quiet_frame) {
        const SnapshotFrame& prev = *last.world;
        quiet_frame = last.world.get();
        world_quiet = prev.entities == world->entities &&
                      (prev.targets == world->targets || targets_on_rails) &&
                      prev.active_targets == world->active_targets && prev.round == world->round &&
                      prev.phase == world->phase && prev.phase_ms_left == world->phase_ms_left;
      }
      const bool quiet =
          world_quiet && std::equal(self.own_normal, self.own_normal + 3, last.self.own_normal);
      if (quiet && static_cast<double>(world->tick - last.tick) <
                       kQuietSnapshotInterval_s * config_.tick_rate) {
        continue;
      }
    }
    // The newest snapshot the client acknowledged is the baseline, if it is still kept.
    const SentSnapshot* baseline = nullptr;
    for (size_t i = c.sent.size(); i-- > 0 && c.sent[i].tick >= c.acked_tick;) {
      if (c.sent[i].tick == c.acked_tick) baseline = &c.sent[i];
    }
    fanout_.Encode(c.id, self, baseline != nullptr ? baseline->world.get() : nullptr,
                   baseline != nullptr ? baseline->self : RecipientState{}, &snapshot_payload_);
    size_t unacknowledged = 0;
    while (unacknowledged < recent_worlds_.size() &&
           recent_worlds_[unacknowledged].tick > c.acked_tick)
      ++unacknowledged;
    msg.history = history_of(unacknowledged);
    msg.server_tick = world->tick;
    msg.baseline_tick = baseline != nullptr ? baseline->world->tick : 0;
    msg.payload.swap(snapshot_payload_);
    if (baseline == nullptr) ++stats_.full_snapshots;
    stats_.snapshot_bytes += msg.payload.size() + msg.history.size();
    stats_.snapshot_history_bytes += msg.history.size();
    SendTo(c, msg);
    msg.payload.swap(snapshot_payload_);  // the buffer's capacity serves the next client
    ++stats_.snapshots_sent;
    c.sent.push_back({world->tick, world, self});
  }
  SnapshotFrame players_only;
  players_only.tick = world->tick;
  players_only.entities = world->entities;
  recent_worlds_.insert(recent_worlds_.begin(), std::move(players_only));
  if (recent_worlds_.size() > kMaxHistoryFrames) recent_worlds_.pop_back();
}

}  // namespace howl
