// Connections and the player lifecycle: admission (version, capacity, per-address limit), the
// Hello that joins a player, leaves and drops, the hello and idle timeouts, and what queries
// report about who is playing.
#include <algorithm>

#include "server/server.hpp"

namespace howl {
namespace {

std::string SanitizeName(const std::string& raw, uint8_t id) {
  std::string name;
  for (char c : raw) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    if (ok && name.size() < kMaxNameBytes) name.push_back(c);
  }
  if (name.empty()) name = "player-" + std::to_string(id);
  return name;
}

}  // namespace

void Server::Refuse(PeerId peer, DisconnectReason reason, const std::string& detail) {
  ++stats_.refused;
  Log("refuse addr=" + transport_->PeerAddress(peer) + " reason=\"" + ReasonText(reason) + "\"" +
      (detail.empty() ? "" : " detail=\"" + detail + "\""));
  // Refusals free the slot at once; the reason still reaches the client.
  transport_->DisconnectNow(peer, static_cast<uint32_t>(reason));
}

void Server::HandleConnect(PeerId peer, uint32_t data) {
  if (data != ConnectData()) {
    // The connect data is the protocol magic (high half) and version (low half).
    const bool howl_client = (data >> 16) == kProtocolMagic;
    Refuse(peer, DisconnectReason::kVersionMismatch,
           (howl_client ? "client version " + std::to_string(data & 0xFFFFu)
                        : "not a howl client (connect data " + std::to_string(data) + ")") +
               ", server version " + std::to_string(kProtocolVersion));
    return;
  }
  const size_t admitted = static_cast<size_t>(std::count_if(
      clients_.begin(), clients_.end(), [](const Client& c) { return c.Admitted(); }));
  if (admitted >= config_.max_players || peer >= clients_.size()) {
    Refuse(peer, DisconnectReason::kServerFull);
    return;
  }
  if (config_.max_per_address > 0) {
    const uint64_t host = transport_->PeerHost(peer);
    const size_t same =
        static_cast<size_t>(std::count_if(clients_.begin(), clients_.end(), [&](const Client& c) {
          return c.Admitted() && transport_->PeerHost(c.peer) == host;
        }));
    if (same >= config_.max_per_address) {
      Refuse(peer, DisconnectReason::kTooManyConnections);
      return;
    }
  }
  Client& client = clients_[peer];
  const bool spawn_parity = client.spawn_parity;  // the slot's, across its players
  client = Client{};
  client.spawn_parity = spawn_parity;
  client.state = SlotState::kGreeting;
  client.peer = peer;
  client.id = static_cast<uint8_t>(peer);
  client.connected_at_s = Now();
  client.last_packet_s = tick_now_s_;
  client.address = transport_->PeerAddress(peer);
}

void Server::HandleDisconnect(PeerId peer, uint32_t reason) {
  if (peer >= clients_.size() || clients_[peer].state == SlotState::kFree) return;
  Client& client = clients_[peer];
  // The transport reports 0 when it lost the peer rather than being told why it left.
  if (client.Playing()) {
    Leave(client, reason == 0 ? DisconnectReason::kTimedOut : DisconnectReason::kClientQuit);
  }
  client = Client{};
}

void Server::Leave(Client& client, DisconnectReason reason) {
  const PlayerScore score = match_->ScoreOf(client.id);
  Log("leave id=" + std::to_string(client.id) + " name=" + client.name +
      " score=" + std::to_string(score.total) + " reason=\"" + ReasonText(reason) + "\"");
  match_->RemovePlayer(client.id);
  client.state = SlotState::kLeaving;
  PlayerLeft left;
  left.id = client.id;
  left.reason = static_cast<uint32_t>(reason);
  Broadcast(Encode(left), kChannelReliable);
}

void Server::Drop(Client& client, DisconnectReason reason, const std::string& why) {
  Log("drop id=" + std::to_string(client.id) + " addr=" + client.address + " reason=\"" +
      ReasonText(reason) + "\" detail=\"" + why + "\"");
  if (client.Playing()) Leave(client, reason);
  if (reason == DisconnectReason::kTimedOut) {
    // A silent peer is most likely gone: nothing would acknowledge a graceful disconnect, so
    // the transport's slot is freed at once (the reason is still sent, once).
    transport_->DisconnectNow(client.peer, static_cast<uint32_t>(reason));
    client = Client{};
    return;
  }
  transport_->Disconnect(client.peer, static_cast<uint32_t>(reason));
  // The transport slot stays reserved until it reports the disconnect; nothing more is read,
  // and the player's place is free for someone else already.
  client.state = SlotState::kLeaving;
  client.name.clear();
  client.queue.clear();
}

void Server::HandleReceive(PeerId peer, std::span<const uint8_t> bytes) {
  if (peer >= clients_.size()) return;
  Client& client = clients_[peer];
  if (!client.Admitted()) return;
  client.last_packet_s = tick_now_s_;
  Message message;
  const char* error = nullptr;
  if (!Decode(bytes, &message, &error)) {
    ++stats_.malformed_packets;
    Drop(client, DisconnectReason::kMalformedPacket, error);
    return;
  }
  if (client.state == SlotState::kGreeting) {
    if (const auto* hello = std::get_if<Hello>(&message)) {
      HandleHello(client, *hello);
    } else {
      ++stats_.malformed_packets;
      Drop(client, DisconnectReason::kMalformedPacket, "message before hello");
    }
    return;
  }
  if (const auto* input = std::get_if<InputPacket>(&message)) {
    HandleInput(client, *input);
  } else {
    ++stats_.malformed_packets;
    Drop(client, DisconnectReason::kMalformedPacket, "unexpected message type");
  }
}

