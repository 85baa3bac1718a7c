// Valve's server query protocol (A2S_INFO, A2S_PLAYER, A2S_RULES and their challenge), as
// server browsers and tools such as qstat speak it, without sockets: requests are parsed and
// replies built here, for howl-server (query_responder.hpp) and for the client's server browser.
//
// Every datagram starts with the 0xFFFFFFFF header (one unsplit packet); numbers are little
// endian; strings are UTF-8 ended by a NUL byte. Replies built here always fit one datagram of
// kMaxQueryReplyBytes: howl never sends the split-packet form. Parsers return false on anything
// short, truncated or unknown.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace howl {

// Steam's packet size without the IP and UDP headers.
constexpr size_t kMaxQueryReplyBytes = 1400;
// Strings in replies are cut to this many bytes (at a UTF-8 character boundary).
constexpr size_t kMaxQueryStringBytes = 64;
// The challenge value a client sends to ask for one.
constexpr uint32_t kNoChallenge = 0xFFFFFFFFu;

// What a query reports about a server. Filled by howl::Server::QueryInfo() on the server side
// and by the parsers on the client side.
struct ServerInfo {
  struct Player {
    uint8_t index = 0;
    std::string name;
    int32_t score = 0;        // the player's match total
    float duration_s = 0.0f;  // seconds since it connected
    bool bot = false;         // not on the wire: A2S_PLAYER does not say
  };
  // The A2S_INFO protocol byte: 17 is what Source servers send; howl's own protocol version is
  // `version`.
  uint8_t protocol = 17;
  std::string name;
  std::string map;  // level name, the level file's stem
  std::string folder = "howl";
  std::string game = "howl";
  uint16_t app_id = 0;  // Steam application id: howl has none
  uint8_t players = 0;  // joined players, bots included
  uint8_t max_players = 0;
  uint8_t bots = 0;
  char server_type = 'd';  // dedicated
  char environment = 'l';  // Linux
  bool password = false;
  bool vac = false;
  std::string version;     // howl's protocol version, e.g. "2"
  uint16_t game_port = 0;  // the extra data's port (0: not sent / not received)
  std::vector<Player> player_list;
  std::vector<std::pair<std::string, std::string>> rules;  // name, value
};

enum class QueryKind : uint8_t { kInfo, kPlayers, kRules };

struct QueryRequest {
  QueryKind kind = QueryKind::kInfo;
  // What the client sent: kNoChallenge to ask for one. A2S_INFO may come without any
  // (has_challenge false), as it did before the 2020 change.
  bool has_challenge = false;
  uint32_t challenge = kNoChallenge;
};

// True for a datagram that starts with the 0xFFFFFFFF header: a query, never ENet (whose first
// header bytes cannot be 0xFFFF without compression, which howl does not use).
bool IsQueryDatagram(std::span<const uint8_t> datagram);
// Parses A2S_INFO ('T' "Source Engine Query\0", with or without a 4-byte challenge), A2S_PLAYER
// ('U') and A2S_RULES ('V') with their 4-byte challenge, exactly; false for anything else,
// including A2S_SERVERQUERY_GETCHALLENGE ('W'), whose answer would be larger than the request.
bool ParseQueryRequest(std::span<const uint8_t> datagram, QueryRequest* out);

// Server side. S2C_CHALLENGE ('A'): 9 bytes, never more than the request it answers.
std::vector<uint8_t> BuildChallengeReply(uint32_t challenge);
// 'I', 'D' and 'E' replies, at most kMaxQueryReplyBytes: strings are cut to
// kMaxQueryStringBytes, the player list and the rules to what fits (the count says how many).
std::vector<uint8_t> BuildInfoReply(const ServerInfo& info);
std::vector<uint8_t> BuildPlayersReply(const ServerInfo& info);
std::vector<uint8_t> BuildRulesReply(const ServerInfo& info);

// Client side. A2S_INFO without a challenge (kNoChallenge) or with one; A2S_PLAYER and A2S_RULES
// always carry one (kNoChallenge asks for it).
std::vector<uint8_t> BuildQueryRequest(QueryKind kind, uint32_t challenge);
bool ParseChallengeReply(std::span<const uint8_t> datagram, uint32_t* challenge);
bool ParseInfoReply(std::span<const uint8_t> datagram, ServerInfo* out);
// Fills out->player_list; other fields are left alone.
bool ParsePlayersReply(std::span<const uint8_t> datagram, ServerInfo* out);
// Fills out->rules; other fields are left alone.
bool ParseRulesReply(std::span<const uint8_t> datagram, ServerInfo* out);

}  // namespace howl
