#include "common/net/enet_transport.hpp"

#include "common/net/datagram_batch.hpp"
#include "common/net/enet_memory.hpp"

#include <charconv>
#include <chrono>
#include <mutex>
#include <unordered_map>

namespace howl {
namespace {
// Room for a few full snapshots in flight per peer, far below ENet's 32 MB default.
constexpr size_t kMaxWaitingData = 256 * 1024;
// Peers ENet is still handshaking with (perhaps forged connects) are reset after these times, so
// half-open connections cannot hold every slot: the short one only while slots are scarce, since
// an honest handshake over a very lossy link can take several retransmissions.
constexpr double kHalfOpenTimeout_s = 20.0;
constexpr double kHalfOpenTimeoutScarce_s = 1.0;

void ApplyLimits(ENetHost* host) {
  host->maximumPacketSize = kMaxPacketBytes;
  host->maximumWaitingData = kMaxWaitingData;
}

void SendOn(ENetPeer* peer, int channel, std::span<const uint8_t> bytes) {
  // Flags 0 is ENet's unreliable, sequenced delivery: stale snapshots and inputs are dropped.
  const enet_uint32 flags = channel == kChannelReliable ? ENET_PACKET_FLAG_RELIABLE : 0;
  ENetPacket* packet = enet_packet_create(bytes.data(), bytes.size(), flags);
  if (packet == nullptr) return;
  if (enet_peer_send(peer, static_cast<enet_uint8>(channel), packet) != 0) {
    enet_packet_destroy(packet);
  }
}

// Events waiting to be taken, in arrival order. Taking one swaps it with the caller's, so the
// byte buffers circulate between the two and a steady stream of packets allocates nothing.
class EventQueue {
 public:
  bool empty() const { return next_ == size_; }
  NetEvent& Append() {
    if (size_ == events_.size()) events_.emplace_back();
    return events_[size_++];
  }
  bool Take(NetEvent* out) {
    if (empty()) return false;
    std::swap(*out, events_[next_++]);
    if (empty()) next_ = size_ = 0;
    return true;
  }

 private:
  std::vector<NetEvent> events_;
  size_t next_ = 0, size_ = 0;
};

// Converts one ENet event into a NetEvent (and frees its packet).
void Convert(ENetHost* host, const ENetEvent& e, NetEvent* event) {
  NetEvent& out = *event;
  out.kind = NetEvent::Kind::kNone;
  out.channel = 0;
  out.bytes.clear();
  out.peer = static_cast<PeerId>(e.peer - host->peers);
  out.data = e.data;
  switch (e.type) {
    case ENET_EVENT_TYPE_CONNECT:
      out.kind = NetEvent::Kind::kConnect;
      break;
    case ENET_EVENT_TYPE_DISCONNECT:
      out.kind = NetEvent::Kind::kDisconnect;
      break;
    case ENET_EVENT_TYPE_RECEIVE:
      out.kind = NetEvent::Kind::kReceive;
      out.channel = e.channelID;
      out.bytes.assign(e.packet->data, e.packet->data + e.packet->dataLength);
      enet_packet_destroy(e.packet);
      break;
    case ENET_EVENT_TYPE_NONE:
      break;
  }
}

// Waits for and collects ENet's events; shared by both ends.
void Pump(ENetHost* host, uint32_t timeout_ms, EventQueue* out) {
  ENetEvent event;
  int result = enet_host_service(host, &event, timeout_ms);
  while (result > 0) {
    Convert(host, event, &out->Append());
    result = enet_host_check_events(host, &event);
  }
}

// ENet's intercept hook gets only the host, which has no field for user data: the handlers are
// looked up by host.
std::mutex g_handlers_mutex;
std::unordered_map<const ENetHost*, const DatagramHandler*> g_handlers;

int ENET_CALLBACK Intercept(ENetHost* host, ENetEvent*) {
  // Only connectionless datagrams (four 0xFF bytes first, as Source queries begin) are offered
  // to the handler: ENet's own traffic passes without the lookup below.
  const uint8_t* d = host->receivedData;
  if (host->receivedDataLength < 4 || d[0] != 0xFF || d[1] != 0xFF || d[2] != 0xFF ||
      d[3] != 0xFF) {
    return 0;
  }
  const DatagramHandler* handler = nullptr;
  {
    std::lock_guard<std::mutex> lock(g_handlers_mutex);
    const auto it = g_handlers.find(host);
    if (it != g_handlers.end()) handler = it->second;
  }
  if (handler == nullptr) return 0;
  std::vector<uint8_t> reply;
  const std::span<const uint8_t> datagram(host->receivedData, host->receivedDataLength);
  if (!(*handler)(datagram, host->receivedAddress.host, host->receivedAddress.port, &reply)) {
    return 0;
  }
  if (!reply.empty()) {
    ENetBuffer buffer;
    buffer.data = reply.data();
    buffer.dataLength = reply.size();
    // Unreliable and unacknowledged, as a query reply is; a full send buffer drops it.
    enet_socket_send(host->socket, &host->receivedAddress, &buffer, 1);
  }
  return 1;
}

TransportStats HostStats(const ENetHost* host) {
  TransportStats s;
  s.bytes_in = host->totalReceivedData;
  s.bytes_out = host->totalSentData;
  return s;
}

class EnetServer final : public ServerTransport {
 public:
  EnetServer(ENetHost* host, const EnetServerOptions& options)
      : host_(host), options_(options), half_open_since_(host->peerCount, -1.0) {
    if (options_.datagram_handler) {
      std::lock_guard<std::mutex> lock(g_handlers_mutex);
      g_handlers[host_] = &options_.datagram_handler;
      host_->intercept = Intercept;
    }
  }
  ~EnetServer() override {
    {
      std::lock_guard<std::mutex> lock(g_handlers_mutex);
      g_handlers.erase(host_);
    }
    enet_host_destroy(host_);
  }

