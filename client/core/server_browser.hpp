// The client's side of finding games, without GL: LAN discovery pings to broadcast addresses,
// and Valve's A2S_INFO (with its challenge) to favourite and typed addresses, over one UDP
// socket, each answer with its round trip. The Find games screen and `howl --list-servers` show
// what it finds.
//
// Usage: Open() once; Refresh() to start over, QueryDirect() for a typed address; Poll(now) as
// often as convenient until !Busy(). `now` is the caller's clock in seconds, for resends and
// timeouts; round trips run from each send to the answer's arrival as the socket stamps it
// (UdpSocket), so they do not count how long an answer waited for the caller's next poll.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <enet/enet.h>

#include "common/net/a2s.hpp"
#include "common/net/discovery.hpp"
#include "common/net/udp_socket.hpp"

namespace howl {

enum class BrowserSource : uint8_t { kLan, kFavourite, kDirect };
enum class BrowserState : uint8_t {
  kQuerying,    // asked, no answer yet
  kAnswered,    // info is filled in
  kNoAnswer,    // nothing within the timeout
  kBadAddress,  // the address does not parse or resolve: see error
};
const char* SourceName(BrowserSource source);  // "lan", "favourite", "direct"
const char* StateName(BrowserState state);     // "querying", "answered", ...

struct BrowserEntry {
  BrowserSource source = BrowserSource::kLan;
  BrowserState state = BrowserState::kQuerying;
  std::string address;  // HOST:PORT to connect to; for LAN servers, the answer's IP and game port
  std::string error;    // why the address is bad
  // Name, map (the level), players, max players, bots; from A2S, the rest of A2S_INFO too.
  ServerInfo info;
  uint16_t protocol_version = 0;  // 0 when a server's version string is not howl's
  double ping_ms = -1.0;          // the answered request's round trip; -1 until answered
  bool Compatible() const;        // speaks this client's protocol version
};

struct BrowserOptions {
  uint16_t discovery_port = kDiscoveryPort;
  // Broadcast addresses the discovery ping goes to; empty: DefaultLanAddresses().
  std::vector<std::string> lan_addresses;
  double timeout_s = 1.5;  // seconds: no answer by then is kNoAnswer
  double resend_s = 0.5;   // seconds between sends of a request still unanswered
};

// 127.255.255.255 (every server on this machine) and the broadcast address of each IPv4
// interface that is up.
std::vector<std::string> DefaultLanAddresses();

class ServerBrowser {
 public:
  // Opens the socket (any free port, broadcast allowed) and checks the LAN addresses; false
  // with *error.
  bool Open(const BrowserOptions& options, std::string* error);
  // Forgets every answer, pings the LAN and queries each of `favourites` (HOST[:PORT]); the last
  // direct address is queried again too.
  void Refresh(const std::vector<std::string>& favourites, double now_s);
  // Queries one typed address, replacing the previous direct entry.
  void QueryDirect(const std::string& address, double now_s);
  // A favourite added now: listed at once and asked, as Refresh would (nothing when that
  // address is already a favourite's row).
  void QueryFavourite(const std::string& address, double now_s);
  // A favourite forgotten now: its row goes at once.
  void ForgetFavourite(const std::string& address);
  // Reads the answers that have arrived, sends challenges' follow-ups and resends, and times
  // out what went unanswered.
  void Poll(double now_s);
  // True while a query or the LAN ping still waits for answers.
  bool Busy() const;
  const std::vector<BrowserEntry>& Entries() const { return entries_; }

 private:
  struct Query {  // an A2S_INFO in flight for entries_[entry]
    size_t entry = 0;
    ENetAddress to{};
    uint32_t challenge = kNoChallenge;
    double started_s = 0.0;
    double sent_s = 0.0;
    double sent_at_s = 0.0;  // UdpSocket::Now() at the last send
    bool done = false;
  };
  struct Ping {  // one discovery ping sent, by nonce
    uint32_t nonce = 0;
    double sent_s = 0.0;
    double sent_at_s = 0.0;  // UdpSocket::Now()
  };
  void StartQuery(BrowserSource source, const std::string& address, double now_s);
  void SendQuery(Query* query, double now_s);
  void SendPings(double now_s);
  void HandleDatagram(std::span<const uint8_t> bytes, const ENetAddress& from, double now_s,
                      double arrival_s);
  // Removes entries_[i] and its query, keeping the other queries pointed at their entries.
  void EraseEntry(size_t i);

  BrowserOptions options_;
  UdpSocket socket_;
  std::vector<ENetAddress> lan_;
  std::vector<BrowserEntry> entries_;
  std::vector<Query> queries_;
  std::vector<Ping> pings_;
  std::vector<uint64_t> lan_instances_;  // servers heard this refresh, to drop a second hearing
  std::string direct_;
  double lan_started_s_ = -1e9;
  bool lan_open_ = false;  // the LAN ping still waits for answers
  uint32_t next_nonce_ = 0;
};

}  // namespace howl
