// howl-server --record DIR: each match (from the first player joining an empty server to the
// last one leaving, or the shutdown) as a demo file, DIR/howl-<UTC time>.howldemo, holding what
// a spectator would have received: a Welcome naming no player of its own, every message sent
// to all players, and every snapshot tick's world (each against the one before, with the
// snapshot history). howl-demo and howl --demo play it like a client's recording.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "common/demo/demo_file.hpp"
#include "common/net/protocol.hpp"
#include "common/net/snapshot_codec.hpp"

namespace howl {

class MatchRecorder {
 public:
  // The id the recording's Welcome gives its spectator: no player has it.
  static constexpr uint8_t kSpectator = 0xFF;

  // Creates the match's file in `dir` and writes its header, a connect and `welcome` at time
  // 0; false with *error naming the file.
  bool Begin(const std::string& dir, const DemoHeader& header, const Welcome& welcome, double now_s,
             std::string* error);
  bool Recording() const { return writer_.IsOpen(); }
  const std::string& Path() const { return path_; }
  // One message as every player received it.
  void Message(double now_s, int channel, std::span<const uint8_t> bytes);
  // The world at a snapshot tick, encoded against the last one recorded, with `history` (the
  // players of the ticks before, as sent to the players).
  void Snapshot(double now_s, const std::shared_ptr<const SnapshotFrame>& world, int tick_rate,
                std::span<const TargetSnap> rails, std::span<const uint8_t> history);
  // Ends the file; false with *error when a write failed.
  bool End(std::string* error);

 private:
  DemoWriter writer_;
  std::string path_;
  double origin_s_ = 0.0;
  static constexpr double kFlushInterval_s = 0.5;  // half the second a crash may lose
  double flushed_s_ = 0.0;  // when the file was last handed to the OS (the caller's clock)
  std::shared_ptr<const SnapshotFrame> last_world_;
  SnapshotFanout fanout_;
  std::vector<uint8_t> payload_;
};

}  // namespace howl