  bool Receive(double now_s, NetEvent* event) override {
    // One poll per tick (per `now_s`), unless the last one read as many datagrams as ENet reads
    // in one service call, so more may be waiting: a poll that finds nothing still costs a
    // system call and ENet's walk over every peer.
    const bool more_waiting =
        batch_.Stats().datagrams_received - received_before_pump_ >= kEnetDatagramsPerService;
    if (events_.empty() && (now_s != last_pump_s_ || more_waiting)) {
      last_pump_s_ = now_s;
      ExpireHalfOpen(now_s);
      received_before_pump_ = batch_.Stats().datagrams_received;
      // What arrived is read in batches, and ENet's acknowledgements leave in one.
      ScopedDatagramBatch batch(batch_, host_->socket);
      Pump(host_, 0, &events_);
    }
    while (events_.Take(event)) {
      if (event->kind == NetEvent::Kind::kConnect) {
        enet_peer_timeout(&host_->peers[event->peer], 0,
                          static_cast<enet_uint32>(options_.peer_timeout_s * 1000.0),
                          static_cast<enet_uint32>(options_.peer_timeout_s * 2000.0));
      }
      return true;
    }
    return false;
  }
  void Send(PeerId peer, int channel, std::span<const uint8_t> bytes) override {
    SendOn(&host_->peers[peer], channel, bytes);
  }
  void Disconnect(PeerId peer, uint32_t reason) override {
    enet_peer_disconnect(&host_->peers[peer], reason);
  }
  void DisconnectNow(PeerId peer, uint32_t reason) override {
    enet_peer_disconnect_now(&host_->peers[peer], reason);
  }
  void Flush(double) override {
    // Every peer's datagrams of this flush in one system call.
    ScopedDatagramBatch batch(batch_, host_->socket);
    enet_host_flush(host_);
  }
  void Close(uint32_t timeout_ms) override {
    size_t pending = 0;
    for (size_t i = 0; i < host_->peerCount; ++i) {
      const ENetPeerState s = host_->peers[i].state;
      if (s == ENET_PEER_STATE_DISCONNECTING || s == ENET_PEER_STATE_DISCONNECT_LATER) ++pending;
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    ENetEvent event;
    while (pending > 0 && std::chrono::steady_clock::now() < deadline) {
      if (enet_host_service(host_, &event, 10) > 0) {
        if (event.type == ENET_EVENT_TYPE_DISCONNECT) --pending;
        if (event.type == ENET_EVENT_TYPE_RECEIVE) enet_packet_destroy(event.packet);
      }
    }
    enet_host_flush(host_);
  }
  size_t PeerCapacity() const override { return host_->peerCount; }
  std::string PeerAddress(PeerId peer) const override {
    return AddressToString(host_->peers[peer].address);
  }
  uint64_t PeerHost(PeerId peer) const override { return host_->peers[peer].address.host; }
  uint32_t PeerRttMs(PeerId peer) const override { return host_->peers[peer].roundTripTime; }
  // ENet stamps lastReceiveTime when an acknowledgement arrives (its pings draw one when the
  // peer has been quiet), on its own millisecond clock; `now_s` is not on it.
  uint32_t PeerSilentMs(PeerId peer, double) const override {
    const ENetPeer& p = host_->peers[peer];
    if (p.state != ENET_PEER_STATE_CONNECTED) return 0;
    const enet_uint32 now = enet_time_get();
    return now >= p.lastReceiveTime ? now - p.lastReceiveTime : 0;
  }
  uint16_t Port() const override { return host_->address.port; }
  TransportStats Stats() const override {
    TransportStats s = HostStats(host_);
    s.half_open_reset = half_open_reset_;
    const DatagramBatchStats& b = batch_.Stats();
    s.datagrams_out = b.datagrams_sent;
    s.send_calls = b.send_calls;
    s.datagrams_in = b.datagrams_received;
    s.receive_calls = b.receive_calls;
    return s;
  }

 private:
  void ExpireHalfOpen(double now_s) {
    size_t free_slots = 0;
    for (size_t i = 0; i < host_->peerCount; ++i) {
      if (host_->peers[i].state == ENET_PEER_STATE_DISCONNECTED) ++free_slots;
    }
    const double limit =
        free_slots < options_.scarce_free_slots ? kHalfOpenTimeoutScarce_s : kHalfOpenTimeout_s;
    for (size_t i = 0; i < host_->peerCount; ++i) {
      ENetPeer* peer = &host_->peers[i];
      const bool handshaking = peer->state == ENET_PEER_STATE_ACKNOWLEDGING_CONNECT ||
                               peer->state == ENET_PEER_STATE_CONNECTION_PENDING ||
                               peer->state == ENET_PEER_STATE_CONNECTION_SUCCEEDED;
      if (!handshaking) {
        half_open_since_[i] = -1.0;
      } else if (half_open_since_[i] < 0.0) {
        half_open_since_[i] = now_s;
      } else if (now_s - half_open_since_[i] > limit) {
        ++half_open_reset_;
        enet_peer_reset(peer);
        half_open_since_[i] = -1.0;
      }
    }
  }

  // enet_protocol_receive_incoming_commands reads at most this many datagrams per service.
  static constexpr uint64_t kEnetDatagramsPerService = 256;
  ENetHost* host_;
  EnetServerOptions options_;
  double last_pump_s_ = -1.0;
  uint64_t received_before_pump_ = 0;
  DatagramBatch batch_;
  EventQueue events_;
  std::vector<double> half_open_since_;  // per slot: when its handshake was first seen, or -1
  uint64_t half_open_reset_ = 0;
};

class EnetClient final : public ClientTransport {
 public:
  EnetClient(ENetHost* host, ENetPeer* peer) : host_(host), peer_(peer) {}
  ~EnetClient() override { enet_host_destroy(host_); }

