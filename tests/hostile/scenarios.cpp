#include "tests/hostile/scenarios.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include "common/net/protocol.hpp"
#include "tests/hostile/hostile_peer.hpp"

namespace howl::hostile {
namespace {

using json = nlohmann::json;

double Now() {
  using Clock = std::chrono::steady_clock;
  static const Clock::time_point start = Clock::now();
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void SleepSeconds(double s) {
  std::this_thread::sleep_for(std::chrono::duration<double>(s));
}

std::string ReasonName(uint32_t reason) {
  return reason == 0 ? std::string("none") : std::string(ReasonText(reason));
}

json DropJson(const HostilePeer& peer, double since_s) {
  json j;
  j["dropped"] = peer.Disconnected();
  j["reason"] = peer.Reason();
  j["reason_text"] = peer.Disconnected() ? ReasonName(peer.Reason()) : "";
  j["after_s"] = peer.Disconnected() && since_s >= 0.0 ? peer.DisconnectedAt() - since_s : -1.0;
  return j;
}

// Polls `peer` until `done()` or `deadline_s`, sleeping a millisecond between polls.
template <class Done>
void PollUntil(HostilePeer& peer, double deadline_s, Done done) {
  while (Now() < deadline_s) {
    peer.Poll(Now());
    if (done()) return;
    SleepSeconds(0.001);
  }
}

// Lets queued disconnects reach the server before the hosts are destroyed.
void Leave(std::vector<std::unique_ptr<HostilePeer>>& peers) {
  for (auto& p : peers)
    p->Disconnect();
  const double until = Now() + 0.3;
  while (Now() < until) {
    for (auto& p : peers)
      p->Poll(Now());
    SleepSeconds(0.005);
  }
}

// Connects and joins with a valid hello; returns false (with `error`) if not welcomed in time.
bool Join(const Options& o, const std::string& name, HostilePeer* peer, std::string* error) {
  if (!peer->Connect(o.source_ip, o.server, ConnectData(), Now(), o.give_up_s, error)) return false;
  bool hello_sent = false;
  PollUntil(*peer, Now() + o.give_up_s, [&] {
    if (peer->Connected() && !hello_sent) {
      hello_sent = peer->SendHello(name);
      peer->Flush();
    }
    return peer->Welcomed() || peer->Disconnected();
  });
  if (!peer->Joined()) {
    *error = peer->Disconnected() ? "refused: " + ReasonName(peer->Reason()) : "no welcome";
    return false;
  }
  return true;
}

// Horizontal path length over consecutive snapshots, divided by the server time they span.
// Path length rather than displacement, so walls and turns cannot hide a speed-up; server ticks
// rather than arrival times, because the server's clock is the one that bounds movement.
struct MovementReport {
  double max_window_speed = 0.0;  // m/s, worst window of at least `window_s`
  double mean_speed = 0.0;        // m/s over the whole run
  double max_step = 0.0;          // metres, largest move between consecutive snapshots
  double span_s = 0.0;            // server time covered by the samples
  size_t samples = 0;
};

MovementReport Movement(const std::vector<OwnSample>& raw, int tick_rate, double window_s) {
  MovementReport r;
  std::vector<OwnSample> s;
  for (const OwnSample& x : raw) {
    // Unreliable snapshots may arrive out of order or twice; keep strictly newer ones.
    if (x.plausible && (s.empty() || x.server_tick > s.back().server_tick)) s.push_back(x);
  }
  r.samples = s.size();
  if (s.size() < 2 || tick_rate <= 0) return r;
  std::vector<double> path(s.size(), 0.0);  // cumulative horizontal path to sample i
  for (size_t i = 1; i < s.size(); ++i) {
    const double dx = s[i].position.x - s[i - 1].position.x;
    const double dz = s[i].position.z - s[i - 1].position.z;
    const double step = std::sqrt(dx * dx + dz * dz);
    r.max_step = std::max(r.max_step, step);
    path[i] = path[i - 1] + step;
  }
  const double tick_s = 1.0 / tick_rate;
  r.span_s = (s.back().server_tick - s.front().server_tick) * tick_s;
  if (r.span_s > 0.0) r.mean_speed = path.back() / r.span_s;
  size_t j = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    while (j < s.size() && (s[j].server_tick - s[i].server_tick) * tick_s < window_s)
      ++j;
    if (j >= s.size()) break;
    const double span = (s[j].server_tick - s[i].server_tick) * tick_s;
    r.max_window_speed = std::max(r.max_window_speed, (path[j] - path[i]) / span);
  }
  return r;
}

json MovementJson(const MovementReport& m) {
  return {{"max_window_speed", m.max_window_speed},
          {"mean_speed", m.mean_speed},
          {"max_step_m", m.max_step},
          {"span_s", m.span_s},
          {"samples", m.samples}};
}

// Shots credited to the peer and their rate: (n - 1) intervals over the server time from the
// first to the last, so the rate is not diluted by time spent not firing.
json ShotsJson(const HostilePeer& peer, int tick_rate) {
  std::vector<uint32_t> ticks = peer.OwnShotTicks();
  std::sort(ticks.begin(), ticks.end());
  double rate = 0.0;
  double min_gap_s = -1.0;
  if (ticks.size() >= 2 && tick_rate > 0) {
    const double span = static_cast<double>(ticks.back() - ticks.front()) / tick_rate;
    if (span > 0.0) rate = static_cast<double>(ticks.size() - 1) / span;
    for (size_t i = 1; i < ticks.size(); ++i) {
      const double gap = static_cast<double>(ticks[i] - ticks[i - 1]) / tick_rate;
      if (min_gap_s < 0.0 || gap < min_gap_s) min_gap_s = gap;
    }
  }
  // Most shots inside any one second of server time.
  size_t max_in_1s = 0;
  for (size_t i = 0, k = 0; i < ticks.size(); ++i) {
    while (k < ticks.size() && ticks[k] - ticks[i] < static_cast<uint32_t>(tick_rate))
      ++k;
    max_in_1s = std::max(max_in_1s, k - i);
  }
  return {{"own_shots", ticks.size()},
          {"max_shots_in_1s", max_in_1s},
          {"shots_per_s", rate},
          {"min_shot_gap_s", min_gap_s},
          {"non_finite_shots", peer.NonFiniteShots()}};
}

// ---------------------------------------------------------------------------------------------
// Garbage datagrams

// An ENet connect request as a real client's first datagram: header with the "no peer yet" id and
// a send time, then CONNECT with a fresh connect id and howl's connect data.
constexpr uint16_t kNoPeerId = static_cast<uint16_t>(ENET_PROTOCOL_MAXIMUM_PEER_ID);
constexpr uint16_t kSentTimeFlag = static_cast<uint16_t>(ENET_PROTOCOL_HEADER_FLAG_SENT_TIME);

std::vector<uint8_t> ForgedConnect(std::mt19937& rng) {
  std::vector<uint8_t> out(4 + sizeof(ENetProtocolConnect));
  const uint16_t peer_id = ENET_HOST_TO_NET_16(static_cast<uint16_t>(kNoPeerId | kSentTimeFlag));
  const uint16_t sent_time = ENET_HOST_TO_NET_16(static_cast<uint16_t>(rng()));
  std::memcpy(out.data(), &peer_id, 2);
  std::memcpy(out.data() + 2, &sent_time, 2);
  ENetProtocolConnect c{};
  c.header.command =
      static_cast<uint8_t>(static_cast<unsigned>(ENET_PROTOCOL_COMMAND_CONNECT) |
                           static_cast<unsigned>(ENET_PROTOCOL_COMMAND_FLAG_ACKNOWLEDGE));
  c.header.channelID = 0xFF;
  c.header.reliableSequenceNumber = ENET_HOST_TO_NET_16(1);
  c.outgoingPeerID = ENET_HOST_TO_NET_16(static_cast<uint16_t>(rng() % 4096));
  c.incomingSessionID = 0xFF;
  c.outgoingSessionID = 0xFF;
  c.mtu = ENET_HOST_TO_NET_32(1392);
  c.windowSize = ENET_HOST_TO_NET_32(32768);
  c.channelCount = ENET_HOST_TO_NET_32(kChannelCount);
  c.packetThrottleInterval = ENET_HOST_TO_NET_32(5000);
  c.packetThrottleAcceleration = ENET_HOST_TO_NET_32(2);
  c.packetThrottleDeceleration = ENET_HOST_TO_NET_32(2);
  c.connectID = rng();
  c.data = ENET_HOST_TO_NET_32(ConnectData());
  std::memcpy(out.data() + 4, &c, sizeof c);
  return out;
}

// Random bytes behind a plausible ENet header, so the noise reaches ENet's command parser
// rather than dying at the first check.
std::vector<uint8_t> EnetShapedNoise(std::mt19937& rng) {
  std::vector<uint8_t> out(4 + rng() % 120);
  for (uint8_t& b : out)
    b = static_cast<uint8_t>(rng());
  const uint16_t peer_id = ENET_HOST_TO_NET_16(
      static_cast<uint16_t>((rng() % 2 == 0 ? uint32_t{kNoPeerId} : rng() % 32) | kSentTimeFlag));
  std::memcpy(out.data(), &peer_id, 2);
  out[4 % out.size()] = static_cast<uint8_t>(1 + rng() % ENET_PROTOCOL_COMMAND_COUNT);
  return out;
}

}  // namespace

json GarbageUdp(const Options& o) {
  std::mt19937 rng(o.seed);
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  json j = {{"scenario", "garbage_udp"}};
  if (fd < 0) {
    j["error"] = "socket() failed";
    return j;
  }
  sockaddr_in local{};
  local.sin_family = AF_INET;
  inet_pton(AF_INET, o.source_ip.c_str(), &local.sin_addr);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(o.server.port);
  to.sin_addr.s_addr = o.server.host;  // ENet keeps addresses in network order
  if (bind(fd, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    close(fd);
    j["error"] = "cannot bind " + o.source_ip;
    return j;
  }
  uint64_t sent = 0, bytes = 0, random = 0, shaped = 0, forged = 0, replies = 0, send_errors = 0;
  const double start = Now();
  double next = start;
  std::vector<uint8_t> buf;
  while (Now() - start < o.duration_s) {
    // Pace in 1 ms batches: a steady flood rather than one burst the socket buffer swallows.
    const int batch = std::max(1, static_cast<int>(o.rate / 1000.0));
    for (int i = 0; i < batch; ++i) {
      const uint32_t kind = rng() % 4;
      if (kind <= 1) {
        buf.resize(1 + rng() % 1200);
        for (uint8_t& b : buf)
          b = static_cast<uint8_t>(rng());
        ++random;
      } else if (kind == 2) {
        buf = EnetShapedNoise(rng);
        ++shaped;
      } else {
        buf = ForgedConnect(rng);
        ++forged;
      }
      const ssize_t n =
          sendto(fd, buf.data(), buf.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
      if (n == static_cast<ssize_t>(buf.size())) {
        ++sent;
        bytes += buf.size();
      } else {
        ++send_errors;
      }
    }
    uint8_t in[2048];
    while (recv(fd, in, sizeof in, MSG_DONTWAIT) > 0)
      ++replies;
    next += 0.001;
    const double sleep = next - Now();
    if (sleep > 0) SleepSeconds(sleep);
  }
  const double elapsed = Now() - start;
  uint8_t in[2048];
  while (recv(fd, in, sizeof in, MSG_DONTWAIT) > 0)
    ++replies;
  close(fd);
  j.update({{"sent", sent},
            {"bytes", bytes},
            {"random", random},
            {"enet_shaped", shaped},
            {"forged_connects", forged},
            {"send_errors", send_errors},
            {"replies", replies},
            {"duration_s", elapsed},
            {"datagrams_per_s", elapsed > 0 ? static_cast<double>(sent) / elapsed : 0.0}});
  return j;
}

// ---------------------------------------------------------------------------------------------
// Malformed messages

namespace {

struct MalformedCase {
  std::string name;
  bool after_join = false;  // send after the welcome rather than instead of the hello
  int channel = kChannelReliable;
  std::vector<uint8_t> bytes;
};

std::vector<uint8_t> RandomBytes(std::mt19937& rng, size_t n) {
  std::vector<uint8_t> out(n);
  for (uint8_t& b : out)
    b = static_cast<uint8_t>(rng());
  return out;
}

InputPacket PackInputs(const std::vector<InputCmd>& inputs, uint32_t ack_tick) {
  InputPacket p;
  p.ack_tick = ack_tick;
  EncodeInputs(inputs, &p.payload);
  return p;
}

InputPacket SomeInputs(uint32_t first_sequence, size_t count) {
  std::vector<InputCmd> inputs;
  for (size_t i = 0; i < count; ++i) {
    InputCmd c;
    c.sequence = first_sequence + static_cast<uint32_t>(i);
    c.forward = 64;
    c.aim[1] = QuantizeCoord(1.0f);
    c.aim[2] = QuantizeCoord(10.0f);
    inputs.push_back(c);
  }
  return PackInputs(inputs, 0);
}

std::vector<MalformedCase> MalformedCases(std::mt19937& rng) {
  std::vector<MalformedCase> cases;
  const auto add = [&](std::string name, bool after_join, int channel, std::vector<uint8_t> b) {
    cases.push_back({std::move(name), after_join, channel, std::move(b)});
  };
  // Before the hello.
  std::vector<uint8_t> garbage = RandomBytes(rng, 64);
  garbage[0] = 0xEE;  // no such message type
  add("garbage_before_hello", false, kChannelReliable, garbage);
  std::vector<uint8_t> hello = Encode(Hello{kProtocolMagic, kProtocolVersion, "truncated"});
  hello.resize(hello.size() - 3);
  add("truncated_hello", false, kChannelReliable, hello);
  add("input_before_hello", false, kChannelUnreliable, Encode(SomeInputs(1, 2)));
  std::vector<uint8_t> long_name = Encode(Hello{kProtocolMagic, kProtocolVersion, "x"});
  long_name[5] = 200;  // name length byte over kMaxNameBytes, with no bytes behind it
  add("hello_name_over_limit", false, kChannelReliable, long_name);
  // After joining.
  add("empty_packet", true, kChannelReliable, {});
  add("garbage_after_join", true, kChannelUnreliable, RandomBytes(rng, 200));
  std::vector<uint8_t> input = Encode(SomeInputs(10, 3));
  input.resize(input.size() / 2);
  add("truncated_input", true, kChannelUnreliable, input);
  std::vector<uint8_t> trailing = Encode(SomeInputs(10, 1));
  trailing.insert(trailing.end(), {1, 2, 3, 4, 5});
  add("input_trailing_bytes", true, kChannelUnreliable, trailing);
  // Envelope: the payload length (two bytes after the ack tick) over kMaxInputPayloadBytes.
  std::vector<uint8_t> over_payload = Encode(SomeInputs(10, 1));
  over_payload[5] = 0x2C;
  over_payload[6] = 0x01;  // 300, little-endian
  add("input_payload_over_limit", true, kChannelUnreliable, over_payload);
  // Inside the bit-packed payload: an input count (low 4 bits) over kMaxInputsPerPacket.
  InputPacket over_count = SomeInputs(10, 1);
  over_count.payload[0] = static_cast<uint8_t>((over_count.payload[0] & 0xF0) | 15);
  add("input_count_over_limit", true, kChannelUnreliable, Encode(over_count));
  InputPacket no_inputs;
  no_inputs.payload = {0};  // count 0
  add("input_count_zero", true, kChannelUnreliable, Encode(no_inputs));
  add("snapshot_from_client", true, kChannelUnreliable, Encode(Snapshot{}));
  add("welcome_from_client", true, kChannelReliable, Encode(Welcome{}));
  add("second_hello", true, kChannelReliable,
      Encode(Hello{kProtocolMagic, kProtocolVersion, "again"}));
  std::vector<uint8_t> max_size = RandomBytes(rng, kMaxPacketBytes);
  max_size[0] = static_cast<uint8_t>(MsgType::kInput);
  add("max_size_garbage", true, kChannelReliable, max_size);
  // Over the protocol's packet limit: a server that lets ENet discard it silently never learns
  // the peer is hostile.
  std::vector<uint8_t> oversized = RandomBytes(rng, kMaxPacketBytes + 4096);
  oversized[0] = static_cast<uint8_t>(MsgType::kInput);
  add("oversized_packet", true, kChannelReliable, oversized);
  return cases;
}

// Runs `cases[first, last)` at once, each on its own connection.
void RunMalformedWave(const Options& o, const std::vector<MalformedCase>& cases, size_t first,
                      size_t last, json* out) {
  const size_t n = last - first;
  std::vector<std::unique_ptr<HostilePeer>> peers;
  std::vector<int> stage(n, 0);  // 0 connecting, 1 hello sent, 2 case sent, -1 failed to open
  std::vector<double> sent_at(n, -1.0);
  std::vector<std::string> errors(n);
  for (size_t i = 0; i < n; ++i) {
    peers.push_back(std::make_unique<HostilePeer>());
    if (!peers[i]->Connect(o.source_ip, o.server, ConnectData(), Now(), o.give_up_s, &errors[i]))
      stage[i] = -1;
  }
  const double deadline = Now() + o.give_up_s + o.wait_s;
  while (Now() < deadline) {
    bool all_done = true;
    for (size_t i = 0; i < n; ++i) {
      HostilePeer& p = *peers[i];
      const MalformedCase& c = cases[first + i];
      p.Poll(Now());
      if (stage[i] < 0 || p.Disconnected()) continue;
      if (stage[i] == 2 && Now() - sent_at[i] > o.wait_s) continue;
      all_done = false;
      if (stage[i] == 0 && p.Connected()) {
        if (c.after_join) {
          p.SendHello("malformed-" + std::to_string(first + i));
          stage[i] = 1;
        } else {
          if (!p.SendRaw(c.channel, c.bytes)) errors[i] = "ENet refused to send it";
          stage[i] = 2;
          sent_at[i] = Now();
        }
      } else if (stage[i] == 1 && p.Welcomed()) {
        if (!p.SendRaw(c.channel, c.bytes)) errors[i] = "ENet refused to send it";
        stage[i] = 2;
        sent_at[i] = Now();
      }
      p.Flush();
    }
    if (all_done) break;
    SleepSeconds(0.001);
  }
  for (size_t i = 0; i < n; ++i) {
    json c = DropJson(*peers[i], sent_at[i]);
    c["case"] = cases[first + i].name;
    c["bytes"] = cases[first + i].bytes.size();
    c["sent"] = stage[i] == 2;
    c["joined"] = peers[i]->Welcomed();
    if (!errors[i].empty()) c["error"] = errors[i];
    out->push_back(c);
  }
  Leave(peers);
}

}  // namespace

json Malformed(const Options& o) {
  std::mt19937 rng(o.seed);
  const std::vector<MalformedCase> cases = MalformedCases(rng);
  json j = {{"scenario", "malformed"}, {"cases", json::array()}};
  // A few at a time, so the cases never fill the server and get "server is full" instead.
  constexpr size_t kWave = 6;
  for (size_t first = 0; first < cases.size(); first += kWave)
    RunMalformedWave(o, cases, first, std::min(cases.size(), first + kWave), &j["cases"]);
  return j;
}

// ---------------------------------------------------------------------------------------------
// Silent connections

json NoHello(const Options& o) {
  HostilePeer peer;
  std::string error;
  json j = {{"scenario", "no_hello"}};
  if (!peer.Connect(o.source_ip, o.server, ConnectData(), Now(), o.give_up_s, &error)) {
    j["error"] = error;
    return j;
  }
  PollUntil(peer, Now() + o.give_up_s, [&] { return peer.Connected() || peer.Disconnected(); });
  j["connected"] = peer.EverConnected();
  PollUntil(peer, Now() + o.wait_s, [&] { return peer.Disconnected(); });
  j.update(DropJson(peer, peer.ConnectedAt()));
  j["welcomed"] = peer.Welcomed();
  return j;
}

json Idle(const Options& o) {
  HostilePeer peer;
  std::string error;
  json j = {{"scenario", "idle"}};
  if (!Join(o, "idle", &peer, &error)) {
    j["error"] = error;
    return j;
  }
  j["joined"] = true;
  PollUntil(peer, Now() + o.wait_s, [&] { return peer.Disconnected(); });
  j.update(DropJson(peer, peer.WelcomedAt()));
  if (!peer.Disconnected()) {
    peer.Disconnect();
    PollUntil(peer, Now() + 0.3, [] { return false; });
  }
  return j;
}

// ---------------------------------------------------------------------------------------------
// Cheating inputs

json Speed(const Options& o) {
  std::mt19937 rng(o.seed);
  auto peer = std::make_unique<HostilePeer>();
  std::string error;
  json j = {{"scenario", "speed"}};
  if (!Join(o, "speedy", peer.get(), &error)) {
    j["error"] = error;
    return j;
  }
  const int tick_rate = peer->GetWelcome().tick_rate;
  uint32_t sequence = 0;
  uint64_t packets = 0, inputs = 0;
  uint16_t yaw = static_cast<uint16_t>(rng());
  double next_turn = 0.0;
  const double start = Now();
  double next = start;
  while (Now() - start < o.duration_s && !peer->Disconnected()) {
    peer->Poll(Now());
    if (Now() >= next_turn) {
      // A new heading now and then, so running into a wall does not end the measurement.
      yaw = static_cast<uint16_t>(rng());
      next_turn = Now() + 0.7;
    }
    // Each packet skips far ahead: a server that trusted sequence numbers as time would
    // simulate the gap.
    sequence += 1000;
    const glm::vec3 pos =
        peer->Samples().empty() ? glm::vec3(0.0f) : peer->Samples().back().position;
    const float a = DequantizeYaw(yaw);
    const glm::vec3 aim = pos + glm::vec3(std::sin(a) * 20.0f, 1.0f, std::cos(a) * 20.0f);
    std::vector<InputCmd> cmds;
    for (size_t i = 0; i < kMaxInputsPerPacket; ++i) {
      InputCmd c;
      c.sequence = ++sequence;
      c.forward = 127;
      c.right = 127;
      c.yaw = yaw;
      for (int k = 0; k < 3; ++k)
        c.aim[k] = QuantizeCoord(aim[k]);
      c.buttons = kButtonFire;
      c.view_time = peer->LatestServerTick() * kViewTimeScale;
      cmds.push_back(c);
    }
    const InputPacket packet = PackInputs(cmds, peer->LatestServerTick());
    peer->SendMessage(packet);
    peer->Flush();
    ++packets;
    inputs += kMaxInputsPerPacket;
    next += 1.0 / o.input_rate;
    const double sleep = next - Now();
    if (sleep > 0) SleepSeconds(sleep);
  }
  const double elapsed = Now() - start;
  j["tick_rate"] = tick_rate;
  j["packets"] = packets;
  j["inputs"] = inputs;
  j["packets_per_s"] = elapsed > 0 ? static_cast<double>(packets) / elapsed : 0.0;
  j["movement"] = MovementJson(Movement(peer->Samples(), tick_rate, 1.0));
  j["shots"] = ShotsJson(*peer, tick_rate);
  j["snapshots"] = peer->Samples().size();
  j["implausible_snapshots"] = peer->ImplausibleSnapshots();
  j["snapshots_without_baseline"] = peer->SnapshotsWithoutBaseline();
  j["undecodable"] = peer->Undecodable();
  j.update(DropJson(*peer, start));
  std::vector<std::unique_ptr<HostilePeer>> peers;
  peers.push_back(std::move(peer));
  Leave(peers);
  return j;
}

json InvalidInput(const Options& o) {
  std::mt19937 rng(o.seed);
  auto peer = std::make_unique<HostilePeer>();
  std::string error;
  json j = {{"scenario", "invalid_input"}};
  if (!Join(o, "invalid", peer.get(), &error)) {
    j["error"] = error;
    return j;
  }
  const int tick_rate = peer->GetWelcome().tick_rate;
  // Aim points travel quantized (1/256 m in int16), so NaN and infinity cannot be expressed on
  // the wire; the extremes of the range and points far outside the level can.
  const int16_t kLo = std::numeric_limits<int16_t>::min();
  const int16_t kHi = std::numeric_limits<int16_t>::max();
  const int16_t bad_aims[][3] = {
      {kLo, kLo, kLo}, {kHi, kHi, kHi}, {kLo, 0, kHi}, {0, kHi, 0}, {kHi, kLo, 0}, {0, 0, 0},
  };
  const int8_t bad_axes[] = {-128, 127, -128, 0};  // -128 is outside the [-127, 127] code
  uint32_t sequence = 0;
  uint64_t packets = 0;
  const double start = Now();
  double next = start;
  while (Now() - start < o.duration_s && !peer->Disconnected()) {
    peer->Poll(Now());
    std::vector<InputCmd> cmds;
    for (int i = 0; i < 2; ++i) {
      InputCmd c;
      c.sequence = ++sequence;
      c.forward = bad_axes[rng() % 4];
      c.right = bad_axes[rng() % 4];
      c.yaw = static_cast<uint16_t>(rng());
      const int16_t* aim = bad_aims[rng() % std::size(bad_aims)];
      std::copy(aim, aim + 3, c.aim);
      c.buttons = 0xFF;     // fire plus every bit the protocol does not define
      c.view_time = rng();  // any time at all, past or future, for the lag-compensation rewind
      cmds.push_back(c);
    }
    const InputPacket packet = PackInputs(cmds, rng());  // and an ack for a tick never sent
    peer->SendMessage(packet);
    peer->Flush();
    ++packets;
    next += 2.0 / std::max(tick_rate, 1);  // an honest client's pace: two ticks per packet
    const double sleep = next - Now();
    if (sleep > 0) SleepSeconds(sleep);
  }
  j["tick_rate"] = tick_rate;
  j["packets"] = packets;
  j["inputs"] = sequence;
  j["movement"] = MovementJson(Movement(peer->Samples(), tick_rate, 1.0));
  j["shots"] = ShotsJson(*peer, tick_rate);
  j["snapshots"] = peer->Samples().size();
  j["implausible_snapshots"] = peer->ImplausibleSnapshots();
  j["snapshots_without_baseline"] = peer->SnapshotsWithoutBaseline();
  j["undecodable"] = peer->Undecodable();
  j.update(DropJson(*peer, start));
  std::vector<std::unique_ptr<HostilePeer>> peers;
  peers.push_back(std::move(peer));
  Leave(peers);
  return j;
}

// ---------------------------------------------------------------------------------------------
// Connection flood

json Flood(const Options& o) {
  const int sources = std::clamp(o.sources, 1, 250);
  std::vector<std::unique_ptr<HostilePeer>> peers;
  std::vector<bool> hello_sent(static_cast<size_t>(o.hosts), false);
  json j = {{"scenario", "flood"}, {"hosts", o.hosts}, {"sources", sources}};
  uint64_t open_errors = 0;
  for (int i = 0; i < o.hosts; ++i) {
    const std::string source =
        sources == 1 ? o.source_ip : "127.0.0." + std::to_string(2 + i % sources);
    auto p = std::make_unique<HostilePeer>();
    std::string error;
    if (!p->Connect(source, o.server, ConnectData(), Now(), o.give_up_s, &error)) ++open_errors;
    peers.push_back(std::move(p));
  }
  const double start = Now();
  double last_answer = -1.0;
  // Until every attempt is answered (joined or refused) and the hold time is over, or ENet has
  // given up on the unanswered ones.
  while (Now() - start < std::max(o.duration_s, o.give_up_s + 3.0)) {
    bool all_answered = true;
    for (size_t i = 0; i < peers.size(); ++i) {
      HostilePeer& p = *peers[i];
      const bool was_answered = p.Welcomed() || p.Disconnected();
      p.Poll(Now());
      if (p.Connected() && !hello_sent[i]) {
        hello_sent[i] = p.SendHello("flood-" + std::to_string(i));
        p.Flush();
      }
      if (!was_answered && (p.Welcomed() || p.Disconnected())) last_answer = Now() - start;
      if (!p.Welcomed() && !p.Disconnected()) all_answered = false;
    }
    if (all_answered && Now() - start >= o.duration_s) break;
    SleepSeconds(0.002);
  }
  uint64_t joined = 0, still_joined = 0, unanswered = 0, pending = 0;
  std::map<std::string, uint64_t> refused, dropped_after_join;
  for (auto& p : peers) {
    if (p->Welcomed()) {
      ++joined;
      if (p->Disconnected()) {
        ++dropped_after_join[ReasonName(p->Reason())];
      } else {
        ++still_joined;
      }
    } else if (p->Disconnected()) {
      if (p->EverConnected()) {
        ++refused[ReasonName(p->Reason())];
      } else {
        ++unanswered;  // ENet gave up: the server never accepted the connect
      }
    } else {
      ++pending;  // connected or connecting, but neither welcomed nor refused
    }
  }
  j.update({{"joined", joined},
            {"still_joined", still_joined},
            {"refused", refused},
            {"dropped_after_join", dropped_after_join},
            {"unanswered", unanswered},
            {"pending", pending},
            {"open_errors", open_errors},
            {"last_answer_s", last_answer},
            {"duration_s", Now() - start}});
  Leave(peers);
  return j;
}

}  // namespace howl::hostile
