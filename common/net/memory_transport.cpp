#include "common/net/memory_transport.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "common/net/protocol.hpp"

namespace howl {
namespace {

// A peer that stops answering is reported lost after this long, seconds (ENet's order).
constexpr double kLostPeerTimeout_s = 10.0;
// A reliable datagram is given up after this many lost attempts (never, at sane loss rates).
constexpr int kMaxAttempts = 64;
constexpr uint64_t kLoopbackHost = 0x0100007f;

// kKeepAlive stands in for ENet's pings: a client that sends nothing else for kKeepAlive_s
// sends one, so the server hears from every live peer (PeerSilentMs).
enum class Kind : uint8_t { kData, kConnect, kAccept, kDisconnect, kDisconnectAck, kKeepAlive };
constexpr double kKeepAlive_s = 0.5;

struct Datagram {
  double due = 0.0;    // arrival, seconds on the caller's clock
  uint64_t order = 0;  // network-wide send order: equal due times arrive in send order
  Kind kind = Kind::kData;
  int channel = kChannelReliable;
  uint32_t seq = 0;  // per direction and channel
  uint32_t data = 0;
  std::vector<uint8_t> bytes;
};

struct Later {
  bool operator()(const Datagram& a, const Datagram& b) const {
    return a.due != b.due ? a.due > b.due : a.order > b.order;
  }
};

// One direction of one connection: the link, the datagrams in flight, and the receiver's
// sequencing state.
struct Direction {
  Direction(const Impairment& impairment, uint32_t seed) : model(impairment, seed) {}
  LinkModel model;
  std::vector<Datagram> in_flight;  // min-heap on (due, order)
  uint32_t next_seq[kChannelCount] = {1, 1};
  uint32_t last_unreliable = 0;       // newest unreliable datagram delivered
  uint32_t next_reliable = 1;         // next reliable datagram to deliver
  std::map<uint32_t, Datagram> held;  // reliable datagrams that arrived early
  uint64_t bytes_sent = 0;

  double RetransmitTimeout() const {
    const Impairment& i = model.impairment();
    return std::max(0.02, 2.0 * (2.0 * i.latency_ms + 2.0 * i.jitter_ms) / 1000.0);
  }
};

}  // namespace

struct MemoryNetwork::State {
  struct Connection {
    Connection(uint64_t id_, const Impairment& up_, const Impairment& down_, uint32_t seed)
        : id(id_), up(up_, seed * 2654435761u + 1u), down(down_, seed * 2246822519u + 7u) {}
    uint64_t id;
    Direction up;                // client to server
    Direction down;              // server to client
    int slot = -1;               // server slot once accepted
    bool client_open = false;    // the client saw the accept and has not seen a disconnect
    bool client_closed = false;  // the client end is gone or disconnected
    std::deque<NetEvent> client_events;
    bool pending_lost_server = false;  // the server learns at `lost_server_at_s` it is gone
    double lost_server_at_s = 0.0;
    bool pending_lost_client = false;
    double lost_client_at_s = 0.0;
    double last_now_s = 0.0;
    double last_heard_s = 0.0;     // arrival time of its newest datagram at the server
    bool client_end_alive = true;  // the MemoryClient still points here
  };

  explicit State(uint32_t seed_, size_t slots) : seed(seed_), server_slots(slots, nullptr) {}

  void Send(Direction& d, double now_s, Kind kind, int channel, uint32_t data,
            std::span<const uint8_t> bytes, bool reliable) {
    Datagram g;
    g.kind = kind;
    g.channel = channel;
    // Keep-alives are outside the channels' sequencing, so they never make data look stale.
    g.seq = kind == Kind::kKeepAlive ? 0 : d.next_seq[channel]++;
    g.data = data;
    g.bytes.assign(bytes.begin(), bytes.end());
    d.bytes_sent += bytes.size();
    double t = now_s;
    for (int attempt = 0; attempt < (reliable ? kMaxAttempts : 1); ++attempt) {
      const DatagramFate fate = d.model.Decide(true);
      if (fate.lost) {
        t += d.RetransmitTimeout();
        continue;
      }
      for (int c = 0; c < fate.copies; ++c) {
        Datagram copy = g;
        copy.due = t + fate.delay_s[c];
        copy.order = next_order++;
        d.in_flight.push_back(std::move(copy));
        std::push_heap(d.in_flight.begin(), d.in_flight.end(), Later{});
      }
      return;
    }
  }

