#include "common/net/transport.hpp"

#include <charconv>
#include <mutex>

namespace howl {
namespace {
// Room for a few full snapshots in flight per peer, far below ENet's 32 MB default.
constexpr size_t kMaxWaitingData = 256 * 1024;

void ApplyLimits(ENetHost* host) {
  host->maximumPacketSize = kMaxPacketBytes;
  host->maximumWaitingData = kMaxWaitingData;
}
}  // namespace

bool InitNetwork() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] {
    ok = enet_initialize() == 0;
    if (ok) std::atexit(enet_deinitialize);
  });
  return ok;
}

ENetHost* CreateServerHost(const std::string& bind_host, uint16_t port, size_t max_peers,
                           std::string* error) {
  if (!InitNetwork()) {
    *error = "cannot initialise ENet";
    return nullptr;
  }
  ENetAddress address{};
  address.host = ENET_HOST_ANY;
  address.port = port;
  if (!bind_host.empty() && enet_address_set_host(&address, bind_host.c_str()) != 0) {
    *error = "cannot resolve bind address " + bind_host;
    return nullptr;
  }
  ENetHost* host = enet_host_create(&address, max_peers, kChannelCount, 0, 0);
  if (host == nullptr) {
    *error = "cannot bind UDP port " + std::to_string(port) + " (in use?)";
    return nullptr;
  }
  ApplyLimits(host);
  return host;
}

ENetHost* CreateClientHost(std::string* error) {
  if (!InitNetwork()) {
    *error = "cannot initialise ENet";
    return nullptr;
  }
  ENetHost* host = enet_host_create(nullptr, 1, kChannelCount, 0, 0);
  if (host == nullptr) {
    *error = "cannot create a UDP socket";
    return nullptr;
  }
  ApplyLimits(host);
  return host;
}

bool ParseAddress(const std::string& text, ENetAddress* out, std::string* error) {
  std::string host = text;
  uint16_t port = kDefaultPort;
  const size_t colon = text.rfind(':');
  if (colon != std::string::npos) {
    host = text.substr(0, colon);
    const std::string port_text = text.substr(colon + 1);
    unsigned value = 0;
    const auto [ptr, ec] =
        std::from_chars(port_text.data(), port_text.data() + port_text.size(), value);
    if (ec != std::errc() || ptr != port_text.data() + port_text.size() || value == 0 ||
        value > 65535) {
      *error = "invalid port in address '" + text + "'";
      return false;
    }
    port = static_cast<uint16_t>(value);
  }
  if (host.empty()) {
    *error = "missing host in address '" + text + "'";
    return false;
  }
  if (!InitNetwork()) {
    *error = "cannot initialise ENet";
    return false;
  }
  if (enet_address_set_host(out, host.c_str()) != 0) {
    *error = "cannot resolve host '" + host + "'";
    return false;
  }
  out->port = port;
  return true;
}

std::string AddressToString(const ENetAddress& address) {
  char ip[64] = {};
  enet_address_get_host_ip(&address, ip, sizeof(ip));
  return std::string(ip) + ":" + std::to_string(address.port);
}

bool SendBytes(ENetPeer* peer, int channel, const std::vector<uint8_t>& bytes) {
  // Flags 0 is ENet's unreliable, sequenced delivery: stale snapshots and inputs are dropped.
  const enet_uint32 flags = channel == kChannelReliable ? ENET_PACKET_FLAG_RELIABLE : 0;
  ENetPacket* packet = enet_packet_create(bytes.data(), bytes.size(), flags);
  if (packet == nullptr) return false;
  if (enet_peer_send(peer, static_cast<enet_uint8>(channel), packet) != 0) {
    enet_packet_destroy(packet);
    return false;
  }
  return true;
}

}  // namespace howl
