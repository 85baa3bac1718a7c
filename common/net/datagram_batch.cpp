#include "common/net/datagram_batch.hpp"

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstring>

#include <enet/enet.h>
#include <sys/socket.h>

namespace howl {
namespace {

// ENet's receive buffer (ENET_PROTOCOL_MAXIMUM_MTU); no datagram it accepts is longer.
constexpr size_t kSlotBytes = 4096;
constexpr size_t kReadAhead = 64;      // datagrams per recvmmsg
constexpr size_t kSendsPerCall = 256;  // datagrams per sendmmsg
constexpr size_t kMaxQueued = 1024;    // beyond this a batch sends what it holds at once

thread_local DatagramBatch* g_open = nullptr;

sockaddr_in ToSockaddr(const ENetAddress& a) {
  sockaddr_in sin{};
  sin.sin_family = AF_INET;
  sin.sin_port = ENET_HOST_TO_NET_16(a.port);
  sin.sin_addr.s_addr = a.host;
  return sin;
}

}  // namespace

DatagramBatch::DatagramBatch()
    : recv_bytes_(kReadAhead * kSlotBytes),
      recv_lengths_(kReadAhead),
      recv_from_(kReadAhead),
      recv_flags_(kReadAhead) {}

DatagramBatch::~DatagramBatch() {
  if (g_open == this) Close();
}

void DatagramBatch::Open(int socket) {
  if (socket_ != socket) recv_count_ = recv_next_ = 0;  // read-ahead belongs to its socket
  socket_ = socket;
  drained_ = false;
  g_open = this;
}

void DatagramBatch::Close() {
  SendQueued();
  if (g_open == this) g_open = nullptr;
}

DatagramBatch* DatagramBatch::OpenOn(int socket) {
  return g_open != nullptr && g_open->socket_ == socket ? g_open : nullptr;
}

int DatagramBatch::Queue(const sockaddr_in& to, const iovec* pieces, size_t count) {
  if (send_ends_.size() >= kMaxQueued) SendQueued();
  size_t total = 0;
  for (size_t i = 0; i < count; ++i) {
    const auto* p = static_cast<const uint8_t*>(pieces[i].iov_base);
    send_bytes_.insert(send_bytes_.end(), p, p + pieces[i].iov_len);
    total += pieces[i].iov_len;
  }
  send_ends_.push_back(send_bytes_.size());
  send_to_.push_back(to);
  return static_cast<int>(total);
}

void DatagramBatch::SendQueued() {
  const size_t n = send_ends_.size();
  if (n == 0) return;
  std::vector<mmsghdr>& messages = send_messages_;
  std::vector<iovec>& pieces = send_pieces_;
  messages.resize(std::min(n, kSendsPerCall));
  pieces.resize(messages.size());
  for (size_t first = 0; first < n;) {
    const size_t count = std::min(n - first, kSendsPerCall);
    for (size_t k = 0; k < count; ++k) {
      const size_t i = first + k;
      const size_t begin = i == 0 ? 0 : send_ends_[i - 1];
      pieces[k].iov_base = send_bytes_.data() + begin;
      pieces[k].iov_len = send_ends_[i] - begin;
      messages[k] = {};
      messages[k].msg_hdr.msg_name = &send_to_[i];
      messages[k].msg_hdr.msg_namelen = sizeof(sockaddr_in);
      messages[k].msg_hdr.msg_iov = &pieces[k];
      messages[k].msg_hdr.msg_iovlen = 1;
    }
    const int sent = sendmmsg(socket_, messages.data(), static_cast<unsigned>(count), MSG_NOSIGNAL);
    ++stats_.send_calls;
    if (sent < 0) {
      if (errno == EINTR) continue;
      // The first datagram was refused (a full buffer, an unreachable address): UDP drops it,
      // as a lone send would have; ENet resends what is reliable.
      ++stats_.send_dropped;
      ++first;
      continue;
    }
    stats_.datagrams_sent += static_cast<uint64_t>(sent);
    first += static_cast<size_t>(sent);
  }
  send_bytes_.clear();
  send_ends_.clear();
  send_to_.clear();
}

int DatagramBatch::Take(sockaddr_in* from, uint8_t* out, size_t capacity) {
  if (recv_next_ == recv_count_) {
    if (drained_) return 0;
    std::vector<mmsghdr>& messages = recv_messages_;
    std::vector<iovec>& slots = recv_slots_;
    messages.assign(kReadAhead, mmsghdr{});
    slots.resize(kReadAhead);
    for (size_t k = 0; k < kReadAhead; ++k) {
      slots[k].iov_base = recv_bytes_.data() + k * kSlotBytes;
      slots[k].iov_len = kSlotBytes;
      messages[k].msg_hdr.msg_name = &recv_from_[k];
      messages[k].msg_hdr.msg_namelen = sizeof(sockaddr_in);
      messages[k].msg_hdr.msg_iov = &slots[k];
      messages[k].msg_hdr.msg_iovlen = 1;
    }
    const int got = recvmmsg(socket_, messages.data(), kReadAhead, MSG_DONTWAIT, nullptr);
    ++stats_.receive_calls;
    if (got < 0) {
      drained_ = errno == EWOULDBLOCK || errno == EAGAIN;
      return drained_ ? 0 : -1;
    }
    // A read that did not fill every slot emptied the socket: asking again in this batch would
    // cost a system call to find it empty, and what arrives meanwhile waits for the next batch
    // just as it would after that call.
    drained_ = static_cast<size_t>(got) < kReadAhead;
    for (int k = 0; k < got; ++k) {
      recv_lengths_[k] = messages[k].msg_len;
      recv_flags_[k] = messages[k].msg_hdr.msg_flags;
    }
    recv_count_ = static_cast<size_t>(got);
    recv_next_ = 0;
    stats_.datagrams_received += recv_count_;
    if (recv_count_ == 0) return 0;
  }
  const size_t k = recv_next_++;
  if ((recv_flags_[k] & MSG_TRUNC) != 0 || recv_lengths_[k] > capacity) return -1;
  std::memcpy(out, recv_bytes_.data() + k * kSlotBytes, recv_lengths_[k]);
  *from = recv_from_[k];
  return static_cast<int>(recv_lengths_[k]);
}

}  // namespace howl

