// A plain non-blocking UDP socket on ENet's portable socket calls, for datagrams outside any ENet
// connection: LAN discovery pings and their answers, and the client's server queries.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <enet/enet.h>

namespace howl {

class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  // Binds `port` (0: any free port) on every IPv4 address. `share_port` sets SO_REUSEADDR, so
  // several processes on one host bind the same port and each receives every broadcast to it;
  // `broadcast` allows sending to broadcast addresses. False with *error on failure.
  bool Open(uint16_t port, bool share_port, bool broadcast, std::string* error);
  bool IsOpen() const { return socket_ != ENET_SOCKET_NULL; }
  // The system's descriptor, for waiting on it (ENET_SOCKET_NULL when closed).
  ENetSocket Handle() const { return socket_; }
  uint16_t Port() const { return port_; }

  // Queues one datagram; false if the system refused it (no route, buffer full).
  bool SendTo(const ENetAddress& to, std::span<const uint8_t> bytes);

  enum class Received { kNothing, kDatagram, kError };
  // The next waiting datagram, at most kMaxDatagramBytes (larger ones are dropped and reported
  // as kError, as are transient socket errors). `arrival_s`, when given: when the datagram
  // reached this machine, seconds on Now()'s clock (the kernel's receive time on Linux, so a
  // round trip does not count the time it waited to be read).
  Received Receive(std::vector<uint8_t>* bytes, ENetAddress* from, double* arrival_s = nullptr);
  static constexpr size_t kMaxDatagramBytes = 2048;

  // Seconds on the clock arrival times use (the real-time clock: the kernel stamps with it).
  static double Now();

 private:
  ENetSocket socket_ = ENET_SOCKET_NULL;
  uint16_t port_ = 0;
};

}  // namespace howl
