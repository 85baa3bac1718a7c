// A demo played back through a client session: the recorded packets reach a watch-only session
// at the times they arrived, so interpolation, events and scores happen as they did live. The
// level is the one the header names; its checksum must match the recording's.
#pragma once

#include <memory>
#include <string>

#include "client/core/demo_playback.hpp"
#include "client/core/session.hpp"
#include "common/demo/demo_file.hpp"
#include "common/world/collision.hpp"
#include "common/world/level.hpp"

namespace howl {

// The level file a demo names: `override_path` when given, else the header's level among the
// installed levels. False with *error when it is missing or is not the level recorded on.
bool LoadDemoLevel(const DemoHeader& header, const std::string& override_path, Level* level,
                   std::string* error);

class DemoReplay {
 public:
  // `demo`, `world` and `level` must outlive the replay.
  DemoReplay(const Demo* demo, const CollisionWorld* world, const Level* level);

  // Back to the start of the recording.
  void Restart();
  // Plays forward to `time_s` (seconds since the recording began); an earlier time restarts
  // and plays forward from the beginning.
  void SeekTo(double time_s);
  double Time() const { return time_s_; }
  double Duration() const { return demo_->DurationS(); }
  bool Finished() const { return transport_->Finished() && time_s_ >= Duration(); }
  ClientSession& session() { return *session_; }
  const Demo& demo() const { return *demo_; }

 private:
  const Demo* demo_;
  const CollisionWorld* world_;
  const Level* level_;
  std::unique_ptr<ClientSession> session_;
  DemoPlaybackTransport* transport_ = nullptr;  // owned by session_
  double time_s_ = 0.0;
};

}  // namespace howl
