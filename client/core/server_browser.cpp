#include "client/core/server_browser.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <algorithm>
#include <charconv>
#include <random>

#include "common/net/enet_transport.hpp"
#include "common/net/protocol.hpp"

namespace howl {
namespace {

// Discovery pings per refresh: one, and one resend for a ping or answer lost on the way.
constexpr int kPingsPerRefresh = 2;
// Datagrams read per Poll(), so a flood cannot hold the caller's frame.
constexpr int kMaxDatagramsPerPoll = 256;

uint16_t ParseVersion(const std::string& text) {
  unsigned value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || value == 0 || value > 65535) {
    return 0;
  }
  return static_cast<uint16_t>(value);
}

// A round trip from two readings of the real-time clock, which may step: never below zero.
double RoundTripMs(double sent_s, double arrival_s) {
  return std::max(0.0, (arrival_s - sent_s) * 1000.0);
}

bool SameAddress(const ENetAddress& a, const ENetAddress& b) {
  return a.host == b.host && a.port == b.port;
}

}  // namespace

const char* SourceName(BrowserSource source) {
  switch (source) {
    case BrowserSource::kLan:
      return "lan";
    case BrowserSource::kFavourite:
      return "favourite";
    case BrowserSource::kDirect:
      return "direct";
  }
  return "";
}

const char* StateName(BrowserState state) {
  switch (state) {
    case BrowserState::kQuerying:
      return "querying";
    case BrowserState::kAnswered:
      return "answered";
    case BrowserState::kNoAnswer:
      return "no answer";
    case BrowserState::kBadAddress:
      return "bad address";
  }
  return "";
}

bool BrowserEntry::Compatible() const {
  return protocol_version == kProtocolVersion;
}

std::vector<std::string> DefaultLanAddresses() {
  std::vector<std::string> out = {"127.255.255.255"};
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  for (const ifaddrs* ifa = list; ifa != nullptr; ifa = ifa->ifa_next) {
    if (ifa->ifa_addr == nullptr || ifa->ifa_addr->sa_family != AF_INET) continue;
    if ((ifa->ifa_flags & IFF_UP) == 0 || (ifa->ifa_flags & IFF_BROADCAST) == 0) continue;
    if (ifa->ifa_broadaddr == nullptr) continue;
    char text[INET_ADDRSTRLEN] = {};
    const auto* in = reinterpret_cast<const sockaddr_in*>(ifa->ifa_broadaddr);
    if (inet_ntop(AF_INET, &in->sin_addr, text, sizeof(text)) == nullptr) continue;
    if (std::find(out.begin(), out.end(), text) == out.end()) out.push_back(text);
  }
  freeifaddrs(list);
  return out;
}

bool ServerBrowser::Open(const BrowserOptions& options, std::string* error) {
  options_ = options;
  if (options_.lan_addresses.empty()) options_.lan_addresses = DefaultLanAddresses();
  lan_.clear();
  if (!InitNetwork()) {
    *error = "cannot initialise ENet";
    return false;
  }
  for (const std::string& text : options_.lan_addresses) {
    ENetAddress address{};
    // Numeric only: a broadcast address has no name worth a DNS lookup.
    if (enet_address_set_host_ip(&address, text.c_str()) != 0) {
      *error = "not an IPv4 address: '" + text + "'";
      return false;
    }
    address.port = options_.discovery_port;
    lan_.push_back(address);
  }
  std::random_device device;
  next_nonce_ = device();
  return socket_.Open(0, /*share_port=*/false, /*broadcast=*/true, error);
}

void ServerBrowser::SendPings(double now_s) {
  const uint32_t nonce = next_nonce_++;
  pings_.push_back({nonce, now_s, UdpSocket::Now()});
  const std::vector<uint8_t> ping = BuildDiscoveryPing(nonce);
  for (const ENetAddress& to : lan_)
    socket_.SendTo(to, ping);
}

void ServerBrowser::SendQuery(Query* query, double now_s) {
  socket_.SendTo(query->to, BuildQueryRequest(QueryKind::kInfo, query->challenge));
  query->sent_s = now_s;
  query->sent_at_s = UdpSocket::Now();
}

void ServerBrowser::StartQuery(BrowserSource source, const std::string& address, double now_s) {
  BrowserEntry entry;
  entry.source = source;
  entry.address = address;
  Query query;
  std::string error;
  if (!ParseAddress(address, &query.to, &error)) {
    entry.state = BrowserState::kBadAddress;
    entry.error = error;
    entries_.push_back(std::move(entry));
    return;
  }
  query.entry = entries_.size();
  query.started_s = now_s;
  entries_.push_back(std::move(entry));
  SendQuery(&query, now_s);
  queries_.push_back(query);
}

void ServerBrowser::Refresh(const std::vector<std::string>& favourites, double now_s) {
  entries_.clear();
  queries_.clear();
  pings_.clear();
  lan_instances_.clear();
  lan_started_s_ = now_s;
  lan_open_ = true;
  SendPings(now_s);
  for (const std::string& address : favourites)
    StartQuery(BrowserSource::kFavourite, address, now_s);
  if (!direct_.empty()) StartQuery(BrowserSource::kDirect, direct_, now_s);
}

