// howl-server's answers to datagrams from strangers: Valve's server queries (A2S_INFO,
// A2S_PLAYER, A2S_RULES) on the game port, seen through the ENet transport's datagram handler
// before ENet reads them, and LAN discovery pings on their own shared port. The policies
// (challenges, rate limits) are common/net/query_responder.hpp and discovery.hpp; this adds the
// sockets, the server's facts and the wall clock, so the Server itself still reads no clock.
#pragma once

#include <chrono>
#include <string>

#include "common/net/discovery.hpp"
#include "common/net/enet_transport.hpp"
#include "common/net/query_responder.hpp"
#include "common/net/udp_socket.hpp"

namespace howl {

class Server;

class QueryService {
 public:
  // `server` must outlive the handler's use: the transport it owns calls it.
  explicit QueryService(const Server& server);
  // For EnetServerOptions::datagram_handler.
  DatagramHandler Handler();
  // Binds the discovery port on every address, shared with the other servers on this host (each
  // hears every broadcast ping). False with *error.
  bool OpenDiscovery(uint16_t port, std::string* error);
  // Answers the discovery pings that have arrived, at most kMaxPingsPerPoll of them; the tick
  // loop calls it between ticks.
  void Poll();
  // The discovery socket's descriptor, for the tick loop to wait on; -1 when discovery is off.
  int DiscoveryHandle() const {
    return discovery_socket_.IsOpen() ? static_cast<int>(discovery_socket_.Handle()) : -1;
  }
  // "query answered=... challenged=... ignored=... limited=... discovery_answered=...
  // discovery_dropped=...", logged at exit.
  std::string StatsLine() const;

  static constexpr int kMaxPingsPerPoll = 64;

 private:
  double Now() const;

  const Server& server_;
  QueryResponder responder_;
  DiscoveryResponder discovery_;
  UdpSocket discovery_socket_;
  std::vector<uint8_t> datagram_, reply_;  // reused by every poll
  std::chrono::steady_clock::time_point start_;
};

}  // namespace howl
