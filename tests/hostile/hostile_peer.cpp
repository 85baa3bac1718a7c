#include "tests/hostile/hostile_peer.hpp"
#include <cstdio>

#include <algorithm>
#include <cmath>
#include <span>
#include <variant>

#include "common/net/enet_transport.hpp"

namespace howl::hostile {
namespace {

bool Finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

HostilePeer::~HostilePeer() {
  if (host_ != nullptr) enet_host_destroy(host_);
}

bool HostilePeer::Connect(const std::string& source_ip, const ENetAddress& server,
                          uint32_t connect_data, double now_s, double give_up_s,
                          std::string* error) {
  if (!InitNetwork()) {
    *error = "cannot initialise ENet";
    return false;
  }
  ENetAddress local{};
  local.port = 0;
  if (enet_address_set_host_ip(&local, source_ip.c_str()) != 0) {
    *error = "bad source address " + source_ip;
    return false;
  }
  host_ = enet_host_create(&local, 1, kChannelCount, 0, 0);
  if (host_ == nullptr) {
    *error = "cannot bind a UDP socket on " + source_ip;
    return false;
  }
  // An honest client refuses to send packets over the protocol limit; this one must not.
  host_->maximumPacketSize = 1024 * 1024;
  peer_ = enet_host_connect(host_, &server, kChannelCount, connect_data);
  if (peer_ == nullptr) {
    *error = "enet_host_connect failed";
    return false;
  }
  const auto give_up_ms = static_cast<enet_uint32>(give_up_s * 1000.0);
  enet_peer_timeout(peer_, 0, give_up_ms, give_up_ms);
  (void)now_s;
  return true;
}

void HostilePeer::Poll(double now_s) {
  if (host_ == nullptr) return;
  ENetEvent event;
  while (enet_host_service(host_, &event, 0) > 0) {
    switch (event.type) {
      case ENET_EVENT_TYPE_CONNECT:
        connected_ = true;
        connected_at_s_ = now_s;
        break;
      case ENET_EVENT_TYPE_DISCONNECT:
        if (!disconnected_) {
          disconnected_ = true;
          disconnected_at_s_ = now_s;
          reason_ = event.data;
        }
        break;
      case ENET_EVENT_TYPE_RECEIVE: {
        Message message;
        const char* error = nullptr;
        if (Decode(std::span<const uint8_t>(event.packet->data, event.packet->dataLength), &message,
                   &error)) {
          HandleMessage(message, now_s);
        } else {
          ++undecodable_;
          std::fprintf(stderr, "howl-hostile: message does not decode: %s\n", error);
        }
        enet_packet_destroy(event.packet);
        break;
      }
      case ENET_EVENT_TYPE_NONE:
        break;
    }
  }
}

void HostilePeer::HandleMessage(const Message& message, double now_s) {
  if (const auto* welcome = std::get_if<Welcome>(&message)) {
    if (!welcomed_) {
      welcomed_ = true;
      welcomed_at_s_ = now_s;
      welcome_ = *welcome;
    }
  } else if (const auto* snap = std::get_if<Snapshot>(&message)) {
    HandleSnapshot(*snap, now_s);
  } else if (const auto* shot = std::get_if<ShotEvent>(&message)) {
    if (!Finite(shot->origin) || !Finite(shot->end)) ++non_finite_shots_;
    if (welcomed_ && shot->shooter == welcome_.player_id)
      own_shot_ticks_.push_back(shot->server_tick);
  }
}

void HostilePeer::HandleSnapshot(const Snapshot& snap, double now_s) {
  if (!welcomed_) return;
  if (!frames_.empty() && snap.server_tick <= frames_.back().tick) return;
  const SnapshotFrame* baseline = nullptr;
  if (snap.baseline_tick != 0) {
    for (const SnapshotFrame& f : frames_) {
      if (f.tick == snap.baseline_tick) baseline = &f;
    }
    if (baseline == nullptr) {
      ++snapshots_without_baseline_;
      return;
    }
  }
  SnapshotFrame frame;
  const char* error = nullptr;
  if (!DecodeSnapshotFrame(snap.payload, snap.server_tick, baseline, welcome_.player_id,
                           std::max<int>(welcome_.tick_rate, 1), &frame, &error)) {
    ++undecodable_;
    std::fprintf(stderr, "howl-hostile: snapshot %u (baseline %u) does not decode: %s\n",
                 snap.server_tick, snap.baseline_tick, error);
    return;
  }
  OwnSample s;
  s.server_tick = frame.tick;
  s.last_input = frame.last_input;
  s.received_s = now_s;
  s.plausible = false;
  for (const EntityState& e : frame.entities) {
    if (e.id != welcome_.player_id) continue;
    s.position =
        glm::vec3(DequantizeCoord(e.pos[0]), DequantizeCoord(e.pos[1]), DequantizeCoord(e.pos[2]));
    s.plausible = true;
    for (int i = 0; i < 3; ++i) {
      if (e.pos[i] <= -32767 || e.pos[i] >= 32767) s.plausible = false;
    }
  }
  if (!s.plausible) ++implausible_snapshots_;
  samples_.push_back(s);
  frames_.push_back(std::move(frame));
  while (frames_.size() > 64)
    frames_.pop_front();
}

bool HostilePeer::SendRaw(int channel, const std::vector<uint8_t>& bytes) {
  if (peer_ == nullptr || !Connected()) return false;
  const enet_uint32 flags = channel == kChannelReliable ? ENET_PACKET_FLAG_RELIABLE : 0;
  ENetPacket* packet = enet_packet_create(bytes.data(), bytes.size(), flags);
  if (packet == nullptr) return false;
  if (enet_peer_send(peer_, static_cast<enet_uint8>(channel), packet) != 0) {
    enet_packet_destroy(packet);
    return false;
  }
  return true;
}

bool HostilePeer::SendHello(const std::string& name) {
  Hello hello;
  hello.name = name;
  return SendMessage(hello);
}

void HostilePeer::Flush() {
  if (host_ != nullptr) enet_host_flush(host_);
}

void HostilePeer::Disconnect() {
  if (peer_ == nullptr || !Connected()) return;
  enet_peer_disconnect(peer_, static_cast<uint32_t>(DisconnectReason::kClientQuit));
  enet_host_flush(host_);
}

}  // namespace howl::hostile
