#include "client/app/list_servers.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include <nlohmann/json.hpp>

#include "client/core/favourites.hpp"

namespace howl {

std::string ServersJson(const std::vector<BrowserEntry>& entries) {
  std::vector<const BrowserEntry*> sorted;
  for (const BrowserEntry& e : entries)
    sorted.push_back(&e);
  std::stable_sort(sorted.begin(), sorted.end(), [](const BrowserEntry* a, const BrowserEntry* b) {
    return a->source < b->source;
  });
  nlohmann::json servers = nlohmann::json::array();
  for (const BrowserEntry* e : sorted) {
    nlohmann::json s;
    s["source"] = SourceName(e->source);
    s["address"] = e->address;
    s["state"] = StateName(e->state);
    if (e->state == BrowserState::kAnswered) {
      // Names come from the network: invalid UTF-8 is replaced, not fatal to the dump.
      s["name"] = e->info.name;
      s["level"] = e->info.map;
      s["players"] = e->info.players;
      s["bots"] = e->info.bots;
      s["max_players"] = e->info.max_players;
      s["ping_ms"] = e->ping_ms;
      s["protocol_version"] = e->protocol_version;
      s["compatible"] = e->Compatible();
    }
    if (!e->error.empty()) s["error"] = e->error;
    servers.push_back(std::move(s));
  }
  nlohmann::json out;
  out["servers"] = std::move(servers);
  return out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

int ListServers(const ListServersOptions& options) {
  std::string error;
  std::vector<std::string> favourites;
  if (!LoadFavourites(options.favourites_path, &favourites, &error)) {
    std::fprintf(stderr, "howl: %s (skipped)\n", error.c_str());
  }
  ServerBrowser browser;
  if (!browser.Open(options.browser, &error)) {
    std::fprintf(stderr, "howl: %s\n", error.c_str());
    return 1;
  }
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  auto now = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  browser.Refresh(favourites, now());
  if (!options.query.empty()) browser.QueryDirect(options.query, now());
  while (browser.Busy()) {
    browser.Poll(now());
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::printf("%s\n", ServersJson(browser.Entries()).c_str());
  return 0;
}

}  // namespace howl
