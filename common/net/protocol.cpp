#include "common/net/protocol.hpp"

#include "common/net/bitstream.hpp"

#include <algorithm>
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

glm::vec3 AimPoint(const InputCmd& cmd) {
  return glm::vec3(DequantizeCoord(cmd.aim[0]), DequantizeCoord(cmd.aim[1]),
                   DequantizeCoord(cmd.aim[2]));
}

namespace {
constexpr int kInAxes = 0, kInYaw = 1, kInAim = 2, kInButtons = 3, kInView = 4;
}

void EncodeInputs(std::span<const InputCmd> inputs, std::vector<uint8_t>* payload) {
  BitWriter w(payload);
  const size_t count = std::min(inputs.size(), kMaxInputsPerPacket);
  w.Write(static_cast<uint32_t>(count), 4);
  for (size_t i = 0; i < count; ++i) {
    const InputCmd& c = inputs[i];
    if (i == 0) {
      w.Write(c.sequence, 32);
      w.Write(static_cast<uint8_t>(c.forward), 8);
      w.Write(static_cast<uint8_t>(c.right), 8);
      w.Write(c.yaw, 16);
      for (int k = 0; k < 3; ++k)
        w.Write(static_cast<uint16_t>(c.aim[k]), 16);
      w.Write(c.buttons, 8);
      w.Write(c.view_time, 32);
      continue;
    }
    // Sequences are consecutive; each later input says only what changed from the one before.
    const InputCmd& p = inputs[i - 1];
    uint32_t mask = 0;
    if (c.forward != p.forward || c.right != p.right) mask |= 1u << kInAxes;
    if (c.yaw != p.yaw) mask |= 1u << kInYaw;
    if (c.aim[0] != p.aim[0] || c.aim[1] != p.aim[1] || c.aim[2] != p.aim[2]) {
      mask |= 1u << kInAim;
    }
    if (c.buttons != p.buttons) mask |= 1u << kInButtons;
    if (c.view_time != p.view_time + kViewTimeScale) mask |= 1u << kInView;
    w.Write(mask, 5);
    if (mask & (1u << kInAxes)) {
      w.Write(static_cast<uint8_t>(c.forward), 8);
      w.Write(static_cast<uint8_t>(c.right), 8);
    }
    if (mask & (1u << kInYaw)) w.WriteDelta(static_cast<int16_t>(c.yaw - p.yaw));
    if (mask & (1u << kInAim)) {
      for (int k = 0; k < 3; ++k)
        w.WriteDelta(static_cast<int32_t>(c.aim[k]) - p.aim[k]);
    }
    if (mask & (1u << kInButtons)) w.Write(c.buttons, 8);
    if (mask & (1u << kInView)) {
      w.WriteDelta(static_cast<int32_t>(c.view_time - p.view_time - kViewTimeScale));
    }
  }
}

bool DecodeInputs(std::span<const uint8_t> payload, std::vector<InputCmd>* inputs,
                  const char** error) {
  *error = "corrupt input packet";
  BitReader r(payload);
  uint32_t count = 0;
  if (!r.Read(4, &count) || count == 0 || count > kMaxInputsPerPacket) return false;
  inputs->assign(count, InputCmd{});
  uint32_t v = 0;
  for (size_t i = 0; i < count; ++i) {
    InputCmd& c = (*inputs)[i];
    if (i == 0) {
      if (!r.Read(32, &c.sequence)) return false;
      if (!r.Read(8, &v)) return false;
      c.forward = static_cast<int8_t>(static_cast<uint8_t>(v));
      if (!r.Read(8, &v)) return false;
      c.right = static_cast<int8_t>(static_cast<uint8_t>(v));
      if (!r.Read(16, &v)) return false;
      c.yaw = static_cast<uint16_t>(v);
      for (int k = 0; k < 3; ++k) {
        if (!r.Read(16, &v)) return false;
        c.aim[k] = static_cast<int16_t>(static_cast<uint16_t>(v));
      }
      if (!r.Read(8, &v)) return false;
      c.buttons = static_cast<uint8_t>(v);
      if (!r.Read(32, &c.view_time)) return false;
      continue;
    }
    const InputCmd& p = (*inputs)[i - 1];
    c = p;
    c.sequence = p.sequence + 1;
    c.view_time = p.view_time + kViewTimeScale;
    uint32_t mask = 0;
    if (!r.Read(5, &mask)) return false;
    if (mask & (1u << kInAxes)) {
      if (!r.Read(8, &v)) return false;
      c.forward = static_cast<int8_t>(static_cast<uint8_t>(v));
      if (!r.Read(8, &v)) return false;
      c.right = static_cast<int8_t>(static_cast<uint8_t>(v));
    }
    int32_t d = 0;
    if (mask & (1u << kInYaw)) {
      if (!r.ReadDelta(&d) || d < -32768 || d > 32767) return false;
      c.yaw = static_cast<uint16_t>(p.yaw + static_cast<uint16_t>(static_cast<int16_t>(d)));
    }
    if (mask & (1u << kInAim)) {
      for (int k = 0; k < 3; ++k) {
        if (!r.ReadDelta(&d)) return false;
        const int64_t a = static_cast<int64_t>(p.aim[k]) + d;
        if (a < -32768 || a > 32767) return false;
        c.aim[k] = static_cast<int16_t>(a);
      }
    }
    if (mask & (1u << kInButtons)) {
      if (!r.Read(8, &v)) return false;
      c.buttons = static_cast<uint8_t>(v);
    }
    if (mask & (1u << kInView)) {
      if (!r.ReadDelta(&d)) return false;
      c.view_time = p.view_time + kViewTimeScale + static_cast<uint32_t>(d);
    }
  }
  if (!r.AtEnd()) {
    *error = "trailing input bits";
    return false;
  }
  return true;
}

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
