// The wire protocol shared by howl-server, howl and howl-bot: ids, limits, message types and one
// `serialize` per message (Cereal binary archives) that serves both encode and decode.
//
// Packet data comes from the network and may be malicious: every variable-length field is read
// through a Bounded* helper that checks the length against a fixed limit before allocating, and
// Decode() rejects truncated input, trailing bytes and unknown types by returning false.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <glm/vec3.hpp>

namespace howl {

// Rides in ENet's connect data as (kProtocolMagic << 16) | kProtocolVersion, and again in Hello.
constexpr uint16_t kProtocolMagic = 0x484C;  // "HL"
// 2: Hello carries flags (kHelloBot). 5: snapshot entities carry kSnapSpawnParity.
constexpr uint16_t kProtocolVersion = 5;
constexpr uint32_t ConnectData() {
  return (uint32_t{kProtocolMagic} << 16) | kProtocolVersion;
}

constexpr uint16_t kDefaultPort = 7777;
// Whether the server sends a snapshot at the end of server tick `tick`: `snapshot_rate` ticks of
// every `tick_rate`, as evenly spread as whole ticks allow (the first at tick
// tick_rate / snapshot_rate - 1). Clients use it to know which ticks others will see exactly
// and which they will see interpolated.
constexpr bool IsSnapshotTick(uint64_t tick, uint64_t tick_rate, uint64_t snapshot_rate) {
  if (tick_rate == 0) return false;
  return (tick + 1) * snapshot_rate / tick_rate > tick * snapshot_rate / tick_rate;
}
constexpr int kChannelUnreliable = 0;  // inputs up, snapshots down (unreliable, sequenced)
constexpr int kChannelReliable = 1;    // hello/welcome, events, round changes
constexpr int kChannelCount = 2;

constexpr size_t kMaxPacketBytes = 16 * 1024;  // also ENet's maximumPacketSize
constexpr size_t kMaxPlayers = 64;
constexpr size_t kMaxNameBytes = 16;
constexpr size_t kMaxServerNameBytes = 32;
constexpr size_t kMaxLevelNameBytes = 64;
constexpr size_t kMaxTargets = 32;
constexpr size_t kMaxInputsPerPacket = 8;  // redundancy: the newest inputs, newest last
constexpr size_t kMaxInputPayloadBytes = 256;

// Sent as ENet's disconnect data; the client shows ReasonText().
enum class DisconnectReason : uint32_t {
  kNone = 0,
  kServerFull = 1,
  kVersionMismatch = 2,
  kServerShutdown = 3,
  kMalformedPacket = 4,
  kHelloTimeout = 5,
  kBadName = 6,
  kAbuse = 7,
  kIdleTimeout = 8,
  kClientQuit = 9,
  kTooManyConnections = 10,
  kTimedOut = 11,   // nothing heard from the peer for too long
  kMatchOver = 12,  // the server played the rounds it was started for (--rounds) and ends
};
const char* ReasonText(DisconnectReason reason);
const char* ReasonText(uint32_t reason);

enum class MsgType : uint8_t;
constexpr int ChannelOf(MsgType type);

enum class MsgType : uint8_t {
  kHello = 1,     // client -> server, reliable, first message
  kWelcome = 2,   // server -> client, reliable
  kInput = 3,     // client -> server, unreliable
  kSnapshot = 4,  // server -> client, unreliable
  kPlayerJoined = 5,
  kPlayerLeft = 6,
  kShot = 7,
  kScore = 8,
  kRound = 9,
  kPings = 10,  // server -> client, unreliable: every player's round trip, for the scoreboard
};

// Inputs and snapshots are superseded by the next one; everything else must arrive.
constexpr int ChannelOf(MsgType type) {
  return type == MsgType::kInput || type == MsgType::kSnapshot || type == MsgType::kPings
             ? kChannelUnreliable
             : kChannelReliable;
}

// ---------------------------------------------------------------------------------------------
// Bounded field helpers: one code path for both directions.

template <class Archive>
void BoundedString(Archive& ar, std::string& s, size_t max_bytes);
template <class Archive, class T>
void BoundedVector(Archive& ar, std::vector<T>& v, size_t max_count);
// An enum whose values run from 0 to `last`; anything else fails to decode.
template <class Archive, class E>
void BoundedEnum(Archive& ar, E& value, E last);

// Thrown by the bounded helpers on a length over its limit; Decode() turns it into false.
struct DecodeError {
  const char* what;
};

// ---------------------------------------------------------------------------------------------
// Messages

// Hello flags. Unknown bits fail to decode, so a later flag needs a protocol version.
constexpr uint8_t kHelloBot = 1;  // a program plays, not a person (server queries count bots)
constexpr uint8_t kHelloKnownFlags = kHelloBot;

struct Hello {
  static constexpr MsgType kType = MsgType::kHello;
  uint16_t magic = kProtocolMagic;
  uint16_t version = kProtocolVersion;
  std::string name;
  uint8_t flags = 0;  // kHelloBot, ...
  template <class Ar>
  void serialize(Ar& ar) {
    ar(magic, version);
    BoundedString(ar, name, kMaxNameBytes);
    ar(flags);
    if constexpr (Ar::is_loading::value) {
      if ((flags & ~kHelloKnownFlags) != 0) throw DecodeError{"unknown hello flags"};
    }
  }
};

struct RosterEntry {
  uint8_t id = 0;
  std::string name;
  uint16_t score = 0;
  template <class Ar>
  void serialize(Ar& ar) {
    ar(id);
    BoundedString(ar, name, kMaxNameBytes);
    ar(score);
  }
};

struct Welcome {
  static constexpr MsgType kType = MsgType::kWelcome;
  uint8_t player_id = 0;
  uint16_t tick_rate = 60;      // simulation ticks per second
  uint16_t snapshot_rate = 30;  // snapshots per second
  uint32_t server_tick = 0;
  std::string server_name;
  std::string level;  // file name of the level, e.g. "arena.gltf"
  std::vector<RosterEntry> roster;
  template <class Ar>
  void serialize(Ar& ar) {
    ar(player_id, tick_rate, snapshot_rate, server_tick);
    BoundedString(ar, server_name, kMaxServerNameBytes);
    BoundedString(ar, level, kMaxLevelNameBytes);
    BoundedVector(ar, roster, kMaxPlayers);
  }
};

// One tick of a player's intent. Axes, angles and the aim point are quantized here, on the
// client, before it predicts, so the server and the client simulate bit-identical inputs.
struct InputCmd {
  uint32_t sequence = 0;
  int8_t forward = 0;          // [-127, 127] -> [-1, 1]
  int8_t right = 0;            // [-127, 127] -> [-1, 1]
  uint16_t yaw = 0;            // [0, 65536) -> [0, 2 pi)
  int16_t aim[3] = {0, 0, 0};  // aim point, world metres in 1/256 m steps (QuantizeCoord)
  uint8_t buttons = 0;         // kButtonFire, ...
  // The server time the client was showing remote players and targets at, in 1/256 ticks; the
  // server rewinds the world to it for lag compensation.
  uint32_t view_time = 0;
  bool operator==(const InputCmd&) const = default;
};
constexpr uint8_t kButtonFire = 1;
constexpr uint32_t kViewTimeScale = 256;  // view_time units per tick
// Clients show remote players this far behind the newest snapshot, seconds: the configured delay,
// but at least two snapshot intervals, so one lost or late snapshot never leaves them without the
// next one. The server's rewind cap allows for it.
constexpr double ViewDelay(double configured_s, int snapshot_rate) {
  const double two_intervals = snapshot_rate > 0 ? 2.0 / snapshot_rate : 0.0;
  return configured_s > two_intervals ? configured_s : two_intervals;
}
// Coordinates travel in 1/kCoordScale m steps of int16, covering +-128 m around the origin; a
// level must lie within +-kCoordLimit_m so everything on it quantizes without clamping.
constexpr float kCoordScale = 256.0f;
constexpr float kCoordLimit_m = 127.0f;
glm::vec3 AimPoint(const InputCmd& cmd);

// Inputs travel bit-packed: the first in full, each next one as the fields that changed.
struct InputPacket {
  static constexpr MsgType kType = MsgType::kInput;
  uint32_t ack_tick = 0;         // newest snapshot tick received: the delta baseline
  std::vector<uint8_t> payload;  // EncodeInputs()
  template <class Ar>
  void serialize(Ar& ar) {
    ar(ack_tick);
    BoundedVector(ar, payload, kMaxInputPayloadBytes);
  }
};
// Consecutive sequences, oldest first, at most kMaxInputsPerPacket.
void EncodeInputs(std::span<const InputCmd> inputs, std::vector<uint8_t>* payload);
bool DecodeInputs(std::span<const uint8_t> payload, std::vector<InputCmd>* inputs,
                  const char** error);

constexpr uint8_t kSnapGrounded = 1;
// Flips each time a player is placed anew in its slot: a new player taking a slot that was just
// freed (ids are slots, and a slot is reused at once) spawns in it with the bit flipped. However
// close the new place is to the old player's last, a client neither blends between the two nor
// carries the old player's animation onto the new one (as Quake 3's EF_TELEPORT_BIT).
constexpr uint8_t kSnapSpawnParity = 2;
constexpr uint8_t kSnapFlags = kSnapGrounded | kSnapSpawnParity;

struct TargetSnap {
  int16_t pos[3] = {0, 0, 0};  // centre, QuantizeCoord units
  bool operator==(const TargetSnap&) const = default;
};

enum class RoundPhase : uint8_t { kPlaying = 0, kIntermission = 1 };

// The world as one client sees it, delta-compressed against `baseline_tick` (a snapshot that
// client acknowledged; 0 = no baseline, a full snapshot). See snapshot_codec.hpp.
struct Snapshot {
  static constexpr MsgType kType = MsgType::kSnapshot;
  uint32_t server_tick = 0;
  uint32_t baseline_tick = 0;
  std::vector<uint8_t> payload;
  // The players at the previous few snapshot ticks (EncodeSnapshotHistory), the same for every
  // recipient: what a lost snapshot carried, for the tick-by-tick animation.
  std::vector<uint8_t> history;
  template <class Ar>
  void serialize(Ar& ar) {
    ar(server_tick, baseline_tick);
    BoundedVector(ar, payload, kMaxPacketBytes);
    BoundedVector(ar, history, kMaxPacketBytes);
  }
};

struct PlayerJoined {
  static constexpr MsgType kType = MsgType::kPlayerJoined;
  uint8_t id = 0;
  std::string name;
  template <class Ar>
  void serialize(Ar& ar) {
    ar(id);
    BoundedString(ar, name, kMaxNameBytes);
  }
};

struct PlayerLeft {
  static constexpr MsgType kType = MsgType::kPlayerLeft;
  uint8_t id = 0;
  uint32_t reason = 0;  // DisconnectReason
  template <class Ar>
  void serialize(Ar& ar) {
    ar(id, reason);
  }
};

enum class HitKind : uint8_t { kNothing = 0, kLevel = 1, kTarget = 2, kPlayer = 3 };

// A resolved shot, so every client draws every laser.
struct ShotEvent {
  static constexpr MsgType kType = MsgType::kShot;
  uint8_t shooter = 0;
  uint32_t server_tick = 0;
  uint32_t input_sequence = 0;  // the shooter's input that fired
  glm::vec3 origin{0.0f};       // muzzle, world metres
  glm::vec3 end{0.0f};          // hit point or end of range
  HitKind hit = HitKind::kNothing;
  uint8_t hit_index = 0;  // target index or player id
  template <class Ar>
  void serialize(Ar& ar) {
    ar(shooter, server_tick, input_sequence, origin.x, origin.y, origin.z, end.x, end.y, end.z);
    BoundedEnum(ar, hit, HitKind::kPlayer);
    ar(hit_index);
  }
};

struct ScoreEvent {
  static constexpr MsgType kType = MsgType::kScore;
  uint8_t player = 0;
  uint8_t target = 0;
  uint16_t score = 0;        // the player's match total after this point
  uint16_t round_score = 0;  // the player's points this round
  template <class Ar>
  void serialize(Ar& ar) {
    ar(player, target, score, round_score);
  }
};

struct RoundEvent {
  static constexpr MsgType kType = MsgType::kRound;
  uint16_t round = 0;
  RoundPhase phase = RoundPhase::kPlaying;  // kIntermission: round ended; kPlaying: new round
  uint16_t phase_ms = 0;                    // length of the phase that starts, milliseconds
  std::vector<RosterEntry> scores;          // round scores when a round ends
  template <class Ar>
  void serialize(Ar& ar) {
    ar(round);
    BoundedEnum(ar, phase, RoundPhase::kIntermission);
    ar(phase_ms);
    BoundedVector(ar, scores, kMaxPlayers);
  }
};

struct PingEntry {
  uint8_t id = 0;
  uint16_t rtt_ms = 0;  // the server's estimate of the player's round trip, milliseconds
  template <class Ar>
  void serialize(Ar& ar) {
    ar(id, rtt_ms);
  }
};

// Every playing player's round trip as the server measures it, every couple of seconds; each
// table replaces the last.
struct PingTable {
  static constexpr MsgType kType = MsgType::kPings;
  std::vector<PingEntry> players;
  template <class Ar>
  void serialize(Ar& ar) {
    BoundedVector(ar, players, kMaxPlayers);
  }
};

using Message = std::variant<Hello, Welcome, InputPacket, Snapshot, PlayerJoined, PlayerLeft,
                             ShotEvent, ScoreEvent, RoundEvent, PingTable>;

// Encodes one message: a type byte followed by its Cereal binary archive.
template <class M>
std::vector<uint8_t> Encode(const M& message);
// The same into `bytes` (cleared first), so a sender can reuse one buffer.
template <class M>
void EncodeInto(const M& message, std::vector<uint8_t>* bytes);

// Decodes one whole packet. Returns false (and leaves `error` saying why) on an unknown type,
// a length over its limit, truncated data, trailing bytes or a packet over kMaxPacketBytes.
bool Decode(std::span<const uint8_t> bytes, Message* out, const char** error);

// Quantization used by inputs and snapshots. Coordinates are world metres in 1/256 m steps,
// covering +-128 m; levels must fit (LoadLevel's bounds are checked by the server).
int16_t QuantizeCoord(float metres);
float DequantizeCoord(int16_t q);
uint16_t QuantizeYaw(float radians);
float DequantizeYaw(uint16_t q);
int8_t QuantizeAxis(float axis);
float DequantizeAxis(int8_t q);

}  // namespace howl

#include "common/net/protocol_impl.hpp"
