#include "client/core/demo_recorder.hpp"

#include <cmath>
#include <utility>

#include "common/net/protocol.hpp"

namespace howl {

DemoRecorder::DemoRecorder(std::string path, std::vector<std::string> rigs)
    : path_(std::move(path)), rigs_(std::move(rigs)) {}

DemoRecorder::~DemoRecorder() {
  std::string ignored;
  Finish(&ignored);
}

void DemoRecorder::Event(double now_s, const NetEvent& event) {
  if (failed_ || event.kind == NetEvent::Kind::kNone) return;
  if (!started_) {
    started_ = true;
    origin_s_ = now_s;
  }
  const uint64_t time_us =
      static_cast<uint64_t>(std::llround(std::max(0.0, now_s - origin_s_) * 1e6));
  if (writer_.IsOpen()) {
    writer_.Write(time_us, event);
  } else if (held_.size() < kMaxHeld) {
    held_.push_back({time_us, event});
  }
}

bool DemoRecorder::Begin(const std::string& level, uint32_t level_checksum, uint16_t tick_rate,
                         uint16_t snapshot_rate, const std::string& player_name,
                         std::string* error) {
  if (failed_ || writer_.IsOpen()) return !failed_;
  DemoHeader header;
  header.protocol_version = kProtocolVersion;
  header.source = DemoSource::kClient;
  header.level = level;
  header.level_checksum = level_checksum;
  header.tick_rate = tick_rate;
  header.snapshot_rate = snapshot_rate;
  header.player_name = player_name;
  header.rigs = rigs_;
  if (!writer_.Open(path_, header, error)) {
    failed_ = true;
    held_.clear();
    return false;
  }
  begun_ = true;
  for (const DemoRecord& r : held_)
    writer_.Write(r.time_us, r.event);
  held_.clear();
  return true;
}

bool DemoRecorder::Finish(std::string* error) {
  return writer_.Close(error);
}

}  // namespace howl
