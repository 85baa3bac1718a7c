#include "common/net/a2s.hpp"

#include <cstring>

namespace howl {
namespace {

constexpr uint8_t kHeader[4] = {0xFF, 0xFF, 0xFF, 0xFF};
constexpr uint8_t kInfoRequest = 'T';
constexpr uint8_t kPlayersRequest = 'U';
constexpr uint8_t kRulesRequest = 'V';
constexpr uint8_t kChallengeReply = 'A';
constexpr uint8_t kInfoReply = 'I';
constexpr uint8_t kPlayersReply = 'D';
constexpr uint8_t kRulesReply = 'E';
constexpr char kInfoPayload[] = "Source Engine Query";  // sent with its NUL
constexpr size_t kInfoPayloadBytes = sizeof(kInfoPayload);
// Extra data flag bits of A2S_INFO, in the order their fields follow.
constexpr uint8_t kEdfPort = 0x80;
constexpr uint8_t kEdfSteamId = 0x10;
constexpr uint8_t kEdfSourceTv = 0x40;
constexpr uint8_t kEdfKeywords = 0x20;
constexpr uint8_t kEdfGameId = 0x01;

// Appends to a buffer that never grows past `limit` bytes; Fits() says whether a field would.
class Writer {
 public:
  explicit Writer(size_t limit) : limit_(limit) { bytes_.reserve(limit < 256 ? limit : 256); }
  bool Fits(size_t n) const { return bytes_.size() + n <= limit_; }
  void U8(uint8_t v) { bytes_.push_back(v); }
  void U16(uint16_t v) {
    U8(static_cast<uint8_t>(v));
    U8(static_cast<uint8_t>(v >> 8));
  }
  void U32(uint32_t v) {
    U16(static_cast<uint16_t>(v));
    U16(static_cast<uint16_t>(v >> 16));
  }
  void F32(float v) {
    uint32_t bits = 0;
    std::memcpy(&bits, &v, sizeof(bits));
    U32(bits);
  }
  void Str(const std::string& s) {
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    U8(0);
  }
  void PatchU8(size_t at, uint8_t v) { bytes_[at] = v; }
  void PatchU16(size_t at, uint16_t v) {
    bytes_[at] = static_cast<uint8_t>(v);
    bytes_[at + 1] = static_cast<uint8_t>(v >> 8);
  }
  size_t Size() const { return bytes_.size(); }
  std::vector<uint8_t> Take() { return std::move(bytes_); }

 private:
  size_t limit_;
  std::vector<uint8_t> bytes_;
};

// Reads from a datagram; every read fails once the bytes run out, and stays failed.
class Reader {
 public:
  explicit Reader(std::span<const uint8_t> bytes) : bytes_(bytes) {}
  bool U8(uint8_t* v) {
    if (!Need(1)) return false;
    *v = bytes_[pos_++];
    return true;
  }
  bool U16(uint16_t* v) {
    if (!Need(2)) return false;
    *v = static_cast<uint16_t>(bytes_[pos_] | (bytes_[pos_ + 1] << 8));
    pos_ += 2;
    return true;
  }
  bool U32(uint32_t* v) {
    if (!Need(4)) return false;
    *v = static_cast<uint32_t>(bytes_[pos_]) | (static_cast<uint32_t>(bytes_[pos_ + 1]) << 8) |
         (static_cast<uint32_t>(bytes_[pos_ + 2]) << 16) |
         (static_cast<uint32_t>(bytes_[pos_ + 3]) << 24);
    pos_ += 4;
    return true;
  }
  bool F32(float* v) {
    uint32_t bits = 0;
    if (!U32(&bits)) return false;
    std::memcpy(v, &bits, sizeof(bits));
    return true;
  }
  bool Skip(size_t n) {
    if (!Need(n)) return false;
    pos_ += n;
    return true;
  }
  // A NUL-terminated string; false if no NUL follows.
  bool Str(std::string* s) {
    if (!ok_) return false;
    const void* end = std::memchr(bytes_.data() + pos_, 0, bytes_.size() - pos_);
    if (end == nullptr) return Fail();
    const size_t length = static_cast<const uint8_t*>(end) - (bytes_.data() + pos_);
    s->assign(reinterpret_cast<const char*>(bytes_.data() + pos_), length);
    pos_ += length + 1;
    return true;
  }
  bool AtEnd() const { return ok_ && pos_ == bytes_.size(); }
  size_t Left() const { return ok_ ? bytes_.size() - pos_ : 0; }

