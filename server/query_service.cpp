#include "server/query_service.hpp"

#include <random>

#include "server/server.hpp"

namespace howl {
namespace {

uint64_t RandomKey() {
  std::random_device device;
  return (static_cast<uint64_t>(device()) << 32) ^ device();
}

}  // namespace

QueryService::QueryService(const Server& server)
    : server_(server),
      responder_(RandomKey(), RandomKey(), RateLimiter::Limits{}),
      start_(std::chrono::steady_clock::now()) {}

double QueryService::Now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

DatagramHandler QueryService::Handler() {
  return [this](std::span<const uint8_t> datagram, uint32_t host, uint16_t port,
                std::vector<uint8_t>* reply) {
    return responder_.Handle(
        datagram, host, port, Now(), [this] { return server_.QueryInfo(); }, reply);
  };
}

std::string QueryService::StatsLine() const {
  const QueryStats& s = responder_.Stats();
  return "query answered=" + std::to_string(s.answered) +
         " challenged=" + std::to_string(s.challenged) + " ignored=" + std::to_string(s.ignored) +
         " limited=" + std::to_string(s.limited);
}

}  // namespace howl
