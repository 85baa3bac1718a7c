// `howl --list-servers`: the Find games screen's search without a window. Pings the LAN, queries
// the favourites (and one more address), prints what answered as JSON on stdout and exits.
#pragma once

#include <string>
#include <vector>

#include "client/core/server_browser.hpp"

namespace howl {

struct ListServersOptions {
  BrowserOptions browser;
  std::string favourites_path;  // empty: none
  std::string query;            // one more HOST:PORT, listed as "direct"; empty: none
};

// One JSON object: {"servers": [{"source", "address", "state", "name", "level", "players",
// "bots", "max_players", "ping_ms", "protocol_version", "compatible", "error"}, ...]}, LAN
// servers first, then favourites, then the direct address.
std::string ServersJson(const std::vector<BrowserEntry>& entries);

// Returns the process exit code: 0 once the search ran (whatever it found), 1 when the browser
// cannot start (a bad --lan-address, no socket).
int ListServers(const ListServersOptions& options);

}  // namespace howl