 private:
  bool Need(size_t n) {
    if (!ok_ || bytes_.size() - pos_ < n) return Fail();
    return true;
  }
  bool Fail() {
    ok_ = false;
    return false;
  }
  std::span<const uint8_t> bytes_;
  size_t pos_ = 0;
  bool ok_ = true;
};

// At most kMaxQueryStringBytes, cut before a UTF-8 continuation byte so no character is split;
// NUL bytes would end the string early on the wire, so they are left out.
std::string WireString(const std::string& s) {
  std::string out;
  out.reserve(s.size() < kMaxQueryStringBytes ? s.size() : kMaxQueryStringBytes);
  for (char c : s) {
    if (c != '\0') out.push_back(c);
  }
  if (out.size() > kMaxQueryStringBytes) {
    size_t cut = kMaxQueryStringBytes;
    while (cut > 0 && (static_cast<uint8_t>(out[cut]) & 0xC0) == 0x80)
      --cut;
    out.resize(cut);
  }
  return out;
}

Writer StartReply(uint8_t type) {
  Writer w(kMaxQueryReplyBytes);
  for (uint8_t b : kHeader)
    w.U8(b);
  w.U8(type);
  return w;
}

// Checks the header and the type byte, leaving `r` after them.
bool StartParse(Reader* r, uint8_t type) {
  uint32_t header = 0;
  uint8_t got = 0;
  return r->U32(&header) && header == 0xFFFFFFFFu && r->U8(&got) && got == type;
}

}  // namespace

bool IsQueryDatagram(std::span<const uint8_t> datagram) {
  return datagram.size() >= sizeof(kHeader) &&
         std::memcmp(datagram.data(), kHeader, sizeof(kHeader)) == 0;
}

bool ParseQueryRequest(std::span<const uint8_t> datagram, QueryRequest* out) {
  if (!IsQueryDatagram(datagram) || datagram.size() < 5) return false;
  const uint8_t type = datagram[4];
  const std::span<const uint8_t> body = datagram.subspan(5);
  auto read_challenge = [](std::span<const uint8_t> bytes) {
    return static_cast<uint32_t>(bytes[0]) | (static_cast<uint32_t>(bytes[1]) << 8) |
           (static_cast<uint32_t>(bytes[2]) << 16) | (static_cast<uint32_t>(bytes[3]) << 24);
  };
  QueryRequest request;
  if (type == kInfoRequest) {
    if (body.size() != kInfoPayloadBytes && body.size() != kInfoPayloadBytes + 4) return false;
    if (std::memcmp(body.data(), kInfoPayload, kInfoPayloadBytes) != 0) return false;
    request.kind = QueryKind::kInfo;
    request.has_challenge = body.size() == kInfoPayloadBytes + 4;
    if (request.has_challenge) request.challenge = read_challenge(body.subspan(kInfoPayloadBytes));
  } else if (type == kPlayersRequest || type == kRulesRequest) {
    if (body.size() != 4) return false;
    request.kind = type == kPlayersRequest ? QueryKind::kPlayers : QueryKind::kRules;
    request.has_challenge = true;
    request.challenge = read_challenge(body);
  } else {
    return false;
  }
  *out = request;
  return true;
}

std::vector<uint8_t> BuildChallengeReply(uint32_t challenge) {
  Writer w = StartReply(kChallengeReply);
  w.U32(challenge);
  return w.Take();
}

std::vector<uint8_t> BuildInfoReply(const ServerInfo& info) {
  // Six strings of at most kMaxQueryStringBytes + 1 and 19 fixed bytes: always fits.
  static_assert(5 + 6 * (kMaxQueryStringBytes + 1) + 19 <= kMaxQueryReplyBytes);
  Writer w = StartReply(kInfoReply);
  w.U8(info.protocol);
  w.Str(WireString(info.name));
  w.Str(WireString(info.map));
  w.Str(WireString(info.folder));
  w.Str(WireString(info.game));
  w.U16(info.app_id);
  w.U8(info.players);
  w.U8(info.max_players);
  w.U8(info.bots);
  w.U8(static_cast<uint8_t>(info.server_type));
  w.U8(static_cast<uint8_t>(info.environment));
  w.U8(info.password ? 1 : 0);
  w.U8(info.vac ? 1 : 0);
  w.Str(WireString(info.version));
  if (info.game_port != 0) {
    w.U8(kEdfPort);
    w.U16(info.game_port);
  }
  return w.Take();
}

std::vector<uint8_t> BuildPlayersReply(const ServerInfo& info) {
  Writer w = StartReply(kPlayersReply);
  const size_t count_at = w.Size();
  w.U8(0);
  uint8_t count = 0;
  for (const ServerInfo::Player& p : info.player_list) {
    const std::string name = WireString(p.name);
    if (count == 255 || !w.Fits(1 + name.size() + 1 + 4 + 4)) break;
    w.U8(p.index);
    w.Str(name);
    w.U32(static_cast<uint32_t>(p.score));
    w.F32(p.duration_s);
    ++count;
  }
  w.PatchU8(count_at, count);
  return w.Take();
}

std::vector<uint8_t> BuildRulesReply(const ServerInfo& info) {
  Writer w = StartReply(kRulesReply);
  const size_t count_at = w.Size();
  w.U16(0);
  uint16_t count = 0;
  for (const auto& [name, value] : info.rules) {
    const std::string n = WireString(name);
    const std::string v = WireString(value);
    if (count == 0xFFFF || !w.Fits(n.size() + 1 + v.size() + 1)) break;
    w.Str(n);
    w.Str(v);
    ++count;
  }
  w.PatchU16(count_at, count);
  return w.Take();
}

std::vector<uint8_t> BuildQueryRequest(QueryKind kind, uint32_t challenge) {
  Writer w(64);
  for (uint8_t b : kHeader)
    w.U8(b);
  switch (kind) {
    case QueryKind::kInfo:
      w.U8(kInfoRequest);
      for (size_t i = 0; i < kInfoPayloadBytes; ++i)
        w.U8(static_cast<uint8_t>(kInfoPayload[i]));
      if (challenge != kNoChallenge) w.U32(challenge);
      break;
    case QueryKind::kPlayers:
      w.U8(kPlayersRequest);
      w.U32(challenge);
      break;
    case QueryKind::kRules:
      w.U8(kRulesRequest);
      w.U32(challenge);
      break;
  }
  return w.Take();
}

bool ParseChallengeReply(std::span<const uint8_t> datagram, uint32_t* challenge) {
  Reader r(datagram);
  uint32_t value = 0;
  if (!StartParse(&r, kChallengeReply) || !r.U32(&value) || !r.AtEnd()) return false;
  *challenge = value;
  return true;
}

bool ParseInfoReply(std::span<const uint8_t> datagram, ServerInfo* out) {
  Reader r(datagram);
  ServerInfo info;
  uint8_t type = 0, env = 0, password = 0, vac = 0;
  if (!StartParse(&r, kInfoReply) || !r.U8(&info.protocol) || !r.Str(&info.name) ||
      !r.Str(&info.map) || !r.Str(&info.folder) || !r.Str(&info.game) || !r.U16(&info.app_id) ||
      !r.U8(&info.players) || !r.U8(&info.max_players) || !r.U8(&info.bots) || !r.U8(&type) ||
      !r.U8(&env) || !r.U8(&password) || !r.U8(&vac) || !r.Str(&info.version)) {
    return false;
  }
  info.server_type = static_cast<char>(type);
  info.environment = static_cast<char>(env);
  info.password = password != 0;
  info.vac = vac != 0;
  uint8_t edf = 0;
  if (r.Left() > 0) {
    if (!r.U8(&edf)) return false;
    std::string ignored;
    if ((edf & kEdfPort) != 0 && !r.U16(&info.game_port)) return false;
    if ((edf & kEdfSteamId) != 0 && !r.Skip(8)) return false;
    if ((edf & kEdfSourceTv) != 0 && (!r.Skip(2) || !r.Str(&ignored))) return false;
    if ((edf & kEdfKeywords) != 0 && !r.Str(&ignored)) return false;
    if ((edf & kEdfGameId) != 0 && !r.Skip(8)) return false;
  }
  if (!r.AtEnd()) return false;
  info.player_list = std::move(out->player_list);
  info.rules = std::move(out->rules);
  *out = std::move(info);
  return true;
}

bool ParsePlayersReply(std::span<const uint8_t> datagram, ServerInfo* out) {
  Reader r(datagram);
  uint8_t count = 0;
  if (!StartParse(&r, kPlayersReply) || !r.U8(&count)) return false;
  std::vector<ServerInfo::Player> players(count);
  for (ServerInfo::Player& p : players) {
    uint32_t score = 0;
    if (!r.U8(&p.index) || !r.Str(&p.name) || !r.U32(&score) || !r.F32(&p.duration_s)) {
      return false;
    }
    p.score = static_cast<int32_t>(score);
  }
  if (!r.AtEnd()) return false;
  out->player_list = std::move(players);
  return true;
}

bool ParseRulesReply(std::span<const uint8_t> datagram, ServerInfo* out) {
  Reader r(datagram);
  uint16_t count = 0;
  if (!StartParse(&r, kRulesReply) || !r.U16(&count)) return false;
  std::vector<std::pair<std::string, std::string>> rules;
  // Each rule takes at least two bytes, so a count beyond that is a lie; nothing is reserved
  // for it.
  if (count > r.Left() / 2) return false;
  rules.resize(count);
  for (auto& [name, value] : rules) {
    if (!r.Str(&name) || !r.Str(&value)) return false;
  }
  if (!r.AtEnd()) return false;
  out->rules = std::move(rules);
  return true;
}

}  // namespace howl
