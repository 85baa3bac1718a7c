#include "server/query_service.hpp"

#include <random>

#include "server/server.hpp"

namespace howl {
namespace {

uint64_t RandomKey() {
  std::random_device device;
  return (static_cast<uint64_t>(device()) << 32) ^ device();
}

// A LAN has few clients, each pinging once or twice per refresh: these leave room for dozens
// refreshing together, and bound what a flood of pings (forged sources included) makes us send.
RateLimiter::Limits DiscoveryLimits() {
  RateLimiter::Limits limits;
  limits.rate_per_s = 2.0;
  limits.burst = 5.0;
  limits.global_rate_per_s = 16.0;
  limits.global_burst = 32.0;
  limits.max_sources = 1024;
  return limits;
}

}  // namespace

QueryService::QueryService(const Server& server)
    : server_(server),
      responder_(RandomKey(), RandomKey(), RateLimiter::Limits{}),
      discovery_(RandomKey(), kProtocolVersion, DiscoveryLimits()),
      start_(std::chrono::steady_clock::now()) {}

bool QueryService::OpenDiscovery(uint16_t port, std::string* error) {
  return discovery_socket_.Open(port, /*share_port=*/true, /*broadcast=*/false, error);
}

void QueryService::Poll() {
  if (!discovery_socket_.IsOpen()) return;
  ENetAddress from{};
  for (int i = 0; i < kMaxPingsPerPoll; ++i) {
    const UdpSocket::Received got = discovery_socket_.Receive(&datagram_, &from);
    if (got == UdpSocket::Received::kNothing) break;
    if (got == UdpSocket::Received::kError) continue;
    discovery_.Handle(
        datagram_, from.host, Now(), [this] { return server_.QueryInfo(); }, &reply_);
    if (!reply_.empty()) discovery_socket_.SendTo(from, reply_);
  }
}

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
         " limited=" + std::to_string(s.limited) +
         " discovery_answered=" + std::to_string(discovery_.answered()) +
         " discovery_dropped=" + std::to_string(discovery_.dropped());
}

}  // namespace howl
