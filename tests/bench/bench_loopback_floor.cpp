// What the network alone costs a server thread on this host, with no game and no ENet: the
// datagram traffic of `howl-server --tick-rate 128 --snapshot-rate 64` with N players, over
// loopback, through the server's own batched I/O (DatagramBatch: one recvmmsg per 64 datagrams
// read, one sendmmsg per tick) and its wait between ticks (ppoll with a timeout, as RunTickLoop).
//
// Each tick the server thread wakes, reads every waiting datagram and, to the half of the
// players whose snapshot falls on this tick, sends one snapshot-sized datagram. A client thread
// stands in for the players: each sends one input-sized datagram every second tick (howl's
// clients send inputs at 64 Hz from a 128 Hz server) and reads what reached it.
//
// The figure, server_ms_per_tick, is the server thread's CPU time (user and system, from
// CLOCK_THREAD_CPUTIME_ID) per tick, its waits included. With 0 players it is the wait between
// ticks alone, and the empty read that follows it. On loopback the sender's system call
// also delivers into the receiver's socket, so each side pays for what it sends arriving, as in
// the real process. It is the part of the real-process figure of `tests/bench/server_load.py`
// that no change to the game tick can remove; BM_ServerTick is the game's part.
#include <benchmark/benchmark.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "common/net/datagram_batch.hpp"

namespace howl {
namespace {

constexpr int kTickRate = 128;
constexpr long kTick_ns = 1'000'000'000L / kTickRate;
// Sizes seen on the wire in the 64-player run of server_load.py (tcpdump): snapshots 500-600
// bytes, inputs 53-83 bytes.
constexpr size_t kSnapshotBytes = 530;
constexpr size_t kInputBytes = 65;
constexpr double kWarmup_s = 1.0;

int UdpOnLoopback(sockaddr_in* bound) {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  if (fd < 0) return -1;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof(addr);
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    close(fd);
    return -1;
  }
  *bound = addr;
  return fd;
}

double ThreadCpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

timespec Add(timespec t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1'000'000'000L) {
    t.tv_nsec -= 1'000'000'000L;
    ++t.tv_sec;
  }
  return t;
}

long Until_ns(const timespec& t) {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return (t.tv_sec - now.tv_sec) * 1'000'000'000L + (t.tv_nsec - now.tv_nsec);
}

// The players: input datagrams at half the tick rate each, snapshots read and discarded.
void RunClients(const std::vector<int>& sockets, const sockaddr_in& server,
                const std::atomic<bool>& stop) {
  const std::vector<uint8_t> input(kInputBytes, 0x5A);
  std::vector<uint8_t> sink(2048);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (uint64_t tick = 0; !stop.load(std::memory_order_relaxed); ++tick) {
    for (size_t i = 0; i < sockets.size(); ++i) {
      if ((i + tick) % 2 == 0) {
        sendto(sockets[i], input.data(), input.size(), 0,
               reinterpret_cast<const sockaddr*>(&server), sizeof(server));
      }
      while (recv(sockets[i], sink.data(), sink.size(), 0) > 0) {
      }
    }
    next = Add(next, kTick_ns);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  }
}

void BM_LoopbackFloor(benchmark::State& state) {
  const size_t players = static_cast<size_t>(state.range(0));
  sockaddr_in server_addr{}, idle_addr{};
  const int server = UdpOnLoopback(&server_addr);
  // RunTickLoop waits on the LAN discovery socket, which is quiet under load.
  const int idle = UdpOnLoopback(&idle_addr);
  std::vector<int> clients(players, -1);
  std::vector<sockaddr_in> client_addr(players);
  bool ok = server >= 0 && idle >= 0;
  for (size_t i = 0; ok && i < players; ++i) {
    clients[i] = UdpOnLoopback(&client_addr[i]);
    ok = clients[i] >= 0;
  }
  if (!ok) {
    state.SkipWithError("cannot open loopback UDP sockets");
  } else {
    std::atomic<bool> stop{false};
    std::thread client_thread(RunClients, std::cref(clients), std::cref(server_addr),
                              std::cref(stop));
    DatagramBatch batch;
    const std::vector<uint8_t> snapshot(kSnapshotBytes, 0xA5);
    std::vector<uint8_t> in(4096);
    uint64_t tick = 0, received = 0, sent = 0;
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    // One clock read a tick, at its end: the span from one end to the next is the whole tick,
    // its wait included. On a virtual machine each read is a system call (about 1.5 us here).
    double last = ThreadCpu_s();
    const auto one_tick = [&] {
      next = Add(next, kTick_ns);
      for (long left = Until_ns(next); left > 0; left = Until_ns(next)) {
        const timespec wait{0, left};
        pollfd p{idle, POLLIN, 0};
        ppoll(&p, 1, &wait, nullptr);
      }
      batch.Open(server);
      sockaddr_in from{};
      while (batch.Take(&from, in.data(), in.size()) > 0)
        ++received;
      for (size_t i = 0; i < players; ++i) {
        if ((i + tick) % 2 != 0) continue;
        const iovec piece{const_cast<uint8_t*>(snapshot.data()), snapshot.size()};
        batch.Queue(client_addr[i], &piece, 1);
        ++sent;
      }
      batch.Close();
      ++tick;
      const double now = ThreadCpu_s();
      const double spent = now - last;
      last = now;
      return spent;
    };
    for (int i = 0; i < static_cast<int>(kWarmup_s * kTickRate); ++i)
      one_tick();
    const uint64_t received0 = received, sent0 = sent, tick0 = tick;
    double cpu_s = 0.0;
    for (auto _ : state) {
      const double spent = one_tick();
      cpu_s += spent;
      state.SetIterationTime(spent);
    }
    stop = true;
    client_thread.join();
    const double ticks = static_cast<double>(tick - tick0);
    state.counters["server_ms_per_tick"] = cpu_s * 1e3 / ticks;
    state.counters["datagrams_in_per_tick"] = static_cast<double>(received - received0) / ticks;
    state.counters["datagrams_out_per_tick"] = static_cast<double>(sent - sent0) / ticks;
  }
  for (const int fd : clients)
    if (fd >= 0) close(fd);
  if (idle >= 0) close(idle);
  if (server >= 0) close(server);
}
// Paced at 128 Hz: Google Benchmark's default half second of CPU time is about 30 s of wall
// clock here.
BENCHMARK(BM_LoopbackFloor)->Arg(0)->Arg(64)->UseManualTime()->Unit(benchmark::kMicrosecond);

// A system call that does no work (getppid): what entering and leaving the kernel alone costs on
// this host, the unit the floor is made of. Page-table isolation without PCID, or a hypervisor
// that traps the guest's interrupt flag, multiply it; compare hosts by it before comparing their
// real-process figures.
void BM_SystemCall(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(syscall(SYS_getppid));
}
BENCHMARK(BM_SystemCall)->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace howl