  // Takes the earliest datagram of `d` (the caller checked it is due) through the receiver's
  // sequencing; `deliver` sees what comes out, in order.
  template <class Deliver>
  void ArriveOne(Direction& d, Deliver&& deliver) {
    std::pop_heap(d.in_flight.begin(), d.in_flight.end(), Later{});
    Datagram g = std::move(d.in_flight.back());
    d.in_flight.pop_back();
    if (g.kind == Kind::kKeepAlive) return;  // heard, and nothing more
    if (g.channel == kChannelUnreliable) {
      if (g.seq <= d.last_unreliable) return;
      d.last_unreliable = g.seq;
      deliver(g);
      return;
    }
    if (g.seq < d.next_reliable || d.held.count(g.seq) != 0) return;  // a duplicate
    d.held.emplace(g.seq, std::move(g));
    while (!d.held.empty() && d.held.begin()->first == d.next_reliable) {
      Datagram next = std::move(d.held.begin()->second);
      d.held.erase(d.held.begin());
      ++d.next_reliable;
      deliver(next);
    }
  }

  template <class Deliver>
  void Arrive(Direction& d, double now_s, Deliver&& deliver) {
    while (!d.in_flight.empty() && d.in_flight.front().due <= now_s)
      ArriveOne(d, deliver);
  }

  uint32_t seed;
  std::vector<Connection*> server_slots;  // slot -> connection
  std::vector<std::unique_ptr<Connection>> connections;
  std::deque<NetEvent> server_events;
  bool listening = false;
  uint64_t next_order = 0;
  uint64_t next_connection = 0;
  uint64_t server_bytes_in = 0;
  uint64_t server_bytes_out = 0;
};

namespace {

using State = MemoryNetwork::State;
using Connection = State::Connection;

class MemoryServer final : public ServerTransport {
 public:
  explicit MemoryServer(std::shared_ptr<State> state) : state_(std::move(state)) {}
  ~MemoryServer() override {
    for (Connection* c : state_->server_slots) {
      if (c == nullptr) continue;
      c->pending_lost_client = true;
      c->lost_client_at_s = c->last_now_s + kLostPeerTimeout_s;
    }
    state_->listening = false;
  }

  bool Receive(double now_s, NetEvent* event) override {
    if (state_->server_events.empty()) Collect(now_s);
    if (state_->server_events.empty()) return false;
    *event = std::move(state_->server_events.front());
    state_->server_events.pop_front();
    return true;
  }
  void Send(PeerId peer, int channel, std::span<const uint8_t> bytes) override {
    Connection* c = At(peer);
    if (c == nullptr) return;
    state_->server_bytes_out += bytes.size();
    state_->Send(c->down, now_s_, Kind::kData, channel, 0, bytes, channel == kChannelReliable);
  }
  void Disconnect(PeerId peer, uint32_t reason) override {
    Connection* c = At(peer);
    if (c == nullptr) return;
    state_->Send(c->down, now_s_, Kind::kDisconnect, kChannelReliable, reason, {}, true);
  }
  void DisconnectNow(PeerId peer, uint32_t reason) override {
    Connection* c = At(peer);
    if (c == nullptr) return;
    // Sent once: if the link loses it, the client finds out by its timeout.
    const uint64_t before = c->down.in_flight.size();
    state_->Send(c->down, now_s_, Kind::kDisconnect, kChannelReliable, reason, {}, false);
    if (c->down.in_flight.size() == before) {
      c->pending_lost_client = true;
      c->lost_client_at_s = now_s_ + kLostPeerTimeout_s;
    }
    state_->server_slots[peer] = nullptr;
    c->slot = -1;
  }
  void Flush(double now_s) override { now_s_ = std::max(now_s_, now_s); }
  void Close(uint32_t) override {}
  size_t PeerCapacity() const override { return state_->server_slots.size(); }
  std::string PeerAddress(PeerId peer) const override {
    const Connection* c = peer < state_->server_slots.size() ? state_->server_slots[peer] : nullptr;
    return "memory:" + std::to_string(c != nullptr ? c->id : 0);
  }
  uint64_t PeerHost(PeerId) const override { return kLoopbackHost; }
  uint32_t PeerRttMs(PeerId peer) const override {
    const Connection* c = peer < state_->server_slots.size() ? state_->server_slots[peer] : nullptr;
    if (c == nullptr) return 0;
    return static_cast<uint32_t>(c->up.model.impairment().latency_ms +
                                 c->down.model.impairment().latency_ms);
  }
  uint32_t PeerSilentMs(PeerId peer, double now_s) const override {
    const Connection* c = peer < state_->server_slots.size() ? state_->server_slots[peer] : nullptr;
    if (c == nullptr) return 0;
    return static_cast<uint32_t>(std::max(0.0, now_s - c->last_heard_s) * 1000.0);
  }
  uint16_t Port() const override { return 0; }
  TransportStats Stats() const override {
    TransportStats s;
    s.bytes_in = state_->server_bytes_in;
    s.bytes_out = state_->server_bytes_out;
    return s;
  }

