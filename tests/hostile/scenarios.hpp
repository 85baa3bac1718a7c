// Attacks on a running howl-server. Each runs to completion and returns a JSON object of what it
// observed; judging it is left to the test that ran it (tests/integration/test_hostile.py).
#pragma once

#include <cstdint>
#include <string>

#include <enet/enet.h>
#include <nlohmann/json.hpp>

namespace howl::hostile {

struct Options {
  ENetAddress server{};
  // Where attacks come from; honest bots use 127.0.0.1. Flood hosts use 127.0.0.<2 + i % sources>.
  std::string source_ip = "127.0.0.2";
  double duration_s = 3.0;  // how long the attack lasts (garbage, speed, invalid input, flood hold)
  double wait_s = 6.0;      // how long no-hello and idle wait for the server to drop them
  uint32_t seed = 1;
  int hosts = 200;            // flood: ENet hosts
  int sources = 200;          // flood: distinct source addresses, at most 250
  double rate = 5000.0;       // garbage: datagrams per second
  double give_up_s = 10.0;    // ENet keeps retrying an unanswered connect this long
  double input_rate = 600.0;  // speed: input packets per second (10x the default tick rate)
};

// (a) Random datagrams straight at the UDP port from a plain socket: pure noise, ENet-shaped
// noise, and forged ENet connect requests that no one will ever acknowledge.
nlohmann::json GarbageUdp(const Options& options);
// (b) One connection per case, each sending one malformed, truncated, oversized or out-of-place
// message before or after its hello; reports how and when the server dropped each.
nlohmann::json Malformed(const Options& options);
// (c) Connects and never says hello.
nlohmann::json NoHello(const Options& options);
// Joins and then sends nothing at all.
nlohmann::json Idle(const Options& options);
// (d) Joins and sends inputs at `input_rate` with huge sequence jumps, full axes and the fire
// button held; reports its speed (from its own snapshots, per server tick) and its shot rate.
nlohmann::json Speed(const Options& options);
// (d) Joins and sends inputs with NaN, infinite and out-of-range aim points, axes, buttons and
// view ticks; reports whether anything non-finite came back and how it moved.
nlohmann::json InvalidInput(const Options& options);
// (e) `hosts` connections at once from `sources` addresses, each sending hello; reports how many
// joined and the reasons the others were given.
nlohmann::json Flood(const Options& options);

}  // namespace howl::hostile
