// howl-netsim: a UDP proxy that puts a bad network between real clients and a real server.
// Each client address gets its own upstream socket, so the server sees one address per client;
// both directions get the same one-way latency, jitter, loss, duplication and reordering.
// Single thread: POSIX sockets, poll(), and a delay line per direction.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/core/flag_parse.hpp"
#include "link.hpp"

namespace {

using howl::netsim::Clock;
using howl::netsim::Link;
using howl::netsim::LinkStats;
using howl::netsim::Pending;

// A mapping unused this long in both directions is closed, as a NAT would.
constexpr std::chrono::seconds kClientIdleTimeout{30};
// Largest datagram relayed; UDP's own limit is just under this.
constexpr size_t kMaxDatagram = 64 * 1024;
// Datagrams read from one socket per wake, so a flood cannot delay packets that are due.
constexpr int kMaxReadsPerWake = 256;
// Longest sleep, so a signal that lands just before poll() is noticed promptly, milliseconds.
constexpr int kMaxPollMs = 100;
// Upper bound for the millisecond and second flags, one day: only there to reject nonsense.
constexpr double kMaxFlagMs = 86400.0 * 1000.0;
constexpr double kMaxFlagSeconds = 86400.0;
// Kernel buffer asked for on every socket, bytes; bursts must not be lost before we see them.
constexpr int kSocketBufferBytes = 4 * 1024 * 1024;

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) {
  g_stop = 1;
}

struct Client {
  sockaddr_storage addr{};  // the client's address, as seen on the listening socket
  socklen_t addr_len = 0;
  int upstream_fd = -1;  // connected to --forward
  Clock::time_point last_active;
  size_t in_flight = 0;  // datagrams of this client in either delay line; blocks expiry
};

// The address bytes and port, so equal addresses make equal keys whatever the padding holds.
std::string AddressKey(const sockaddr_storage& addr) {
  std::string key(1, static_cast<char>(addr.ss_family));
  if (addr.ss_family == AF_INET) {
    const auto& a = reinterpret_cast<const sockaddr_in&>(addr);
    key.append(reinterpret_cast<const char*>(&a.sin_addr), sizeof a.sin_addr);
    key.append(reinterpret_cast<const char*>(&a.sin_port), sizeof a.sin_port);
  } else if (addr.ss_family == AF_INET6) {
    const auto& a = reinterpret_cast<const sockaddr_in6&>(addr);
    key.append(reinterpret_cast<const char*>(&a.sin6_addr), sizeof a.sin6_addr);
    key.append(reinterpret_cast<const char*>(&a.sin6_port), sizeof a.sin6_port);
  }
  return key;
}

bool Resolve(const std::string& host, const std::string& port, bool passive, sockaddr_storage* out,
             socklen_t* out_len, std::string* error) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_flags = passive ? AI_PASSIVE : 0;
  addrinfo* result = nullptr;
  const int rc = getaddrinfo(host.c_str(), port.c_str(), &hints, &result);
  if (rc != 0 || result == nullptr) {
    *error = "cannot resolve " + host + ":" + port + ": " + gai_strerror(rc);
    return false;
  }
  std::memcpy(out, result->ai_addr, result->ai_addrlen);
  *out_len = result->ai_addrlen;
  freeaddrinfo(result);
  return true;
}

// Splits HOST:PORT, allowing [v6]:PORT.
bool SplitHostPort(const std::string& text, std::string* host, std::string* port) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) return false;
  *host = text.substr(0, colon);
  *port = text.substr(colon + 1);
  if (host->size() >= 2 && host->front() == '[' && host->back() == ']') {
    *host = host->substr(1, host->size() - 2);
  }
  return true;
}

int OpenSocket(int family) {
  const int fd = socket(family, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  const int size = kSocketBufferBytes;
  // Best effort: the kernel caps these at rmem_max/wmem_max.
  setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
  setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &size, sizeof size);
  return fd;
}

