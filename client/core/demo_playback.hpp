// A client transport that plays a demo back: Receive(now_s) hands out the recorded events that
// had arrived by `now_s`, seconds since the recording began; whatever the session sends goes
// nowhere. A session on it relives the recorded connection. Time only moves forward: to seek
// back, start a new session on a new playback from the beginning.
#pragma once

#include <cstddef>

#include "common/demo/demo_file.hpp"
#include "common/net/transport.hpp"

namespace howl {

class DemoPlaybackTransport : public ClientTransport {
 public:
  // `demo` must outlive the transport.
  explicit DemoPlaybackTransport(const Demo* demo) : demo_(demo) {}

  bool Receive(double now_s, NetEvent* event) override;
  void Send(int, std::span<const uint8_t>) override {}
  void Disconnect(uint32_t) override {}
  void Reset() override {}
  void Flush(double) override {}
  void Close(uint32_t) override {}
  uint32_t RttMs() const override { return 0; }
  TransportStats Stats() const override { return stats_; }

  // True once every record has been handed out.
  bool Finished() const { return next_ >= demo_->records.size(); }

 private:
  const Demo* demo_;
  size_t next_ = 0;
  TransportStats stats_;
};

}  // namespace howl
