// howl-server's answers to datagrams from strangers: Valve's server queries (A2S_INFO,
// A2S_PLAYER, A2S_RULES) on the game port, seen through the ENet transport's datagram handler
// before ENet reads them. The policy (challenges, rate limits) is common/net/query_responder.hpp;
// this adds the server's facts and the wall clock, so the Server itself still reads no clock.
#pragma once

#include <chrono>
#include <string>

#include "common/net/enet_transport.hpp"
#include "common/net/query_responder.hpp"

namespace howl {

class Server;

class QueryService {
 public:
  // `server` must outlive the handler's use: the transport it owns calls it.
  explicit QueryService(const Server& server);
  // For EnetServerOptions::datagram_handler.
  DatagramHandler Handler();
  // "query answered=... challenged=... ignored=... limited=...", logged at exit.
  std::string StatsLine() const;

 private:
  double Now() const;

  const Server& server_;
  QueryResponder responder_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace howl
