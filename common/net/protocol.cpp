#include "common/net/protocol.hpp"

#include "common/net/bit_stream_serialize.hpp"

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

// One input stream per thread, pointed at each packet in turn (see EncodeStream): constructing
// a std::istream per packet costs more than decoding an input packet.
class DecodeStream {
 public:
  explicit DecodeStream(SpanReadBuf* buf) : stream_(Stream()) { stream_.rdbuf(buf); }
  ~DecodeStream() { stream_.rdbuf(nullptr); }
  std::istream& get() { return stream_; }

 private:
  static std::istream& Stream() {
    thread_local std::istream s(nullptr);
    return s;
  }
  std::istream& stream_;
};

// Decodes into a fresh M, so a field a message leaves out of its archive keeps its default.
template <class M>
bool DecodeAs(SpanReadBuf& buf, Message* out) {
  M message;
  {
    DecodeStream stream(&buf);
    cereal::BinaryInputArchive ar(stream.get());
    ar(message);
  }
  *out = std::move(message);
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
    case DisconnectReason::kTimedOut:
      return "connection timed out";
    case DisconnectReason::kMatchOver:
      return "the match is over";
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
      case MsgType::kPings:
        ok = DecodeAs<PingTable>(buf, out);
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
  return true;
}

glm::vec3 AimPoint(const InputCmd& cmd) {
  return glm::vec3(DequantizeCoord(cmd.aim[0]), DequantizeCoord(cmd.aim[1]),
                   DequantizeCoord(cmd.aim[2]));
}

namespace {
constexpr int kInAxes = 0, kInYaw = 1, kInAim = 2, kInButtons = 3, kInView = 4;
}

namespace {

// Inputs, once for writing and reading: the first in full, each next one (sequences are
// consecutive) as the fields that changed from the one before. The yaw and the aim point turn and
// slide on smoothly from tick to tick, so from the third input on each is sent against where the
// two before it carry it: a steady turn or sweep costs its mask bit alone.
template <class S>
bool SerializeInputs(S& s, std::vector<InputCmd>& inputs) {
  constexpr bool kReading = S::kReading;
  uint32_t count = static_cast<uint32_t>(inputs.size());
  if (!s.Bits(count, 4)) return false;
  if (kReading) {
    if (count == 0 || count > kMaxInputsPerPacket) return false;
    inputs.assign(count, InputCmd{});
  }
  for (size_t i = 0; i < count; ++i) {
    InputCmd& c = inputs[i];
    if (i == 0) {
      if (!s.Bits(c.sequence, 32) || !SerializeBits(s, c.forward, 8) ||
          !SerializeBits(s, c.right, 8) || !SerializeBits(s, c.yaw, 16)) {
        return false;
      }
      for (int k = 0; k < 3; ++k) {
        if (!SerializeBits(s, c.aim[k], 16)) return false;
      }
      if (!SerializeBits(s, c.buttons, 8) || !s.Bits(c.view_time, 32)) return false;
      continue;
    }
    const InputCmd& p = inputs[i - 1];
    const InputCmd* pp = i >= 2 ? &inputs[i - 2] : nullptr;
    const uint16_t yaw_base = pp ? static_cast<uint16_t>(p.yaw + (p.yaw - pp->yaw)) : p.yaw;
    int64_t aim_base[3];
    bool aim_base_fits = true;
    for (int k = 0; k < 3; ++k) {
      aim_base[k] = pp ? 2 * int64_t{p.aim[k]} - pp->aim[k] : p.aim[k];
      aim_base_fits = aim_base_fits && aim_base[k] >= std::numeric_limits<int16_t>::min() &&
                      aim_base[k] <= std::numeric_limits<int16_t>::max();
    }
    if (kReading) {
      c = p;
      c.sequence = p.sequence + 1;
      c.yaw = yaw_base;
    }
    // The view time advances one tick per input unless it says otherwise.
    const uint32_t view_base = p.view_time + kViewTimeScale;
    if (kReading) c.view_time = view_base;
    uint32_t mask = 0;
    if (!kReading) {
      if (c.forward != p.forward || c.right != p.right) mask |= 1u << kInAxes;
      if (c.yaw != yaw_base) mask |= 1u << kInYaw;
      if (c.aim[0] != aim_base[0] || c.aim[1] != aim_base[1] || c.aim[2] != aim_base[2]) {
        mask |= 1u << kInAim;
      }
      if (c.buttons != p.buttons) mask |= 1u << kInButtons;
      if (c.view_time != view_base) mask |= 1u << kInView;
    }
    if (!s.Bits(mask, 5)) return false;
    if ((mask & (1u << kInAxes)) &&
        (!SerializeBits(s, c.forward, 8) || !SerializeBits(s, c.right, 8))) {
      return false;
    }
    if ((mask & (1u << kInYaw)) && !SerializeWrappingDelta(s, c.yaw, yaw_base)) return false;
    if (mask & (1u << kInAim)) {
      for (int k = 0; k < 3; ++k) {
        if (!SerializeDelta16(s, c.aim[k], aim_base[k])) return false;
      }
    } else if (kReading) {
      // Carried on: only a point inside the coordinate range.
      if (!aim_base_fits) return false;
      for (int k = 0; k < 3; ++k)
        c.aim[k] = static_cast<int16_t>(aim_base[k]);
    }
    if ((mask & (1u << kInButtons)) && !SerializeBits(s, c.buttons, 8)) return false;
    if ((mask & (1u << kInView)) && !SerializeWrappingDelta(s, c.view_time, view_base)) {
      return false;
    }
  }
  return true;
}

}  // namespace

void EncodeInputs(std::span<const InputCmd> inputs, std::vector<uint8_t>* payload) {
  std::vector<InputCmd> first(inputs.begin(),
                              inputs.begin() + std::min(inputs.size(), kMaxInputsPerPacket));
  WriteBitStream s(payload);
  SerializeInputs(s, first);
}

bool DecodeInputs(std::span<const uint8_t> payload, std::vector<InputCmd>* inputs,
                  const char** error) {
  *error = "corrupt input packet";
  ReadBitStream s(payload);
  if (!SerializeInputs(s, *inputs)) return false;
  if (!s.AtEnd()) {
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
