// Records what a client session receives into a demo file (common/demo/demo_file.hpp). The
// header needs the server's tick and snapshot rates, which arrive in the Welcome: until Begin()
// the events are held in memory (the connect and the first packets), then written in order.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/demo/demo_file.hpp"

namespace howl {

class DemoRecorder {
 public:
  // `path` is created at Begin(); `rigs` are the rig profiles this client animates with.
  DemoRecorder(std::string path, std::vector<std::string> rigs);
  ~DemoRecorder();

  // Every transport event, as the session receives it; `now_s` on the session's clock.
  void Event(double now_s, const NetEvent& event);
  // Opens the file once the Welcome has told the level and rates; false with *error (the
  // recording then stops, the game goes on).
  bool Begin(const std::string& level, uint32_t level_checksum, uint16_t tick_rate,
             uint16_t snapshot_rate, const std::string& player_name, std::string* error);
  // Writes the end record; false with *error when the file is incomplete.
  bool Finish(std::string* error);
  bool Recording() const { return writer_.IsOpen(); }
  // The file was opened (a Welcome came and the header was written).
  bool Begun() const { return begun_; }
  const std::string& Path() const { return path_; }

 private:
  // Held before Begin(); past this many the oldest are not worth a file (no Welcome came).
  static constexpr size_t kMaxHeld = 4096;

  std::string path_;
  std::vector<std::string> rigs_;
  bool started_ = false;  // the first event fixed the time origin
  bool failed_ = false;
  bool begun_ = false;
  double origin_s_ = 0.0;
  std::vector<DemoRecord> held_;
  DemoWriter writer_;
};

}  // namespace howl