void PrintStats(const char* name, const LinkStats& s, size_t in_flight) {
  std::printf(
      "\"%s\":{\"received\":%llu,\"forwarded\":%llu,\"dropped_loss\":%llu,\"duplicated\":%llu,"
      "\"reordered\":%llu,\"dropped_queue\":%llu,\"dropped_error\":%llu,\"in_flight\":%zu,"
      "\"bytes\":%llu,\"bytes_forwarded\":%llu,\"mean_delay_ms\":%.3f}",
      name, static_cast<unsigned long long>(s.received),
      static_cast<unsigned long long>(s.forwarded), static_cast<unsigned long long>(s.dropped_loss),
      static_cast<unsigned long long>(s.duplicated), static_cast<unsigned long long>(s.reordered),
      static_cast<unsigned long long>(s.dropped_queue),
      static_cast<unsigned long long>(s.dropped_error), in_flight,
      static_cast<unsigned long long>(s.bytes), static_cast<unsigned long long>(s.bytes_forwarded),
      s.MeanDelayMs());
}

}  // namespace

int main(int argc, char** argv) {
  int listen_port = 0;
  std::string forward;
  std::string bind_host = "127.0.0.1";
  howl::netsim::Impairment impairment;
  uint32_t seed = 1;
  double duration_s = 0.0;

  CLI::App app{"howl-netsim: UDP proxy with latency, jitter, loss, duplication and reordering"};
  app.add_option("--listen", listen_port, "UDP port clients send to")
      ->required()
      ->check(CLI::Range(0, 65535));
  app.add_option("--forward", forward, "server address HOST:PORT")->required();
  app.add_option("--bind", bind_host, "address the listening socket binds");
  app.add_option("--latency", impairment.latency_ms, "one-way delay each way, milliseconds")
      ->check(CLI::Range(0.0, kMaxFlagMs));
  app.add_option("--jitter", impairment.jitter_ms,
                 "one-way delay varies by +- uniform(this), milliseconds")
      ->check(CLI::Range(0.0, kMaxFlagMs));
  app.add_option("--loss", impairment.loss_pct, "datagrams dropped each way, percent")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--loss-after", impairment.loss_after_s,
                 "seconds of no loss first (connections are set up, then the link degrades)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--dup", impairment.dup_pct, "datagrams sent twice each way, percent")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--reorder", impairment.reorder_pct,
                 "datagrams held back 10-40 ms (or the jitter) behind their successors, percent")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--seed", seed, "random seed; equal seeds and inputs give equal decisions");
  app.add_option("--duration", duration_s, "seconds to run, then exit (0: until a signal)")
      ->check(CLI::Range(0.0, kMaxFlagSeconds));
  app.add_option("--max-queue", impairment.max_queue,
                 "datagrams in flight per direction; more are dropped")
      ->check(CLI::Range(size_t{1}, size_t{10000000}));
  if (const auto exit_code = howl::ParseFlags(app, argc, argv)) return *exit_code;

  std::string error;
  std::string forward_host, forward_port;
  if (!SplitHostPort(forward, &forward_host, &forward_port)) {
    std::fprintf(stderr, "howl-netsim: --forward must be HOST:PORT, got '%s'\n", forward.c_str());
    return 2;
  }
  sockaddr_storage forward_addr{}, listen_addr{};
  socklen_t forward_len = 0, listen_len = 0;
  if (!Resolve(forward_host, forward_port, false, &forward_addr, &forward_len, &error) ||
      !Resolve(bind_host, std::to_string(listen_port), true, &listen_addr, &listen_len, &error)) {
    std::fprintf(stderr, "howl-netsim: %s\n", error.c_str());
    return 2;
  }

  const int listen_fd = OpenSocket(listen_addr.ss_family);
  if (listen_fd < 0 ||
      bind(listen_fd, reinterpret_cast<const sockaddr*>(&listen_addr), listen_len) != 0) {
    std::fprintf(stderr, "howl-netsim: cannot bind %s:%d: %s\n", bind_host.c_str(), listen_port,
                 std::strerror(errno));
    return 1;
  }
  if (listen_port == 0) {
    // The OS picked the port: the log line below names it for whoever started us.
    sockaddr_storage bound{};
    socklen_t bound_len = sizeof bound;
    if (getsockname(listen_fd, reinterpret_cast<sockaddr*>(&bound), &bound_len) == 0) {
      listen_port = ntohs(bound.ss_family == AF_INET6
                              ? reinterpret_cast<const sockaddr_in6*>(&bound)->sin6_port
                              : reinterpret_cast<const sockaddr_in*>(&bound)->sin_port);
    }
  }

  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);  // no SA_RESTART: poll() returns EINTR at once
  sigaction(SIGTERM, &action, nullptr);

  // Separate generators, so one direction's decisions do not depend on how the two interleave.
  Link up(impairment, seed);
  Link down(impairment, seed ^ 0x9e3779b9u);
  std::unordered_map<uint64_t, Client> clients;
  std::map<std::string, uint64_t> client_by_key;
  std::unordered_map<int, uint64_t> client_by_fd;
  uint64_t next_client_id = 1;
  uint64_t clients_seen = 0;
  uint64_t clients_expired = 0;

  std::fprintf(stderr, "howl-netsim: listening on %s:%d, forwarding to %s\n", bind_host.c_str(),
               listen_port, forward.c_str());

  const Clock::time_point start = Clock::now();
  const bool timed = duration_s > 0.0;
  const Clock::time_point end = start + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(duration_s));
  Clock::time_point next_expiry_check = start + std::chrono::seconds(1);
  std::vector<uint8_t> buffer(kMaxDatagram);
  std::vector<pollfd> fds;

  // Hands every due datagram of one direction to its socket.
  auto send_due = [&](Link& link, bool upward, Clock::time_point now) {
    while (!link.Empty() && link.NextDue() <= now) {
      Pending p = link.PopDue();
      Client& c = clients.at(p.client_id);
      c.in_flight--;
      const ssize_t sent = upward ? send(c.upstream_fd, p.data.data(), p.data.size(), 0)
                                  : sendto(listen_fd, p.data.data(), p.data.size(), 0,
                                           reinterpret_cast<const sockaddr*>(&c.addr), c.addr_len);
      if (sent == static_cast<ssize_t>(p.data.size())) {
        link.RecordSent(now, p);
      } else {
        link.RecordError();
      }
    }
  };

  while (!g_stop) {
    Clock::time_point now = Clock::now();
    if (timed && now >= end) break;
    send_due(up, true, now);
    send_due(down, false, now);

    if (now >= next_expiry_check) {
      next_expiry_check = now + std::chrono::seconds(1);
      for (auto it = clients.begin(); it != clients.end();) {
        Client& c = it->second;
        if (c.in_flight == 0 && now - c.last_active > kClientIdleTimeout) {
          client_by_fd.erase(c.upstream_fd);
          client_by_key.erase(AddressKey(c.addr));
          close(c.upstream_fd);
          it = clients.erase(it);
          clients_expired++;
        } else {
          ++it;
        }
      }
    }

    // Sleep until the next due datagram, rounded up to whole milliseconds so poll() never
    // wakes early; under a millisecond away, do not sleep at all.
    Clock::time_point wake = now + std::chrono::milliseconds(kMaxPollMs);
    if (!up.Empty()) wake = std::min(wake, up.NextDue());
    if (!down.Empty()) wake = std::min(wake, down.NextDue());
    if (timed) wake = std::min(wake, end);
    const auto wait_us = std::chrono::duration_cast<std::chrono::microseconds>(wake - now).count();
    const int timeout_ms = wait_us < 1000 ? 0 : static_cast<int>((wait_us + 999) / 1000);

    fds.clear();
    fds.push_back({listen_fd, POLLIN, 0});
    for (const auto& [id, c] : clients)
      fds.push_back({c.upstream_fd, POLLIN, 0});
    const int ready = poll(fds.data(), fds.size(), timeout_ms);
    if (ready < 0) {
      if (errno == EINTR) continue;
      std::fprintf(stderr, "howl-netsim: poll: %s\n", std::strerror(errno));
      break;
    }
    if (ready == 0) continue;
    now = Clock::now();

    if (fds[0].revents & (POLLIN | POLLERR)) {
      for (int i = 0; i < kMaxReadsPerWake; ++i) {
        sockaddr_storage from{};
        socklen_t from_len = sizeof from;
        const ssize_t n = recvfrom(listen_fd, buffer.data(), buffer.size(), 0,
                                   reinterpret_cast<sockaddr*>(&from), &from_len);
        if (n < 0) {
          if (errno == EAGAIN || errno == EWOULDBLOCK) break;
          continue;  // an ICMP error reported for an earlier send; keep reading
        }
        const std::string key = AddressKey(from);
        auto found = client_by_key.find(key);
        if (found == client_by_key.end()) {
          const int fd = OpenSocket(forward_addr.ss_family);
          if (fd < 0 ||
              connect(fd, reinterpret_cast<const sockaddr*>(&forward_addr), forward_len) != 0) {
            std::fprintf(stderr, "howl-netsim: no upstream socket for a new client: %s\n",
                         std::strerror(errno));
            if (fd >= 0) close(fd);
            up.RecordRefused(static_cast<size_t>(n));
            continue;
          }
          Client c;
          c.addr = from;
          c.addr_len = from_len;
          c.upstream_fd = fd;
          const uint64_t id = next_client_id++;
          clients.emplace(id, c);
          client_by_fd.emplace(fd, id);
          found = client_by_key.emplace(key, id).first;
          clients_seen++;
        }
        Client& c = clients.at(found->second);
        c.last_active = now;
        c.in_flight += up.Push(now, found->second, buffer.data(), static_cast<size_t>(n));
      }
    }
    for (size_t f = 1; f < fds.size(); ++f) {
      if (!(fds[f].revents & (POLLIN | POLLERR))) continue;
      const uint64_t id = client_by_fd.at(fds[f].fd);
      Client& c = clients.at(id);
      for (int i = 0; i < kMaxReadsPerWake; ++i) {
        // A connected socket only delivers datagrams from --forward.
        const ssize_t n = recv(c.upstream_fd, buffer.data(), buffer.size(), 0);
        if (n < 0) {
          if (errno == EAGAIN || errno == EWOULDBLOCK) break;
          continue;  // ECONNREFUSED and the like report an earlier send; keep reading
        }
        c.last_active = now;
        c.in_flight += down.Push(now, id, buffer.data(), static_cast<size_t>(n));
      }
    }
  }

  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  const LinkStats& u = up.Stats();
  const LinkStats& d = down.Stats();
  const uint64_t forwarded = u.forwarded + d.forwarded;
  const double mean_delay_ms =
      forwarded > 0 ? (u.delay_ms_sum + d.delay_ms_sum) / static_cast<double>(forwarded) : 0.0;
  std::printf("{");
  PrintStats("up", u, up.InFlight());
  std::printf(",");
  PrintStats("down", d, down.InFlight());
  std::printf(
      ",\"clients_seen\":%llu,\"clients_expired\":%llu,\"mean_delay_ms\":%.3f,"
      "\"elapsed_s\":%.3f,\"seed\":%u}\n",
      static_cast<unsigned long long>(clients_seen),
      static_cast<unsigned long long>(clients_expired), mean_delay_ms, elapsed_s, seed);
  std::fflush(stdout);

  for (const auto& [id, c] : clients)
    close(c.upstream_fd);
  close(listen_fd);
  return 0;
}