void ServerBrowser::EraseEntry(size_t i) {
  entries_.erase(entries_.begin() + static_cast<std::ptrdiff_t>(i));
  std::erase_if(queries_, [i](const Query& q) { return q.entry == i; });
  for (Query& q : queries_) {
    if (q.entry > i) --q.entry;
  }
}

void ServerBrowser::QueryDirect(const std::string& address, double now_s) {
  const auto old = std::find_if(entries_.begin(), entries_.end(), [](const BrowserEntry& e) {
    return e.source == BrowserSource::kDirect;
  });
  if (old != entries_.end()) EraseEntry(static_cast<size_t>(old - entries_.begin()));
  direct_ = address;
  StartQuery(BrowserSource::kDirect, address, now_s);
}

void ServerBrowser::QueryFavourite(const std::string& address, double now_s) {
  const bool listed = std::any_of(entries_.begin(), entries_.end(), [&](const BrowserEntry& e) {
    return e.source == BrowserSource::kFavourite && e.address == address;
  });
  if (!listed) StartQuery(BrowserSource::kFavourite, address, now_s);
}

void ServerBrowser::ForgetFavourite(const std::string& address) {
  const auto row = std::find_if(entries_.begin(), entries_.end(), [&](const BrowserEntry& e) {
    return e.source == BrowserSource::kFavourite && e.address == address;
  });
  if (row != entries_.end()) EraseEntry(static_cast<size_t>(row - entries_.begin()));
}

void ServerBrowser::HandleDatagram(std::span<const uint8_t> bytes, const ENetAddress& from,
                                   double now_s, double arrival_s) {
  DiscoveryAnswer answer;
  if (ParseDiscoveryAnswer(bytes, &answer)) {
    const auto ping = std::find_if(pings_.begin(), pings_.end(),
                                   [&](const Ping& p) { return p.nonce == answer.nonce; });
    if (ping == pings_.end()) return;  // not ours, or from an earlier refresh
    if (std::find(lan_instances_.begin(), lan_instances_.end(), answer.instance) !=
        lan_instances_.end()) {
      return;  // the same server heard again (another broadcast address, or the resend)
    }
    BrowserEntry entry;
    entry.source = BrowserSource::kLan;
    entry.state = BrowserState::kAnswered;
    ENetAddress game = from;
    game.port = answer.game_port;
    entry.address = AddressToString(game);
    entry.info.name = answer.name;
    entry.info.map = answer.level;
    entry.info.players = answer.players;
    entry.info.max_players = answer.max_players;
    entry.info.bots = answer.bots;
    entry.info.game_port = answer.game_port;
    entry.info.version = std::to_string(answer.protocol_version);
    entry.protocol_version = answer.protocol_version;
    entry.ping_ms = RoundTripMs(ping->sent_at_s, arrival_s);
    lan_instances_.push_back(answer.instance);
    entries_.push_back(std::move(entry));
    return;
  }
  if (!IsQueryDatagram(bytes)) return;
  uint32_t challenge = 0;
  const bool is_challenge = ParseChallengeReply(bytes, &challenge);
  ServerInfo info;
  const bool is_info = !is_challenge && ParseInfoReply(bytes, &info);
  // Every query to that address takes it (a favourite may also be the typed address).
  for (Query& q : queries_) {
    if (q.done || !SameAddress(q.to, from)) continue;
    if (is_challenge) {
      q.challenge = challenge;
      SendQuery(&q, now_s);
    } else if (is_info) {
      BrowserEntry& entry = entries_[q.entry];
      entry.protocol_version = ParseVersion(info.version);
      entry.info = info;
      entry.state = BrowserState::kAnswered;
      entry.ping_ms = RoundTripMs(q.sent_at_s, arrival_s);
      q.done = true;
    }
  }
}

void ServerBrowser::Poll(double now_s) {
  std::vector<uint8_t> bytes;
  ENetAddress from{};
  double arrival_s = 0.0;
  for (int i = 0; i < kMaxDatagramsPerPoll; ++i) {
    const UdpSocket::Received got = socket_.Receive(&bytes, &from, &arrival_s);
    if (got == UdpSocket::Received::kNothing) break;
    if (got == UdpSocket::Received::kDatagram) HandleDatagram(bytes, from, now_s, arrival_s);
  }
  for (Query& q : queries_) {
    if (q.done) continue;
    if (now_s - q.started_s >= options_.timeout_s) {
      entries_[q.entry].state = BrowserState::kNoAnswer;
      q.done = true;
    } else if (now_s - q.sent_s >= options_.resend_s) {
      SendQuery(&q, now_s);
    }
  }
  const bool lan_open = now_s - lan_started_s_ < options_.timeout_s;
  if (lan_open && static_cast<int>(pings_.size()) < kPingsPerRefresh &&
      now_s - pings_.back().sent_s >= options_.resend_s) {
    SendPings(now_s);
  }
  if (!lan_open) pings_.clear();
  lan_open_ = lan_open;
}

bool ServerBrowser::Busy() const {
  return lan_open_ ||
         std::any_of(queries_.begin(), queries_.end(), [](const Query& q) { return !q.done; });
}

}  // namespace howl
