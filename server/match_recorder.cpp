#include "server/match_recorder.hpp"

#include <cmath>
#include <ctime>

#include "common/core/log.hpp"

namespace howl {

namespace {

// "howl-20261216T101502Z" plus a counter when a second match starts within the same second.
std::string MatchFileName(const std::string& dir) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%dT%H%M%SZ", &utc);
  std::string base = dir + "/howl-" + stamp;
  std::string path = base + ".howldemo";
  for (int n = 2; std::FILE* f = std::fopen(path.c_str(), "rb"); ++n) {
    std::fclose(f);
    path = base + "-" + std::to_string(n) + ".howldemo";
  }
  return path;
}

uint64_t Micros(double seconds) {
  return static_cast<uint64_t>(std::llround(std::max(0.0, seconds) * 1e6));
}

}  // namespace

bool MatchRecorder::Begin(const std::string& dir, const DemoHeader& header, const Welcome& welcome,
                          double now_s, std::string* error) {
  path_ = MatchFileName(dir);
  if (!writer_.Open(path_, header, error)) return false;
  origin_s_ = now_s;
  last_world_.reset();
  NetEvent connect;
  connect.kind = NetEvent::Kind::kConnect;
  writer_.Write(0, connect);
  Message(now_s, kChannelReliable, Encode(welcome));
  writer_.Flush();
  flushed_s_ = now_s;
  return true;
}

void MatchRecorder::Message(double now_s, int channel, std::span<const uint8_t> bytes) {
  if (!writer_.IsOpen()) return;
  NetEvent e;
  e.kind = NetEvent::Kind::kReceive;
  e.channel = channel;
  e.bytes.assign(bytes.begin(), bytes.end());
  writer_.Write(Micros(now_s - origin_s_), e);
}

void MatchRecorder::Snapshot(double now_s, const std::shared_ptr<const SnapshotFrame>& world,
                             int tick_rate, std::span<const TargetSnap> rails,
                             std::span<const uint8_t> history) {
  if (!writer_.IsOpen()) return;
  fanout_.Begin(*world, tick_rate, rails);
  // A file loses nothing: each snapshot's baseline is the one before it.
  fanout_.Encode(kSpectator, RecipientState{}, last_world_.get(), RecipientState{}, &payload_);
  howl::Snapshot msg;
  msg.server_tick = world->tick;
  msg.baseline_tick = last_world_ != nullptr ? last_world_->tick : 0;
  msg.payload = payload_;
  msg.history.assign(history.begin(), history.end());
  Message(now_s, kChannelUnreliable, Encode(msg));
  last_world_ = world;
  // At most a second of the match sits in the stdio buffer: a server killed (SIGKILL, a crash)
  // leaves a demo that plays to within a second of its end; two writes a second cost nothing.
  if (now_s - flushed_s_ >= kFlushInterval_s) {
    writer_.Flush();
    flushed_s_ = now_s;
  }
}

bool MatchRecorder::End(std::string* error) {
  last_world_.reset();
  return writer_.Close(error);
}

}  // namespace howl