// ENet's socket I/O (see the header). Outside a batch: ENet's own behaviour for Unix, a
// would-block is 0 and other failures are -1. ENetBuffer is laid out as struct iovec on Unix
// (enet/unix.h), which both rely on.
static_assert(sizeof(ENetBuffer) == sizeof(iovec) &&
              offsetof(ENetBuffer, data) == offsetof(iovec, iov_base) &&
              offsetof(ENetBuffer, dataLength) == offsetof(iovec, iov_len));
extern "C" int enet_socket_send(ENetSocket socket, const ENetAddress* address,
                                const ENetBuffer* buffers, size_t count) {
  if (howl::DatagramBatch* batch = howl::DatagramBatch::OpenOn(socket);
      batch != nullptr && address != nullptr) {
    return batch->Queue(howl::ToSockaddr(*address), reinterpret_cast<const iovec*>(buffers), count);
  }
  msghdr header{};
  sockaddr_in sin{};
  if (address != nullptr) {
    sin = howl::ToSockaddr(*address);
    header.msg_name = &sin;
    header.msg_namelen = sizeof(sin);
  }
  header.msg_iov = reinterpret_cast<iovec*>(const_cast<ENetBuffer*>(buffers));
  header.msg_iovlen = count;
  const ssize_t sent = sendmsg(socket, &header, MSG_NOSIGNAL);
  if (sent == -1) return errno == EWOULDBLOCK ? 0 : -1;
  return static_cast<int>(sent);
}

extern "C" int enet_socket_receive(ENetSocket socket, ENetAddress* address, ENetBuffer* buffers,
                                   size_t count) {
  if (howl::DatagramBatch* batch = howl::DatagramBatch::OpenOn(socket);
      batch != nullptr && count == 1) {
    sockaddr_in from{};
    const int length =
        batch->Take(&from, static_cast<uint8_t*>(buffers[0].data), buffers[0].dataLength);
    if (length > 0 && address != nullptr) {
      address->host = from.sin_addr.s_addr;
      address->port = ENET_NET_TO_HOST_16(from.sin_port);
    }
    return length;
  }
  msghdr header{};
  sockaddr_in sin{};
  if (address != nullptr) {
    header.msg_name = &sin;
    header.msg_namelen = sizeof(sin);
  }
  header.msg_iov = reinterpret_cast<iovec*>(buffers);
  header.msg_iovlen = count;
  const ssize_t got = recvmsg(socket, &header, MSG_NOSIGNAL);
  if (got == -1) return errno == EWOULDBLOCK ? 0 : -1;
  if ((header.msg_flags & MSG_TRUNC) != 0) return -1;
  if (address != nullptr) {
    address->host = sin.sin_addr.s_addr;
    address->port = ENET_NET_TO_HOST_16(sin.sin_port);
  }
  return static_cast<int>(got);
}