 private:
  Connection* At(PeerId peer) const {
    return peer < state_->server_slots.size() ? state_->server_slots[peer] : nullptr;
  }

  // Everything due from every client, in arrival order across connections.
  void Collect(double now_s) {
    now_s_ = std::max(now_s_, now_s);
    for (;;) {
      Connection* next = nullptr;
      for (const auto& c : state_->connections) {
        if (c->up.in_flight.empty() || c->up.in_flight.front().due > now_s) continue;
        if (next == nullptr || Later{}(next->up.in_flight.front(), c->up.in_flight.front())) {
          next = c.get();
        }
      }
      if (next == nullptr) break;
      next->last_heard_s = next->up.in_flight.front().due;
      // One datagram at a time, so the arrival order across connections is kept.
      state_->ArriveOne(next->up, [&](const Datagram& g) { Deliver(*next, g); });
    }
    for (const auto& c : state_->connections) {
      if (c->pending_lost_server && now_s >= c->lost_server_at_s) {
        c->pending_lost_server = false;
        if (c->slot >= 0) {
          NetEvent e;
          e.kind = NetEvent::Kind::kDisconnect;
          e.peer = static_cast<PeerId>(c->slot);
          state_->server_slots[static_cast<size_t>(c->slot)] = nullptr;
          c->slot = -1;
          state_->server_events.push_back(std::move(e));
        }
      }
    }
    // Connections nobody can use any more are forgotten, so a long match with many joins stays
    // flat in memory.
    std::erase_if(state_->connections, [](const std::unique_ptr<Connection>& c) {
      return !c->client_end_alive && c->slot < 0 && !c->pending_lost_server &&
             c->up.in_flight.empty();
    });
  }

  void Deliver(Connection& c, const Datagram& g) {
    switch (g.kind) {
      case Kind::kConnect: {
        if (c.slot >= 0) return;
        auto free = std::find(state_->server_slots.begin(), state_->server_slots.end(), nullptr);
        if (free == state_->server_slots.end()) return;  // full: unanswered, as ENet
        c.slot = static_cast<int>(free - state_->server_slots.begin());
        *free = &c;
        NetEvent e;
        e.kind = NetEvent::Kind::kConnect;
        e.peer = static_cast<PeerId>(c.slot);
        e.data = g.data;
        state_->server_events.push_back(std::move(e));
        state_->Send(c.down, g.due, Kind::kAccept, kChannelReliable, 0, {}, true);
        return;
      }
      case Kind::kData: {
        if (c.slot < 0) return;
        state_->server_bytes_in += g.bytes.size();
        NetEvent e;
        e.kind = NetEvent::Kind::kReceive;
        e.peer = static_cast<PeerId>(c.slot);
        e.channel = g.channel;
        e.bytes = g.bytes;
        state_->server_events.push_back(std::move(e));
        return;
      }
      case Kind::kDisconnect:
      case Kind::kDisconnectAck: {
        if (c.slot < 0) return;
        NetEvent e;
        e.kind = NetEvent::Kind::kDisconnect;
        e.peer = static_cast<PeerId>(c.slot);
        e.data = g.kind == Kind::kDisconnect ? g.data : 0;
        state_->server_events.push_back(std::move(e));
        state_->server_slots[static_cast<size_t>(c.slot)] = nullptr;
        c.slot = -1;
        if (g.kind == Kind::kDisconnect) {
          state_->Send(c.down, g.due, Kind::kDisconnectAck, kChannelReliable, 0, {}, true);
        }
        return;
      }
      case Kind::kAccept:
      case Kind::kKeepAlive:
        return;
    }
  }

  std::shared_ptr<State> state_;
  double now_s_ = 0.0;  // the latest time the server passed in
};

class MemoryClient final : public ClientTransport {
 public:
  MemoryClient(std::shared_ptr<State> state, Connection* c) : state_(std::move(state)), c_(c) {}
  ~MemoryClient() override {
    if (!c_->client_closed) {
      // Vanished without a word: the server notices by its timeout.
      c_->pending_lost_server = true;
      c_->lost_server_at_s = c_->last_now_s + kLostPeerTimeout_s;
    }
    c_->client_closed = true;
    c_->client_end_alive = false;
  }

