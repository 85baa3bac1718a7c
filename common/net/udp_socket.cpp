#include "common/net/udp_socket.hpp"

#include <ctime>

#ifdef __linux__
#include <linux/sockios.h>
#include <sys/ioctl.h>
#endif

#include "common/net/enet_transport.hpp"

namespace howl {

double UdpSocket::Now() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

UdpSocket::~UdpSocket() {
  if (socket_ != ENET_SOCKET_NULL) enet_socket_destroy(socket_);
}

bool UdpSocket::Open(uint16_t port, bool share_port, bool broadcast, std::string* error) {
  if (!InitNetwork()) {
    *error = "cannot initialise ENet";
    return false;
  }
  socket_ = enet_socket_create(ENET_SOCKET_TYPE_DATAGRAM);
  if (socket_ == ENET_SOCKET_NULL) {
    *error = "cannot create a UDP socket";
    return false;
  }
  enet_socket_set_option(socket_, ENET_SOCKOPT_NONBLOCK, 1);
  if (share_port) enet_socket_set_option(socket_, ENET_SOCKOPT_REUSEADDR, 1);
  if (broadcast) enet_socket_set_option(socket_, ENET_SOCKOPT_BROADCAST, 1);
  ENetAddress address{};
  address.host = ENET_HOST_ANY;
  address.port = port;
  if (enet_socket_bind(socket_, &address) != 0) {
    *error = "cannot bind UDP port " + std::to_string(port) + " (in use?)";
    enet_socket_destroy(socket_);
    socket_ = ENET_SOCKET_NULL;
    return false;
  }
  ENetAddress bound{};
  port_ = enet_socket_get_address(socket_, &bound) == 0 ? bound.port : port;
#ifdef __linux__
  // The first stamp request turns on receive timestamps for the socket (and finds none yet).
  timespec ts{};
  ioctl(socket_, SIOCGSTAMPNS, &ts);
#endif
  return true;
}

bool UdpSocket::SendTo(const ENetAddress& to, std::span<const uint8_t> bytes) {
  if (socket_ == ENET_SOCKET_NULL) return false;
  ENetBuffer buffer;
  buffer.data = const_cast<uint8_t*>(bytes.data());
  buffer.dataLength = bytes.size();
  return enet_socket_send(socket_, &to, &buffer, 1) == static_cast<int>(bytes.size());
}

UdpSocket::Received UdpSocket::Receive(std::vector<uint8_t>* bytes, ENetAddress* from,
                                       double* arrival_s) {
  if (socket_ == ENET_SOCKET_NULL) return Received::kNothing;
  bytes->resize(kMaxDatagramBytes);
  ENetBuffer buffer;
  buffer.data = bytes->data();
  buffer.dataLength = bytes->size();
  const int n = enet_socket_receive(socket_, from, &buffer, 1);
  if (n == 0) {
    bytes->clear();
    return Received::kNothing;
  }
  if (n < 0) {
    bytes->clear();
    return Received::kError;
  }
  bytes->resize(static_cast<size_t>(n));
  if (arrival_s != nullptr) {
    *arrival_s = Now();
#ifdef __linux__
    timespec ts{};
    if (ioctl(socket_, SIOCGSTAMPNS, &ts) == 0) {
      *arrival_s = static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
    }
#endif
  }
  return Received::kDatagram;
}

}  // namespace howl