  bool Receive(double, NetEvent* event) override {
    if (events_.empty()) Pump(host_, 0, &events_);
    if (!events_.Take(event)) return false;
    if (event->kind == NetEvent::Kind::kDisconnect) peer_ = nullptr;
    return true;
  }
  void Send(int channel, std::span<const uint8_t> bytes) override {
    if (peer_ != nullptr) SendOn(peer_, channel, bytes);
  }
  void Disconnect(uint32_t reason) override {
    if (peer_ != nullptr) enet_peer_disconnect(peer_, reason);
    enet_host_flush(host_);
  }
  void Reset() override {
    if (peer_ != nullptr) enet_peer_reset(peer_);
    peer_ = nullptr;
  }
  void Flush(double) override { enet_host_flush(host_); }
  void Close(uint32_t timeout_ms) override {
    // Lets a pending disconnect reach the server so it logs the leave at once.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    ENetEvent event;
    while (peer_ != nullptr && peer_->state != ENET_PEER_STATE_DISCONNECTED &&
           std::chrono::steady_clock::now() < deadline) {
      if (enet_host_service(host_, &event, 5) > 0) {
        if (event.type == ENET_EVENT_TYPE_DISCONNECT) break;
        if (event.type == ENET_EVENT_TYPE_RECEIVE) enet_packet_destroy(event.packet);
      }
    }
  }
  uint32_t RttMs() const override { return peer_ != nullptr ? peer_->roundTripTime : 0; }
  TransportStats Stats() const override { return HostStats(host_); }