  bool Receive(double now_s, NetEvent* event) override {
    c_->last_now_s = std::max(c_->last_now_s, now_s);
    if (c_->client_open && now_s - last_sent_s_ >= kKeepAlive_s) {
      state_->Send(c_->up, now_s, Kind::kKeepAlive, kChannelUnreliable, 0, {}, false);
      last_sent_s_ = now_s;
    }
    if (c_->client_events.empty() && !c_->client_closed) {
      state_->Arrive(c_->down, now_s, [&](const Datagram& g) { Deliver(g); });
      if (c_->pending_lost_client && now_s >= c_->lost_client_at_s && !c_->client_closed) {
        c_->pending_lost_client = false;
        Close(NetEvent::Kind::kDisconnect, 0);
      }
    }
    if (c_->client_events.empty()) return false;
    *event = std::move(c_->client_events.front());
    c_->client_events.pop_front();
    return true;
  }
  void Send(int channel, std::span<const uint8_t> bytes) override {
    if (!c_->client_open) return;
    state_->Send(c_->up, c_->last_now_s, Kind::kData, channel, 0, bytes,
                 channel == kChannelReliable);
    last_sent_s_ = c_->last_now_s;
  }
  void Disconnect(uint32_t reason) override {
    if (c_->client_closed) return;
    state_->Send(c_->up, c_->last_now_s, Kind::kDisconnect, kChannelReliable, reason, {}, true);
    c_->client_open = false;
  }
  void Reset() override {
    if (c_->client_closed) return;
    c_->client_closed = true;
    c_->client_open = false;
    c_->pending_lost_server = true;
    c_->lost_server_at_s = c_->last_now_s + kLostPeerTimeout_s;
  }
  void Flush(double now_s) override { c_->last_now_s = std::max(c_->last_now_s, now_s); }
  void Close(uint32_t) override {}
  uint32_t RttMs() const override {
    return static_cast<uint32_t>(c_->up.model.impairment().latency_ms +
                                 c_->down.model.impairment().latency_ms);
  }
  TransportStats Stats() const override {
    TransportStats s;
    s.bytes_out = c_->up.bytes_sent;
    s.bytes_in = bytes_in_;
    return s;
  }

 private:
  double last_sent_s_ = 0.0;  // caller clock of the newest datagram this end sent
  void Close(NetEvent::Kind kind, uint32_t data) {
    NetEvent e;
    e.kind = kind;
    e.data = data;
    c_->client_events.push_back(std::move(e));
    c_->client_open = false;
    c_->client_closed = true;
  }

  void Deliver(const Datagram& g) {
    if (c_->client_closed) return;
    switch (g.kind) {
      case Kind::kAccept: {
        c_->client_open = true;
        NetEvent e;
        e.kind = NetEvent::Kind::kConnect;
        c_->client_events.push_back(std::move(e));
        return;
      }
      case Kind::kData: {
        if (!c_->client_open) return;
        bytes_in_ += g.bytes.size();
        NetEvent e;
        e.kind = NetEvent::Kind::kReceive;
        e.channel = g.channel;
        e.bytes = g.bytes;
        c_->client_events.push_back(std::move(e));
        return;
      }
      case Kind::kDisconnect:
        Close(NetEvent::Kind::kDisconnect, g.data);
        return;
      case Kind::kDisconnectAck:
        Close(NetEvent::Kind::kDisconnect, 0);
        return;
      case Kind::kConnect:
      case Kind::kKeepAlive:
        return;
    }
  }

  std::shared_ptr<State> state_;
  Connection* c_;
  uint64_t bytes_in_ = 0;
};

}  // namespace

MemoryNetwork::MemoryNetwork(uint32_t seed, size_t server_slots)
    : state_(std::make_shared<State>(seed, server_slots)) {}

MemoryNetwork::~MemoryNetwork() = default;

std::unique_ptr<ServerTransport> MemoryNetwork::Listen() {
  if (state_->listening) return nullptr;
  state_->listening = true;
  return std::make_unique<MemoryServer>(state_);
}

std::unique_ptr<ClientTransport> MemoryNetwork::Connect(uint32_t connect_data, const Impairment& up,
                                                        const Impairment& down, double now_s) {
  const uint64_t id = state_->next_connection++;
  auto connection = std::make_unique<Connection>(
      id, up, down, state_->seed ^ static_cast<uint32_t>(id * 0x9e3779b9u));
  Connection* c = connection.get();
  c->last_now_s = now_s;
  state_->connections.push_back(std::move(connection));
  state_->Send(c->up, now_s, Kind::kConnect, kChannelReliable, connect_data, {}, true);
  return std::make_unique<MemoryClient>(state_, c);
}

}  // namespace howl
