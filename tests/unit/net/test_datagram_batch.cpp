// The batched datagram I/O beneath ENet, over real loopback UDP: a server transport and clients
// in one process. Messages must arrive whole and in order as without batching, and the server's
// datagrams must really go through sendmmsg and recvmmsg several at a time: if libenet stopped
// calling this project's enet_socket_send / enet_socket_receive, the counts would stay 0.
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/net/datagram_batch.hpp"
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

// A bound, non-blocking UDP socket on 127.0.0.1 and its address.
struct LoopbackSocket {
  LoopbackSocket() {
    fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof(addr);
    if (fd >= 0 && (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
                    getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0)) {
      close(fd);
      fd = -1;
    }
  }
  ~LoopbackSocket() {
    if (fd >= 0) close(fd);
  }
  void SendTo(const LoopbackSocket& to, uint8_t value) const {
    sendto(fd, &value, 1, 0, reinterpret_cast<const sockaddr*>(&to.addr), sizeof(to.addr));
  }
  int fd = -1;
  sockaddr_in addr{};
};

// A read that leaves slots unfilled has emptied the socket, so the batch asks the kernel no more
// until it is opened again: each tick's receive costs one recvmmsg, not a second to find nothing.
// Loopback queues a datagram in the receiver's socket before sendto returns, so the counts below
// are exact.
TEST(DatagramBatch, AReadThatEmptiesTheSocketIsTheBatchsLast) {
  LoopbackSocket rx, tx;
  ASSERT_GE(rx.fd, 0);
  ASSERT_GE(tx.fd, 0);
  DatagramBatch batch;
  sockaddr_in from{};
  uint8_t byte = 0;
  for (uint8_t i = 0; i < 5; ++i)
    tx.SendTo(rx, i);
  batch.Open(rx.fd);
  for (uint8_t i = 0; i < 5; ++i) {
    ASSERT_EQ(batch.Take(&from, &byte, 1), 1);
    EXPECT_EQ(byte, i);
    EXPECT_EQ(from.sin_port, tx.addr.sin_port);
  }
  EXPECT_EQ(batch.Take(&from, &byte, 1), 0);
  EXPECT_EQ(batch.Stats().receive_calls, 1u);
  // What arrives after the emptying read waits for the next batch.
  tx.SendTo(rx, 9);
  EXPECT_EQ(batch.Take(&from, &byte, 1), 0);
  EXPECT_EQ(batch.Stats().receive_calls, 1u);
  batch.Close();
  batch.Open(rx.fd);
  ASSERT_EQ(batch.Take(&from, &byte, 1), 1);
  EXPECT_EQ(byte, 9);
  EXPECT_EQ(batch.Take(&from, &byte, 1), 0);
  EXPECT_EQ(batch.Stats().receive_calls, 2u);
  batch.Close();

  // A read that fills every slot (64) may have left more behind: the batch reads on.
  constexpr int kMany = 64 + 3;
  for (int i = 0; i < kMany; ++i)
    tx.SendTo(rx, static_cast<uint8_t>(i));
  batch.Open(rx.fd);
  int got = 0;
  while (batch.Take(&from, &byte, 1) == 1)
    EXPECT_EQ(byte, static_cast<uint8_t>(got++));
  EXPECT_EQ(got, kMany);
  EXPECT_EQ(batch.Stats().receive_calls, 4u);
  batch.Close();
}

}  // namespace
}  // namespace howl