void Server::HandleHello(Client& client, const Hello& hello) {
  if (hello.magic != kProtocolMagic || hello.version != kProtocolVersion) {
    ++stats_.refused;
    Drop(client, DisconnectReason::kVersionMismatch,
         "hello version " + std::to_string(hello.version) + ", server version " +
             std::to_string(kProtocolVersion));
    return;
  }
  std::string name = SanitizeName(hello.name, client.id);
  for (const Client& other : clients_) {
    if (other.Playing() && other.name == name) {
      name = name.substr(0, kMaxNameBytes - 3) + "-" + std::to_string(client.id);
      break;
    }
  }
  client.name = name;
  client.bot = (hello.flags & kHelloBot) != 0;
  client.state = SlotState::kPlaying;
  const SpawnPoint& spawn = level_.spawns[client.id % level_.spawns.size()];
  client.move = MoveState{};
  client.move.position = spawn.position;
  client.spawn_parity = !client.spawn_parity;
  client.yaw = spawn.yaw;
  client.aim_point = ComputeGunPose(spawn.position, spawn.yaw, spawn.position).pivot +
                     YawForward(spawn.yaw) * 10.0f;
  match_->AddPlayer(client.id);

  SendTo(client, MakeWelcome(client.id));

  PlayerJoined joined;
  joined.id = client.id;
  joined.name = client.name;
  const std::vector<uint8_t> bytes = Encode(joined);
  for (const Client& other : clients_) {
    if (other.Playing() && other.id != client.id) {
      transport_->Send(other.peer, kChannelReliable, bytes);
    }
  }
  Record(bytes, kChannelReliable);
  Log("join id=" + std::to_string(client.id) + " name=" + client.name + " addr=" + client.address +
      (client.bot ? " bot" : ""));
}

ServerInfo Server::QueryInfo() const {
  ServerInfo info;
  info.name = config_.name;
  info.map = LevelFileName();
  const size_t dot = info.map.find_last_of('.');
  if (dot != std::string::npos && dot > 0) info.map.resize(dot);
  info.version = std::to_string(kProtocolVersion);
  info.max_players = static_cast<uint8_t>(std::min<size_t>(config_.max_players, 255));
  info.game_port = Port();
  for (const Client& c : clients_) {
    if (!c.Playing()) continue;
    ServerInfo::Player p;
    p.index = c.id;
    p.name = c.name;
    p.score = match_ != nullptr ? match_->ScoreOf(c.id).total : 0;
    p.duration_s = static_cast<float>(std::max(0.0, Now() - c.connected_at_s));
    p.bot = c.bot;
    info.player_list.push_back(std::move(p));
    if (c.bot) ++info.bots;
  }
  info.players = static_cast<uint8_t>(info.player_list.size());
  auto rule = [&](const char* name, const std::string& value) {
    info.rules.emplace_back(name, value);
  };
  rule("protocol_version", std::to_string(kProtocolVersion));
  rule("tick_rate", std::to_string(config_.tick_rate));
  rule("snapshot_rate", std::to_string(config_.snapshot_rate));
  rule("max_per_address", std::to_string(config_.max_per_address));
  rule("lag_compensation", config_.lag_compensation ? "1" : "0");
  // Whole milliseconds: rules are text, and this keeps them free of locale and float noise.
  rule("intermission_ms", std::to_string(static_cast<int64_t>(config_.intermission_s * 1000.0)));
  if (match_ != nullptr) {
    rule("round", std::to_string(match_->Round()));
    rule("intermission", match_->Phase() == RoundPhase::kIntermission ? "1" : "0");
    rule("targets", std::to_string(match_->TargetCount()));
    rule("targets_left", std::to_string(match_->TargetsLeft()));
  }
  return info;
}

void Server::ExpireSilentClients(double now_s) {
  for (Client& client : clients_) {
    // Playing clients only: a greeting one has the hello timeout. A peer is heard through its
    // messages (inputs, at 10 Hz or more) or through the transport's keep-alives (ENet's ping
    // acknowledgements, about twice a second), so an idle but connected player is left to the
    // idle timeout, and a lossy link that delays one kind still delivers the other.
    const double since_packet_ms = (now_s - client.last_packet_s) * 1000.0;
    const double silent_ms =
        client.Playing()
            ? std::min(since_packet_ms,
                       static_cast<double>(transport_->PeerSilentMs(client.peer, now_s)))
            : 0.0;
    if (silent_ms > config_.silence_timeout_s * 1000.0) {
      Drop(client, DisconnectReason::kTimedOut,
           "nothing heard for " + std::to_string(static_cast<int>(silent_ms)) + " ms");
    } else if (client.state == SlotState::kGreeting &&
               Now() - client.connected_at_s > config_.hello_timeout_s) {
      Drop(client, DisconnectReason::kHelloTimeout, "no hello");
    } else if (client.Playing()) {
      const double since_input =
          Now() - (client.has_first_input ? client.last_input_s : client.connected_at_s);
      if (since_input > config_.idle_timeout_s) {
        Drop(client, DisconnectReason::kIdleTimeout, "no input");
      }
    }
  }
}

}  // namespace howl
