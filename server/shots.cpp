// A player's tick of simulation and its shots: movement through the shared step, the fire
// cooldown, hit-scan against the world as the shooter saw it (lag compensation), and the match
// events a hit produces, logged, persisted and broadcast.
#include <algorithm>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "common/core/log.hpp"
#include "common/sim/hitscan.hpp"
#include "common/sim/movement_step.hpp"
#include "server/server.hpp"

namespace howl {

namespace {

std::string Fixed1(float value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", static_cast<double>(value));
  return text;
}

}  // namespace

void Server::SimulateInput(Client& client, const InputCmd& cmd) {
  StepPlayer(world_, move_params_, cmd, &client.move);
  client.yaw = DequantizeYaw(cmd.yaw);
  client.aim_point = AimPoint(cmd);
  client.last_input = cmd.sequence;
  if ((cmd.buttons & kButtonFire) != 0) Fire(client, cmd);
}

void Server::Fire(Client& client, const InputCmd& cmd) {
  // The cooldown counts the shooter's input sequence (its clock, bounded by the server's), so
  // jitter or a lost input never eats a legitimate shot.
  if (client.has_fired && cmd.sequence - client.last_fire_sequence < fire_cooldown_ticks_) {
    Reject(client, Violation::kFireTooFast);
    return;
  }
  const GunPose gun = ComputeGunPose(client.move.position, client.yaw, AimPoint(cmd));
  const glm::vec3 origin = gun.muzzle;
  // Lag compensation: moving targets and other players as the shooter saw them, at the view
  // time it reported, never further back than max_rewind_s. Static geometry is not rewound.
  double view_tick = static_cast<double>(tick_);
  if (config_.lag_compensation) {
    const double reported = static_cast<double>(cmd.view_time) / kViewTimeScale;
    const double earliest = static_cast<double>(tick_) - RewindCap() * config_.tick_rate;
    view_tick = std::clamp(reported, std::max(earliest, 0.0), static_cast<double>(tick_));
  }
  std::vector<ShotTarget> targets;
  targets.reserve(level_.targets.size());
  for (const TargetSpec& t : level_.targets) {
    targets.push_back({TargetPositionAt(t, view_tick / config_.tick_rate), t.radius});
  }
  std::vector<std::pair<uint8_t, glm::vec3>> present;
  for (const Client& c : clients_) {
    if (c.Playing()) present.emplace_back(c.id, c.move.position);
  }
  std::vector<ShotPlayer> players;
  history_.Rewind(view_tick, tick_, client.id, present, &players);
  ShotResult result;
  if (!ResolveShot(world_, move_params_, gun, targets, players, &result)) return;
  client.has_fired = true;
  client.last_fire_sequence = cmd.sequence;
  ++stats_.shots;

  ShotEvent shot;
  shot.shooter = client.id;
  shot.server_tick = static_cast<uint32_t>(tick_);
  shot.input_sequence = cmd.sequence;
  shot.origin = origin;
  shot.end = result.end;
  shot.hit = result.hit;
  shot.hit_index = result.index;
  Broadcast(Encode(shot), kChannelReliable);
  if (result.hit == HitKind::kTarget) {
    const size_t first = events_.size();
    match_->OnTargetHit(client.id, result.index, Now(), &events_);
    if (events_.size() > first) events_[first].distance_m = result.distance;
  }
}

void Server::ApplyMatchEvents() {
  for (const MatchEvent& e : events_) {
    switch (e.kind) {
      case MatchEvent::Kind::kScored: {
        const PlayerScore score = match_->ScoreOf(e.player);
        const Client& c = clients_[e.player];
        Log("score id=" + std::to_string(e.player) + " name=" + c.name +
            " target=" + level_.targets[e.target].name + " total=" + std::to_string(score.total) +
            " round_score=" + std::to_string(score.round) +
            " round=" + std::to_string(match_->Round()) + " distance=" + Fixed1(e.distance_m));
        ScoreEvent msg;
        msg.player = e.player;
        msg.target = e.target;
        msg.score = score.total;
        msg.round_score = score.round;
        Broadcast(Encode(msg), kChannelReliable);
        break;
      }
      case MatchEvent::Kind::kRoundEnded: {
        RoundEvent msg;
        msg.round = e.round;
        msg.phase = RoundPhase::kIntermission;
        msg.phase_ms = static_cast<uint16_t>(config_.intermission_s * 1000.0);
        std::string line = "round " + std::to_string(e.round) + " ended scores=";
        nlohmann::json record;
        record["time"] = UtcTimestamp();
        record["server"] = config_.name;
        record["level"] = config_.level_path;
        record["round"] = e.round;
        record["players"] = nlohmann::json::array();
        bool first = true;
        for (const auto& [id, score] : match_->Scores()) {
          msg.scores.push_back({id, clients_[id].name, score.round});
          line += (first ? "" : ",") + clients_[id].name + ":" + std::to_string(score.round);
          first = false;
          record["players"].push_back({{"id", id},
                                       {"name", clients_[id].name},
                                       {"round_score", score.round},
                                       {"total", score.total}});
        }
        // Persisted before it is announced, so every announced round is on disk.
        if (match_log_.IsOpen()) {
          std::string error;
          if (match_log_.Append(record.dump(), &error)) {
            ++stats_.rounds_logged;
          } else {
            Log("match log write failed: " + error);
          }
        }
        Log(line);
        Broadcast(Encode(msg), kChannelReliable);
        break;
      }
      case MatchEvent::Kind::kRoundStarted: {
        RoundEvent msg;
        msg.round = e.round;
        msg.phase = RoundPhase::kPlaying;
        Log("round " + std::to_string(e.round) + " started");
        Broadcast(Encode(msg), kChannelReliable);
        break;
      }
    }
  }
  events_.clear();
}

}  // namespace howl
