// howl-hostile: attacks a running howl-server in one scenario and prints one JSON line of what it
// observed. tests/integration/test_hostile.py runs each scenario against a fresh server with
// honest bots alongside and judges the results.
#include <cstdio>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "common/core/flag_parse.hpp"
#include "common/net/enet_transport.hpp"
#include "tests/hostile/scenarios.hpp"

int main(int argc, char** argv) {
  std::string connect = "127.0.0.1:7777";
  std::string scenario;
  howl::hostile::Options options;
  const std::map<std::string, nlohmann::json (*)(const howl::hostile::Options&)> scenarios = {
      {"garbage-udp", howl::hostile::GarbageUdp},
      {"malformed", howl::hostile::Malformed},
      {"no-hello", howl::hostile::NoHello},
      {"idle", howl::hostile::Idle},
      {"speed", howl::hostile::Speed},
      {"invalid-input", howl::hostile::InvalidInput},
      {"flood", howl::hostile::Flood},
  };
  std::vector<std::string> names;
  for (const auto& [name, run] : scenarios)
    names.push_back(name);

  CLI::App app{"howl-hostile: a misbehaving client for testing howl-server"};
  app.add_option("--connect", connect, "server address HOST:PORT");
  app.add_option("--scenario", scenario, "attack to run")->required()->check(CLI::IsMember(names));
  app.add_option("--source", options.source_ip, "local address to attack from (127.x.y.z)");
  app.add_option("--duration", options.duration_s, "seconds the attack lasts")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--wait", options.wait_s, "seconds to wait for the server to drop us")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--seed", options.seed, "random seed");
  app.add_option("--hosts", options.hosts, "flood: connections")->check(CLI::Range(1, 1000));
  app.add_option("--sources", options.sources, "flood: distinct source addresses")
      ->check(CLI::Range(1, 250));
  app.add_option("--rate", options.rate, "garbage-udp: datagrams per second")
      ->check(CLI::Range(1.0, 1e6));
  app.add_option("--input-rate", options.input_rate, "speed: input packets per second")
      ->check(CLI::Range(1.0, 10000.0));
  app.add_option("--give-up", options.give_up_s, "seconds an unanswered connect is retried")
      ->check(CLI::Range(0.5, 60.0));
  if (const auto exit_code = howl::ParseFlags(app, argc, argv)) return *exit_code;

  std::string error;
  if (!howl::ParseAddress(connect, &options.server, &error)) {
    std::fprintf(stderr, "howl-hostile: %s\n", error.c_str());
    return 2;
  }
  const nlohmann::json result = scenarios.at(scenario)(options);
  std::printf("%s\n", result.dump().c_str());
  return result.contains("error") ? 1 : 0;
}
