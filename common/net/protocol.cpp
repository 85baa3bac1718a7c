#include "common/net/protocol.hpp"

#include <cmath>
#include <numbers>

namespace howl {
namespace {

// Reads from a fixed byte range; sgetn past the end returns short, which Cereal turns into an
// exception.
class SpanReadBuf : public std::streambuf {
 public:
  explicit SpanReadBuf(std::span<const uint8_t> bytes) {
    char* begin = const_cast<char*>(reinterpret_cast<const char*>(bytes.data()));
    setg(begin, begin, begin + bytes.size());
  }
  size_t Remaining() const { return static_cast<size_t>(egptr() - gptr()); }
};

template <class M>
bool DecodeAs(SpanReadBuf& buf, Message* out) {
  std::istream stream(&buf);
  M message;
  {
    cereal::BinaryInputArchive ar(stream);
    ar(message);
  }
  *out = std::move(message);
  return true;
}

bool ValidEnums(const Message& m) {
  if (const auto* s = std::get_if<Snapshot>(&m)) {
    return s->phase == RoundPhase::kPlaying || s->phase == RoundPhase::kIntermission;
  }
  if (const auto* r = std::get_if<RoundEvent>(&m)) {
    return r->phase == RoundPhase::kPlaying || r->phase == RoundPhase::kIntermission;
  }
  if (const auto* e = std::get_if<ShotEvent>(&m)) {
    return static_cast<uint8_t>(e->hit) <= static_cast<uint8_t>(HitKind::kPlayer);
  }
  return true;
}

}  // namespace

const char* ReasonText(DisconnectReason reason) {
  switch (reason) {
    case DisconnectReason::kNone:
      return "disconnected";
    case DisconnectReason::kServerFull:
      return "server is full";
    case DisconnectReason::kVersionMismatch:
      return "protocol version mismatch";
    case DisconnectReason::kServerShutdown:
      return "server is shutting down";
    case DisconnectReason::kMalformedPacket:
      return "malformed packet";
    case DisconnectReason::kHelloTimeout:
      return "no hello in time";
    case DisconnectReason::kBadName:
      return "invalid player name";
    case DisconnectReason::kAbuse:
      return "too many invalid messages";
    case DisconnectReason::kIdleTimeout:
      return "idle for too long";
    case DisconnectReason::kClientQuit:
      return "client quit";
    case DisconnectReason::kTooManyConnections:
      return "too many connections from this address";
  }
  return "unknown reason";
}

const char* ReasonText(uint32_t reason) {
  return ReasonText(static_cast<DisconnectReason>(reason));
}

bool Decode(std::span<const uint8_t> bytes, Message* out, const char** error) {
  const char* unused = nullptr;
  if (error == nullptr) error = &unused;
  if (bytes.empty()) {
    *error = "empty packet";
    return false;
  }
  if (bytes.size() > kMaxPacketBytes) {
    *error = "packet too large";
    return false;
  }
  SpanReadBuf buf(bytes.subspan(1));
  try {
    bool ok = false;
    switch (static_cast<MsgType>(bytes[0])) {
      case MsgType::kHello:
        ok = DecodeAs<Hello>(buf, out);
        break;
      case MsgType::kWelcome:
        ok = DecodeAs<Welcome>(buf, out);
        break;
      case MsgType::kInput:
        ok = DecodeAs<InputPacket>(buf, out);
        break;
      case MsgType::kSnapshot:
        ok = DecodeAs<Snapshot>(buf, out);
        break;
      case MsgType::kPlayerJoined:
        ok = DecodeAs<PlayerJoined>(buf, out);
        break;
      case MsgType::kPlayerLeft:
        ok = DecodeAs<PlayerLeft>(buf, out);
        break;
      case MsgType::kShot:
        ok = DecodeAs<ShotEvent>(buf, out);
        break;
      case MsgType::kScore:
        ok = DecodeAs<ScoreEvent>(buf, out);
        break;
      case MsgType::kRound:
        ok = DecodeAs<RoundEvent>(buf, out);
        break;
      default:
        *error = "unknown message type";
        return false;
    }
    if (!ok) return false;
  } catch (const DecodeError& e) {
    *error = e.what;
    return false;
  } catch (const cereal::Exception&) {
    *error = "truncated message";
    return false;
  }
  if (buf.Remaining() != 0) {
    *error = "trailing bytes";
    return false;
  }
  if (!ValidEnums(*out)) {
    *error = "invalid enum value";
    return false;
  }
  return true;
}

// 1/256 m steps cover +-128 m around the level's centre.
constexpr float kCoordScale = 256.0f;
constexpr float kCoordMax = 32767.0f / kCoordScale;

int16_t QuantizeCoord(float metres) {
  if (!std::isfinite(metres)) return 0;
  const float clamped = std::fmax(-kCoordMax, std::fmin(kCoordMax, metres));
  return static_cast<int16_t>(std::lround(clamped * kCoordScale));
}

float DequantizeCoord(int16_t q) {
  return static_cast<float>(q) / kCoordScale;
}

uint16_t QuantizeYaw(float radians) {
  if (!std::isfinite(radians)) return 0;
  constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;
  float wrapped = std::fmod(radians, kTwoPi);
  if (wrapped < 0.0f) wrapped += kTwoPi;
  return static_cast<uint16_t>(static_cast<uint32_t>(std::lround(wrapped / kTwoPi * 65536.0f)) &
                               0xFFFFu);
}

float DequantizeYaw(uint16_t q) {
  return static_cast<float>(q) * (2.0f * std::numbers::pi_v<float> / 65536.0f);
}

int8_t QuantizeAxis(float axis) {
  if (!std::isfinite(axis)) return 0;
  const float clamped = std::fmax(-1.0f, std::fmin(1.0f, axis));
  return static_cast<int8_t>(std::lround(clamped * 127.0f));
}

float DequantizeAxis(int8_t q) {
  const float v = static_cast<float>(q) / 127.0f;
  return v < -1.0f ? -1.0f : v;
}

}  // namespace howl