 private:
  ENetHost* host_;
  ENetPeer* peer_;
  EventQueue events_;
};

}  // namespace

bool InitNetwork() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] {
    ENetCallbacks callbacks{};
    callbacks.malloc = EnetMalloc;
    callbacks.free = EnetFree;
    ok = enet_initialize_with_callbacks(ENET_VERSION, &callbacks) == 0;
    if (ok) std::atexit(enet_deinitialize);
  });
  return ok;
}

std::unique_ptr<ServerTransport> CreateEnetServer(const EnetServerOptions& options,
                                                  std::string* error) {
  if (!InitNetwork()) {
    *error = "cannot initialise ENet";
    return nullptr;
  }
  ENetAddress address{};
  address.host = ENET_HOST_ANY;
  address.port = options.port;
  if (!options.bind_host.empty() &&
      enet_address_set_host(&address, options.bind_host.c_str()) != 0) {
    *error = "cannot resolve bind address " + options.bind_host;
    return nullptr;
  }
  ENetHost* host = enet_host_create(&address, options.peer_slots, kChannelCount, 0, 0);
  if (host == nullptr) {
    *error = "cannot bind UDP port " + std::to_string(options.port) + " (in use?)";
    return nullptr;
  }
  // Port 0 asks the OS for one; the server logs the port it got, so read it back.
  if (options.port == 0 && enet_socket_get_address(host->socket, &host->address) != 0) {
    enet_host_destroy(host);
    *error = "cannot read the UDP port the OS picked";
    return nullptr;
  }
  ApplyLimits(host);
  // The decoder, not ENet, rejects oversized packets, so their sender is dropped with a reason;
  // packets beyond twice the limit are discarded by ENet unread.
  host->maximumPacketSize = 2 * kMaxPacketBytes;
  if (options.max_per_address > 0) host->duplicatePeers = options.max_per_address + 2;
  return std::make_unique<EnetServer>(host, options);
}

std::unique_ptr<ClientTransport> ConnectEnet(const std::string& address, uint32_t connect_data,
                                             std::string* error) {
  ENetAddress addr{};
  if (!ParseAddress(address, &addr, error)) return nullptr;
  ENetHost* host = enet_host_create(nullptr, 1, kChannelCount, 0, 0);
  if (host == nullptr) {
    *error = "cannot create a UDP socket";
    return nullptr;
  }
  ApplyLimits(host);
  ENetPeer* peer = enet_host_connect(host, &addr, kChannelCount, connect_data);
  if (peer == nullptr) {
    enet_host_destroy(host);
    *error = "cannot start a connection to " + address;
    return nullptr;
  }
  enet_peer_timeout(peer, 0, 10000, 20000);
  return std::make_unique<EnetClient>(host, peer);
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

}  // namespace howl
