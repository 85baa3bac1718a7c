#include "client/core/demo_replay.hpp"

#include <algorithm>
#include <filesystem>

namespace howl {

bool LoadDemoLevel(const DemoHeader& header, const std::string& override_path, Level* level,
                   std::string* error) {
  std::string path = override_path;
  if (path.empty()) {
    // The Welcome names the level by its file name; the installed levels are where it lives.
    const std::string name = std::filesystem::path(header.level).filename().string();
    if (name.empty()) {
      *error = "the demo names no level; give one with --level";
      return false;
    }
    path = std::string(HOWL_ASSET_DIR) + "/levels/" + name;
  }
  if (!LoadLevel(path, level, error)) return false;
  if (header.level_checksum != 0 && FileChecksum(path) != header.level_checksum) {
    *error = path + " is not the level this demo was recorded on (its checksum differs)";
    return false;
  }
  return true;
}

DemoReplay::DemoReplay(const Demo* demo, const CollisionWorld* world, const Level* level)
    : demo_(demo), world_(world), level_(level) {
  Restart();
}

void DemoReplay::Restart() {
  auto transport = std::make_unique<DemoPlaybackTransport>(demo_);
  transport_ = transport.get();
  session_ = std::make_unique<ClientSession>(world_, level_);
  ConnectOptions options;
  options.watch_only = true;
  // A demo's own clock starts at its first record, which may be long after the connect began.
  options.connect_timeout_s = 1e9;
  session_->Connect(std::move(transport), demo_->header.player_name, options, 0.0);
  time_s_ = 0.0;
  session_->Poll(0.0);
}

void DemoReplay::SeekTo(double time_s) {
  if (time_s < time_s_) Restart();
  // In steps of at most a tick, so packets reach the session about when they arrived live and
  // its clock estimate follows the recording's, however far the seek jumps.
  const double step = 1.0 / std::max<uint16_t>(demo_->header.tick_rate, 1);
  while (time_s_ + step < time_s) {
    time_s_ += step;
    session_->Poll(time_s_);
  }
  time_s_ = time_s;
  session_->Poll(time_s_);
}

}  // namespace howl
