// The batched datagram I/O beneath ENet, over real loopback UDP: a server transport and clients
// in one process. Messages must arrive whole and in order as without batching, and the server's
// datagrams must really go through sendmmsg and recvmmsg several at a time: if libenet stopped
// calling this project's enet_socket_send / enet_socket_receive, the counts would stay 0.
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/net/enet_transport.hpp"

namespace howl {
namespace {

constexpr int kClients = 8;

struct Loopback {
  std::unique_ptr<ServerTransport> server;
  std::vector<std::unique_ptr<ClientTransport>> clients;
  std::vector<PeerId> peers;
};

double Now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// Pumps everyone until `done` or 5 s pass.
template <class Done>
bool PumpUntil(Loopback& l, std::vector<std::vector<NetEvent>>* client_events,
               std::vector<NetEvent>* server_events, Done done) {
  const double deadline = Now() + 5.0;
  while (Now() < deadline) {
    NetEvent e;
    while (l.server->Receive(Now(), &e))
      server_events->push_back(e);
    for (size_t i = 0; i < l.clients.size(); ++i) {
      while (l.clients[i]->Receive(Now(), &e))
        (*client_events)[i].push_back(e);
    }
    l.server->Flush(Now());
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

TEST(DatagramBatch, ServerTrafficIsBatchedAndArrivesInOrder) {
  ASSERT_TRUE(InitNetwork());
  Loopback l;
  EnetServerOptions options;
  options.bind_host = "127.0.0.1";
  options.port = 0;
  std::string error;
  l.server = CreateEnetServer(options, &error);
  ASSERT_NE(l.server, nullptr) << error;
  const std::string address = "127.0.0.1:" + std::to_string(l.server->Port());
  for (int i = 0; i < kClients; ++i) {
    l.clients.push_back(ConnectEnet(address, ConnectData(), &error));
    ASSERT_NE(l.clients.back(), nullptr) << error;
  }
  std::vector<std::vector<NetEvent>> at_client(kClients);
  std::vector<NetEvent> at_server;
  ASSERT_TRUE(PumpUntil(l, &at_client, &at_server, [&] {
    int connected = 0;
    for (const NetEvent& e : at_server)
      connected += e.kind == NetEvent::Kind::kConnect;
    return connected == kClients;
  }));
  for (const NetEvent& e : at_server)
    l.peers.push_back(e.peer);

  // Rounds of one reliable message to every client per flush, as the server's snapshots go.
  constexpr int kRounds = 50;
  const TransportStats before = l.server->Stats();
  for (int r = 0; r < kRounds; ++r) {
    for (size_t i = 0; i < l.peers.size(); ++i) {
      const std::vector<uint8_t> message = {static_cast<uint8_t>(r), static_cast<uint8_t>(i)};
      l.server->Send(l.peers[i], kChannelReliable, message);
    }
    l.server->Flush(Now());
  }
  ASSERT_TRUE(PumpUntil(l, &at_client, &at_server, [&] {
    for (const auto& events : at_client) {
      int got = 0;
      for (const NetEvent& e : events)
        got += e.kind == NetEvent::Kind::kReceive;
      if (got < kRounds) return false;
    }
    return true;
  }));
  for (const auto& events : at_client) {
    int next = 0;
    for (const NetEvent& e : events) {
      if (e.kind != NetEvent::Kind::kReceive) continue;
      ASSERT_EQ(e.bytes.size(), 2u);
      EXPECT_EQ(e.bytes[0], next++) << "in order, none lost";
    }
  }
  // The clients' acknowledgements reach the server.
  PumpUntil(l, &at_client, &at_server,
            [&] { return l.server->Stats().datagrams_in > before.datagrams_in + kClients; });
  const TransportStats after = l.server->Stats();
  const uint64_t sent = after.datagrams_out - before.datagrams_out;
  const uint64_t calls = after.send_calls - before.send_calls;
  // Each flush sends one datagram per client in one call (retransmissions and acks aside).
  EXPECT_GE(sent, static_cast<uint64_t>(kRounds * kClients));
  EXPECT_GT(calls, 0u);
  EXPECT_GE(static_cast<double>(sent) / static_cast<double>(calls), 0.75 * kClients);
  // They were read through the batch too.
  EXPECT_GT(after.datagrams_in, before.datagrams_in + kClients);
  EXPECT_GT(after.receive_calls, 0u);
}

}  // namespace
}  // namespace howl
