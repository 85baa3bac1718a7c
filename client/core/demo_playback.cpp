#include "client/core/demo_playback.hpp"

namespace howl {

bool DemoPlaybackTransport::Receive(double now_s, NetEvent* event) {
  if (Finished()) return false;
  const DemoRecord& r = demo_->records[next_];
  if (static_cast<double>(r.time_us) * 1e-6 > now_s) return false;
  *event = r.event;
  stats_.bytes_in += r.event.bytes.size();
  ++next_;
  return true;
}

}  // namespace howl
