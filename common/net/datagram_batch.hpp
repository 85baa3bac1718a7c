// Batched datagram I/O beneath ENet. ENet moves one datagram per system call (sendmsg and
// recvmsg); a server with 64 players at 128 Hz makes about 70 of them a tick, and on a
// virtualised kernel each costs microseconds before any work is done. While a batch is open on
// a socket, what ENet sends on it is queued and leaves in one sendmmsg when the batch closes,
// and what it reads comes from one recvmmsg.
//
// How ENet is reached: this library defines ENet's two socket I/O functions, enet_socket_send
// and enet_socket_receive (datagram_batch.cpp). libenet calls them through its procedure
// linkage table, so the dynamic linker binds its calls to these definitions. Outside an open
// batch they do exactly what ENet's own do. Should a libenet ever bind them internally, its own
// run instead and nothing is batched: Stats() then shows no batched datagrams, which
// test_datagram_batch checks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/uio.h>

namespace howl {

struct DatagramBatchStats {
  uint64_t datagrams_sent = 0;      // queued inside a batch and handed to the kernel
  uint64_t send_calls = 0;          // sendmmsg calls that carried them
  uint64_t send_dropped = 0;        // refused by the kernel (a full send buffer), as UDP loses
  uint64_t datagrams_received = 0;  // read through recvmmsg inside a batch
  uint64_t receive_calls = 0;       // recvmmsg calls, one that found the socket empty included
};

class DatagramBatch {
 public:
  DatagramBatch();
  ~DatagramBatch();
  DatagramBatch(const DatagramBatch&) = delete;
  DatagramBatch& operator=(const DatagramBatch&) = delete;

  // ENet's sends and receives on `socket` on this thread go through the batch until Close.
  void Open(int socket);
  // Sends what was queued. Datagrams read ahead and not taken yet stay for the next Open.
  void Close();
  const DatagramBatchStats& Stats() const { return stats_; }

  // For the ENet entry points: the batch open on this thread for `socket`, or null.
  static DatagramBatch* OpenOn(int socket);
  // Queues one datagram gathered from `count` pieces; returns its length, as a send would.
  int Queue(const sockaddr_in& to, const iovec* pieces, size_t count);
  // The next datagram read ahead (reading a batch when none is left): its length, 0 when the
  // socket is empty, -1 on an error or a datagram longer than `capacity` (as ENet's own). Once a
  // read has emptied the socket, the batch reads no more until it is opened again.
  int Take(sockaddr_in* from, uint8_t* out, size_t capacity);

 private:
  void SendQueued();

  int socket_ = -1;
  // Queued sends: bytes back to back, each datagram's end and address.
  std::vector<uint8_t> send_bytes_;
  std::vector<size_t> send_ends_;
  std::vector<sockaddr_in> send_to_;
  // The system calls' headers, kept so that no call allocates.
  std::vector<mmsghdr> send_messages_, recv_messages_;
  std::vector<iovec> send_pieces_, recv_slots_;
  // Read-ahead datagrams [recv_next_, recv_count_) in fixed slots.
  std::vector<uint8_t> recv_bytes_;
  std::vector<size_t> recv_lengths_;
  std::vector<sockaddr_in> recv_from_;
  std::vector<int> recv_flags_;
  size_t recv_count_ = 0, recv_next_ = 0;
  bool drained_ = false;  // the last read of this batch left the socket empty
  DatagramBatchStats stats_;
};

// Opens `batch` on `socket` for the scope.
class ScopedDatagramBatch {
 public:
  ScopedDatagramBatch(DatagramBatch& batch, int socket) : batch_(batch) { batch_.Open(socket); }
  ~ScopedDatagramBatch() { batch_.Close(); }
  ScopedDatagramBatch(const ScopedDatagramBatch&) = delete;
  ScopedDatagramBatch& operator=(const ScopedDatagramBatch&) = delete;

 private:
  DatagramBatch& batch_;
};

}  // namespace howl
