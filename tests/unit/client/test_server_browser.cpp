// The server browser against stand-in servers on this machine's loopback: an A2S responder and
// two discovery responders sharing one port, as two howl-servers on one host do. Real sockets,
// so the clock is the wall clock.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "client/core/server_browser.hpp"
#include "common/net/discovery.hpp"
#include "common/net/protocol.hpp"
#include "common/net/query_responder.hpp"
#include "common/net/udp_socket.hpp"

namespace howl {
namespace {

double Now() {
  static const auto start = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

ServerInfo Info(const std::string& name) {
  ServerInfo info;
  info.name = name;
  info.map = "arena";
  info.version = std::to_string(kProtocolVersion);
  info.players = 1;
  info.max_players = 8;
  info.game_port = 7777;
  return info;
}

// Polls the browser and calls `serve` until the browser is idle or 3 s pass.
void RunUntilIdle(ServerBrowser* browser, const std::function<void()>& serve) {
  const double deadline = Now() + 3.0;
  while (browser->Busy() && Now() < deadline) {
    serve();
    browser->Poll(Now());
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

// Answers whatever arrives on `socket` with `handle`'s reply.
void Serve(UdpSocket* socket, const std::function<void(std::span<const uint8_t>, const ENetAddress&,
                                                       std::vector<uint8_t>*)>& handle) {
  std::vector<uint8_t> bytes, reply;
  ENetAddress from{};
  while (socket->Receive(&bytes, &from) == UdpSocket::Received::kDatagram) {
    handle(bytes, from, &reply);
    if (!reply.empty()) socket->SendTo(from, reply);
  }
}

// A stand-in server's socket, and a browser whose discovery pings go where nothing answers them.
void OpenServerAndBrowser(UdpSocket* server, ServerBrowser* browser) {
  std::string error;
  ASSERT_TRUE(server->Open(0, false, false, &error)) << error;
  BrowserOptions options;
  options.lan_addresses = {"127.255.255.255"};
  options.discovery_port = server->Port();
  ASSERT_TRUE(browser->Open(options, &error)) << error;
}

TEST(ServerBrowser, QueriesAnAddressThroughTheChallenge) {
  UdpSocket server;
  QueryResponder responder(1, 2, RateLimiter::Limits{});
  ServerBrowser browser;
  ASSERT_NO_FATAL_FAILURE(OpenServerAndBrowser(&server, &browser));
  browser.QueryDirect("127.0.0.1:" + std::to_string(server.Port()), Now());
  RunUntilIdle(&browser, [&] {
    Serve(&server,
          [&](std::span<const uint8_t> b, const ENetAddress& from, std::vector<uint8_t>* reply) {
            responder.Handle(
                b, from.host, from.port, Now(), [] { return Info("den"); }, reply);
          });
  });
  ASSERT_EQ(browser.Entries().size(), 1u);
  const BrowserEntry& e = browser.Entries()[0];
  EXPECT_EQ(e.source, BrowserSource::kDirect);
  ASSERT_EQ(e.state, BrowserState::kAnswered) << StateName(e.state);
  EXPECT_EQ(e.info.name, "den");
  EXPECT_EQ(e.info.map, "arena");
  EXPECT_TRUE(e.Compatible());
  EXPECT_GE(e.ping_ms, 0.0);
  EXPECT_LT(e.ping_ms, 1000.0);
  EXPECT_EQ(responder.Stats().challenged, 1u);
  EXPECT_EQ(responder.Stats().answered, 1u);
}

// Find games' Favourite and Forget: the Favourites section follows at once, with no Refresh.
TEST(ServerBrowser, ANewFavouriteIsListedAndAskedAtOnceAndAForgottenOneGoes) {
  UdpSocket server;
  QueryResponder responder(1, 2, RateLimiter::Limits{});
  ServerBrowser browser;
  ASSERT_NO_FATAL_FAILURE(OpenServerAndBrowser(&server, &browser));
  const std::string address = "127.0.0.1:" + std::to_string(server.Port());
  const auto serve = [&] {
    Serve(&server,
          [&](std::span<const uint8_t> b, const ENetAddress& from, std::vector<uint8_t>* reply) {
            responder.Handle(
                b, from.host, from.port, Now(), [] { return Info("den"); }, reply);
          });
  };
  browser.QueryDirect(address, Now());
  RunUntilIdle(&browser, serve);
  ASSERT_EQ(browser.Entries().size(), 1u);

  browser.QueryFavourite(address, Now());
  ASSERT_EQ(browser.Entries().size(), 2u);  // listed before any answer
  EXPECT_EQ(browser.Entries()[1].source, BrowserSource::kFavourite);
  RunUntilIdle(&browser, serve);
  ASSERT_EQ(browser.Entries()[1].state, BrowserState::kAnswered)
      << StateName(browser.Entries()[1].state);
  EXPECT_EQ(browser.Entries()[1].info.name, "den");
  browser.QueryFavourite(address, Now());
  EXPECT_EQ(browser.Entries().size(), 2u);  // one row an address

  browser.ForgetFavourite(address);
  ASSERT_EQ(browser.Entries().size(), 1u);
  EXPECT_EQ(browser.Entries()[0].source, BrowserSource::kDirect);
}

TEST(ServerBrowser, HearsEveryServerOnTheSharedDiscoveryPort) {
  UdpSocket first, second;
  std::string error;
  ASSERT_TRUE(first.Open(0, true, false, &error)) << error;
  ASSERT_TRUE(second.Open(first.Port(), true, false, &error)) << error;
  DiscoveryResponder one(11, kProtocolVersion, RateLimiter::Limits{});
  DiscoveryResponder two(22, kProtocolVersion, RateLimiter::Limits{});
  ServerBrowser browser;
  BrowserOptions options;
  // Only loopback: the test never sends beyond this machine.
  options.lan_addresses = {"127.255.255.255"};
  options.discovery_port = first.Port();
  options.timeout_s = 0.6;
  ASSERT_TRUE(browser.Open(options, &error)) << error;
  browser.Refresh({}, Now());
  RunUntilIdle(&browser, [&] {
    Serve(&first,
          [&](std::span<const uint8_t> b, const ENetAddress& from, std::vector<uint8_t>* reply) {
            one.Handle(
                b, from.host, Now(), [] { return Info("one"); }, reply);
          });
    Serve(&second,
          [&](std::span<const uint8_t> b, const ENetAddress& from, std::vector<uint8_t>* reply) {
            two.Handle(
                b, from.host, Now(), [] { return Info("two"); }, reply);
          });
  });
  std::vector<std::string> names;
  for (const BrowserEntry& e : browser.Entries()) {
    EXPECT_EQ(e.source, BrowserSource::kLan);
    EXPECT_EQ(e.address, "127.0.0.1:7777");
    EXPECT_GE(e.ping_ms, 0.0);
    names.push_back(e.info.name);
  }
  std::sort(names.begin(), names.end());
  // Each heard once, though each got the ping and its resend.
  EXPECT_EQ(names, (std::vector<std::string>{"one", "two"}));
}

TEST(ServerBrowser, SilenceAndBadAddressesAreReported) {
  UdpSocket silent;
  std::string error;
  ASSERT_TRUE(silent.Open(0, false, false, &error)) << error;
  ServerBrowser browser;
  BrowserOptions options;
  options.lan_addresses = {"127.255.255.255"};
  options.discovery_port = silent.Port();
  options.timeout_s = 0.3;
  ASSERT_TRUE(browser.Open(options, &error)) << error;
  browser.Refresh({"127.0.0.1:" + std::to_string(silent.Port()), ":7777", "127.0.0.1:99999"},
                  Now());
  RunUntilIdle(&browser, [] {});
  ASSERT_EQ(browser.Entries().size(), 3u);
  EXPECT_EQ(browser.Entries()[0].state, BrowserState::kNoAnswer);
  EXPECT_EQ(browser.Entries()[1].state, BrowserState::kBadAddress);
  EXPECT_FALSE(browser.Entries()[1].error.empty());
  EXPECT_EQ(browser.Entries()[2].state, BrowserState::kBadAddress);
  EXPECT_FALSE(browser.Busy());

  ServerBrowser bad;
  options.lan_addresses = {"broadcast.example"};
  EXPECT_FALSE(bad.Open(options, &error));
  EXPECT_NE(error.find("broadcast.example"), std::string::npos);
}

}  // namespace
}  // namespace howl
