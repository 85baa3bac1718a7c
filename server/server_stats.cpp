#include "server/server_stats.hpp"

#include <cstdio>

namespace howl {

const char* ViolationName(Violation v) {
  switch (v) {
    case Violation::kInputFromFuture:
      return "input_from_future";
    case Violation::kFireTooFast:
      return "fire_too_fast";
    case Violation::kStaleAck:
      return "bad_ack";
    case Violation::kBadInputField:
      return "bad_input_field";
    case Violation::kCount:
      break;
  }
  return "unknown";
}

std::string FormatViolations(const uint32_t (&counts)[static_cast<size_t>(Violation::kCount)]) {
  std::string out;
  for (size_t i = 0; i < static_cast<size_t>(Violation::kCount); ++i) {
    out += std::string(i == 0 ? "" : " ") + ViolationName(static_cast<Violation>(i)) + "=" +
           std::to_string(counts[i]);
  }
  return out;
}

std::string FormatStats(const ServerStats& s, double wall_s, double cpu_s) {
  char line[360];
  std::snprintf(line, sizeof(line),
                "stats ticks=%llu snapshots=%llu full_snapshots=%llu snapshot_payload_bytes=%llu "
                "snapshot_history_bytes=%llu shots=%llu malformed=%llu refused=%llu wall_s=%.2f "
                "cpu_s=%.3f cpu_pct=%.2f",
                static_cast<unsigned long long>(s.ticks),
                static_cast<unsigned long long>(s.snapshots_sent),
                static_cast<unsigned long long>(s.full_snapshots),
                static_cast<unsigned long long>(s.snapshot_bytes),
                static_cast<unsigned long long>(s.snapshot_history_bytes),
                static_cast<unsigned long long>(s.shots),
                static_cast<unsigned long long>(s.malformed_packets),
                static_cast<unsigned long long>(s.refused), wall_s, cpu_s,
                wall_s > 0 ? 100.0 * cpu_s / wall_s : 0.0);
  uint64_t rejected = 0;
  std::string violations;
  for (size_t i = 0; i < static_cast<size_t>(Violation::kCount); ++i) {
    rejected += s.violations[i];
    violations += std::string(" ") + ViolationName(static_cast<Violation>(i)) + "=" +
                  std::to_string(s.violations[i]);
  }
  return std::string(line) + " rejected=" + std::to_string(rejected) +
         " half_open_reset=" + std::to_string(s.half_open_reset) +
         " abuse_drops=" + std::to_string(s.abuse_drops) +
         " rounds_logged=" + std::to_string(s.rounds_logged) +
         " datagrams_out=" + std::to_string(s.datagrams_out) +
         " send_calls=" + std::to_string(s.send_calls) +
         " datagrams_in=" + std::to_string(s.datagrams_in) +
         " receive_calls=" + std::to_string(s.receive_calls) + violations;
}

}  // namespace howl
