// The input guard: what a client may send. Inputs are checked against the client's own clock
// (no fast-forwarding), impossible field values and acks of unsent snapshots are refused and
// counted, and repeat offenders are dropped. Accepted inputs are queued and simulated at most
// one per tick, with a small credit for packets that arrive late.
#include <algorithm>

#include "server/server.hpp"

namespace howl {
namespace {

// Inputs a client may bank while its packets are late; bounds catch-up bursts so no client
// simulates faster than the tick rate over any window longer than this.
constexpr int kMaxInputCredit = 4;
// How far a client's input sequence may run ahead of the server's clock since its first input,
// seconds: network jitter and the first input's own delay.
constexpr double kSequenceSlack_s = 1.0;
// Violation score (each adds 1, halving every second) above which a client is dropped: a steady
// 30 violations per second gets there in about two seconds; honest clients make none.
constexpr double kAbuseScore = 60.0;

}  // namespace

void Server::HandleInput(Client& client, const InputPacket& packet) {
  std::vector<InputCmd>& inputs = decoded_inputs_;
  const char* error = nullptr;
  if (!DecodeInputs(packet.payload, &inputs, &error)) {
    ++stats_.malformed_packets;
    Drop(client, DisconnectReason::kMalformedPacket, error);
    return;
  }
  // An ack can only name a snapshot that was sent.
  if (packet.ack_tick > tick_) {
    Reject(client, Violation::kStaleAck);
    if (!client.Playing()) return;
  } else if (packet.ack_tick > client.acked_tick) {
    client.acked_tick = packet.ack_tick;
  }
  client.last_input_s = Now();
  if (!client.has_first_input) {
    client.has_first_input = true;
    client.first_sequence = inputs.front().sequence;
    client.first_input_clock = clock_ticks_;
    client.last_input = inputs.front().sequence - 1;
  }
  const uint64_t slack = static_cast<uint64_t>(kSequenceSlack_s * config_.tick_rate);
  const uint64_t allowed = static_cast<uint64_t>(client.first_sequence) +
                           (clock_ticks_ - client.first_input_clock) + slack;
  uint32_t newest = client.queue.empty() ? client.last_input : client.queue.back().sequence;
  for (const InputCmd& cmd : inputs) {
    if (cmd.sequence <= newest) continue;  // redundant copy of one we already have
    // Values an honest client never produces: axis -128 (QuantizeAxis stops at -127), unknown
    // buttons, a view time ahead of the server's present.
    if (cmd.forward == -128 || cmd.right == -128 || (cmd.buttons & ~kButtonFire) != 0 ||
        cmd.view_time > (tick_ + slack) * kViewTimeScale) {
      Reject(client, Violation::kBadInputField);
      if (!client.Playing()) return;
      newest = cmd.sequence;
      continue;
    }
    if (cmd.sequence > allowed) {
      // Time cannot be fast-forwarded: inputs ahead of the clock are refused, not simulated.
      Reject(client, Violation::kInputFromFuture);
      break;
    }
    client.queue.push_back(cmd);
    newest = cmd.sequence;
  }
}

void Server::RunInputs(Client& client) {
  client.input_credit = std::min(client.input_credit + 1, kMaxInputCredit);
  while (client.input_credit > 0 && !client.queue.empty()) {
    const InputCmd cmd = client.queue.front();
    client.queue.pop_front();
    --client.input_credit;
    SimulateInput(client, cmd);
    if (!client.Playing()) return;
  }
}

void Server::Reject(Client& client, Violation v) {
  const size_t k = static_cast<size_t>(v);
  ++client.violations[k];
  ++stats_.violations[k];
  ++client.unlogged_violations;
  client.violation_score += 1.0;
  if (Now() - client.last_violation_log_s >= 1.0) {
    Log("reject id=" + std::to_string(client.id) + " name=" + client.name +
        " addr=" + client.address + " reason=\"" + ViolationName(v) + "\" since_last_log=" +
        std::to_string(client.unlogged_violations) + " " + FormatViolations(client.violations));
    client.last_violation_log_s = Now();
    client.unlogged_violations = 0;
  }
  if (client.violation_score > kAbuseScore && client.Playing()) {
    ++stats_.abuse_drops;
    Drop(client, DisconnectReason::kAbuse, "repeated violations");
  }
}

}  // namespace howl
