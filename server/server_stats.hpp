// What the server counts: refusals, violations by kind, snapshots and their bytes. Printed as
// one `stats` line at exit.
#pragma once

#include <cstdint>
#include <string>

namespace howl {

// Why an input or message from a client was refused. Each is counted per client and in total.
enum class Violation : uint8_t {
  kInputFromFuture,  // a sequence further ahead than the time since its first input allows
  kFireTooFast,      // fire inside the cooldown
  kStaleAck,         // acknowledges a snapshot that was never sent
  kBadInputField,    // a field value no honest client sends
  kCount,
};
const char* ViolationName(Violation v);

struct ServerStats {
  uint64_t ticks = 0;
  uint64_t snapshots_sent = 0;
  uint64_t shots = 0;
  uint64_t malformed_packets = 0;
  uint64_t refused = 0;
  uint64_t violations[static_cast<size_t>(Violation::kCount)] = {};
  uint64_t abuse_drops = 0;
  uint64_t half_open_reset = 0;  // handshakes abandoned by the peer, reset by the transport
  uint64_t rounds_logged = 0;
  uint64_t snapshot_bytes = 0;          // payload bytes of every snapshot sent, history included
  uint64_t snapshot_history_bytes = 0;  // of those, the snapshot history's
  uint64_t full_snapshots = 0;          // sent without a baseline
  // The transport's batched datagrams and the system calls that moved them (TransportStats).
  uint64_t datagrams_out = 0, send_calls = 0, datagrams_in = 0, receive_calls = 0;
};

// "stats ticks=... violations..." with the caller's wall and CPU seconds.
std::string FormatStats(const ServerStats& stats, double wall_s, double cpu_s);

// "name=count ..." for each violation kind.
std::string FormatViolations(const uint32_t (&counts)[static_cast<size_t>(Violation::kCount)]);

}  // namespace howl
