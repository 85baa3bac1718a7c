// One misbehaving ENet client: its own host, bound to a chosen source address so the server sees
// attackers apart from the honest bots (every 127.x.y.z address reaches loopback on Linux), and
// with no packet-size limit of its own so it can send what an honest client never would.
// It records what the server did to it: the handshake, the welcome, the disconnect and its
// reason, its own movement from snapshots and the shots it was credited with.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <enet/enet.h>
#include <glm/vec3.hpp>

#include "common/net/protocol.hpp"
#include "common/net/snapshot_codec.hpp"

namespace howl::hostile {

// What a snapshot said about the recipient, enough to check speed and value handling.
struct OwnSample {
  uint32_t server_tick = 0;
  uint32_t last_input = 0;
  glm::vec3 position{0.0f};  // feet, world metres (dequantized)
  // The recipient is in the snapshot and inside the quantized range rather than pinned to its
  // edge (where a NaN or runaway value would end up after clamping).
  bool plausible = true;
  double received_s = 0.0;  // local clock, seconds
};

class HostilePeer {
 public:
  HostilePeer() = default;
  ~HostilePeer();
  HostilePeer(const HostilePeer&) = delete;
  HostilePeer& operator=(const HostilePeer&) = delete;

  // Creates the host on `source_ip` (ephemeral port) and starts connecting with `connect_data`.
  // `give_up_s` is how long ENet keeps retrying an unanswered connect.
  bool Connect(const std::string& source_ip, const ENetAddress& server, uint32_t connect_data,
               double now_s, double give_up_s, std::string* error);

  // Handles network events: decodes every message, answers nothing on its own.
  void Poll(double now_s);

  // Sends `bytes` as one ENet packet; reliable on kChannelReliable, unreliable otherwise.
  bool SendRaw(int channel, const std::vector<uint8_t>& bytes);
  template <class M>
  bool SendMessage(const M& message) {
    const int channel = (M::kType == MsgType::kInput) ? kChannelUnreliable : kChannelReliable;
    return SendRaw(channel, Encode(message));
  }
  bool SendHello(const std::string& name);
  void Flush();
  // Starts leaving politely; keep polling for a moment so the server hears it.
  void Disconnect();

  bool Connected() const { return connected_ && !disconnected_; }  // ENet handshake done
  bool Joined() const { return welcomed_ && !disconnected_; }
  bool EverConnected() const { return connected_; }
  bool Welcomed() const { return welcomed_; }
  bool Disconnected() const { return disconnected_; }
  // The server's reason (DisconnectReason) as carried in ENet's disconnect data; 0 for none.
  uint32_t Reason() const { return reason_; }
  double ConnectedAt() const { return connected_at_s_; }
  double WelcomedAt() const { return welcomed_at_s_; }
  double DisconnectedAt() const { return disconnected_at_s_; }
  uint8_t PlayerId() const { return welcome_.player_id; }
  const Welcome& GetWelcome() const { return welcome_; }

  const std::vector<OwnSample>& Samples() const { return samples_; }
  // Server ticks of the ShotEvents credited to this peer.
  const std::vector<uint32_t>& OwnShotTicks() const { return own_shot_ticks_; }
  uint64_t NonFiniteShots() const { return non_finite_shots_; }
  uint64_t ImplausibleSnapshots() const { return implausible_snapshots_; }
  // Snapshots that named a baseline this peer no longer had (skipped, as the client does).
  uint64_t SnapshotsWithoutBaseline() const { return snapshots_without_baseline_; }
  uint64_t Undecodable() const { return undecodable_; }  // server messages we could not decode
  // Newest snapshot tick decoded: what inputs acknowledge as the delta baseline.
  uint32_t LatestServerTick() const { return frames_.empty() ? 0 : frames_.back().tick; }

 private:
  void HandleMessage(const Message& message, double now_s);
  void HandleSnapshot(const Snapshot& snap, double now_s);

  ENetHost* host_ = nullptr;
  ENetPeer* peer_ = nullptr;
  bool connected_ = false;
  bool welcomed_ = false;
  bool disconnected_ = false;
  uint32_t reason_ = 0;
  double connected_at_s_ = -1.0;
  double welcomed_at_s_ = -1.0;
  double disconnected_at_s_ = -1.0;
  Welcome welcome_;
  std::vector<OwnSample> samples_;
  std::vector<uint32_t> own_shot_ticks_;
  uint64_t non_finite_shots_ = 0;
  uint64_t implausible_snapshots_ = 0;
  uint64_t snapshots_without_baseline_ = 0;
  uint64_t undecodable_ = 0;
  std::deque<SnapshotFrame> frames_;  // recent decoded snapshots, possible baselines
};

}  // namespace howl::hostile
