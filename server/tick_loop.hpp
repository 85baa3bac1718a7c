// Tick pacing on the wall clock, for howl-server: ticks at the configured rate, sleeping in the
// transport between them, until `stop`; then the stats line and the shutdown.
#pragma once

#include <atomic>
#include <functional>

namespace howl {

class Server;

// Runs until `stop` becomes true, then tells every client why and returns (within about 0.3 s).
// `between_ticks`, when set, runs at least every 5 ms (the LAN discovery socket's poll).
void RunTickLoop(Server& server, const std::atomic<bool>& stop,
                 const std::function<void()>& between_ticks = {});

}  // namespace howl
