"""howl-netsim: first as a plain UDP proxy in front of a Python echo server (delay, loss,
duplication, reordering, queue bound, one upstream address per client, exit counters, same seed
same decisions), then between howl-server and four howl-bots over a bad network."""

import json
import os
import signal
import socket
import statistics
import struct
import threading
import time

import howl_testlib
from howl_testlib import Process, check, parse_args, run_bots, start_server

args = parse_args()
NETSIM = os.path.join(args.bin_dir, "howl-netsim")
# A ping: sequence number, then padding so the byte counters are not trivially small.
PING = struct.Struct("!I28x")
BUFFER_BYTES = 4 * 1024 * 1024


def udp_socket():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, BUFFER_BYTES)
    s.bind(("127.0.0.1", 0))
    return s


class EchoServer:
    """Sends every datagram back to its sender; counts what it saw, per source address."""

    def __init__(self):
        self.sock = udp_socket()
        self.sock.settimeout(0.1)
        self.port = self.sock.getsockname()[1]
        self.received = 0
        self.sources = set()
        self.seqs = []  # arrival order, as sent by netsim's up direction
        self._stop = False
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        while not self._stop:
            try:
                data, addr = self.sock.recvfrom(65536)
            except socket.timeout:
                continue
            self.received += 1
            self.sources.add(addr)
            self.seqs.append(PING.unpack(data)[0])
            self.sock.sendto(data, addr)

    def close(self):
        self._stop = True
        self._thread.join(timeout=2)
        self.sock.close()


class Collector:
    """Receives on a client socket in the background: arrival order and arrival times."""

    def __init__(self, sock):
        self.sock = sock
        self.sock.settimeout(0.1)
        self.arrivals = []  # (seq, monotonic time)
        self._stop = False
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        while not self._stop:
            try:
                data, _ = self.sock.recvfrom(65536)
            except socket.timeout:
                continue
            self.arrivals.append((PING.unpack(data)[0], time.monotonic()))

    def close(self):
        self._stop = True
        self._thread.join(timeout=2)


def start_netsim(forward_port, *flags):
    return howl_testlib.start_netsim(args.bin_dir, forward_port, *flags)


def stop_netsim(proc):
    proc.proc.send_signal(signal.SIGTERM)
    rc = proc.wait(timeout=5)
    check(rc == 0, f"netsim exited 0 on SIGTERM (got {rc})")
    stats = json.loads(proc.stdout().strip().splitlines()[-1])
    for name in ("up", "down"):
        d = stats[name]
        check(d["received"] + d["duplicated"] == d["forwarded"] + d["dropped_loss"] +
              d["dropped_queue"] + d["dropped_error"] + d["in_flight"],
              f"{name}: every datagram is accounted for ({d})")
    return stats


def send_pings(sock, port, count, burst=20, pause=0.01):
    """Sends pings 0..count-1, in bursts so no socket buffer overflows."""
    sent_at = {}
    for seq in range(count):
        sent_at[seq] = time.monotonic()
        sock.sendto(PING.pack(seq), ("127.0.0.1", port))
        if seq % burst == burst - 1:
            time.sleep(pause)
    return sent_at


def check_counters_match(stats, sent, echoed, client_received):
    """The exit counters against what the sender, the echo server and the receiver saw."""
    up, down = stats["up"], stats["down"]
    check(up["received"] == sent, f"up.received {up['received']} == {sent} sent")
    check(up["bytes"] == sent * PING.size, f"up.bytes {up['bytes']} == {sent * PING.size}")
    check(up["forwarded"] == echoed,
          f"up.forwarded {up['forwarded']} == {echoed} seen by the echo server")
    check(down["received"] == echoed, f"down.received {down['received']} == {echoed} echoed")
    check(down["forwarded"] == client_received,
          f"down.forwarded {down['forwarded']} == {client_received} seen by the clients")


def test_delay_and_clients(echo):
    """--latency 40 each way: about 80 ms round trip; two clients get two upstream addresses."""
    proc, port = start_netsim(echo.port, "--latency", "40", "--jitter", "0")
    try:
        sources_before = set(echo.sources)
        socks = [udp_socket(), udp_socket()]
        rtts = []
        for seq in range(30):
            s = socks[seq % 2]
            s.settimeout(1.0)
            t0 = time.monotonic()
            s.sendto(PING.pack(seq), ("127.0.0.1", port))
            data, _ = s.recvfrom(65536)
            rtts.append((time.monotonic() - t0) * 1000.0)
            check(PING.unpack(data)[0] == seq, f"ping {seq} came back")
        stats = stop_netsim(proc)
    finally:
        proc.kill()
    median = statistics.median(rtts)
    print(f"rtt ms over {len(rtts)} pings: min {min(rtts):.1f} median {median:.1f} "
          f"max {max(rtts):.1f}")
    # netsim never sends early, so no round trip beats 2 x 40 ms. Lateness is mostly the
    # scheduler (of netsim and of this script) on a loaded machine and only ever adds, so the
    # lower quartile is the measure of what netsim applied.
    quartile = statistics.quantiles(rtts, n=4)[0]
    check(min(rtts) >= 79.9, f"no round trip under 80 ms (min {min(rtts):.1f})")
    check(abs(quartile - 80.0) <= 15.0,
          f"lower-quartile round trip {quartile:.1f} ms is 80 +- 15 ms")
    new_sources = echo.sources - sources_before
    check(len(new_sources) == 2, f"the echo server saw two upstream addresses ({new_sources})")
    check(stats["clients_seen"] == 2, f"netsim saw 2 clients ({stats['clients_seen']})")
    for name in ("up", "down"):
        d = stats[name]
        check(d["forwarded"] == 30, f"{name}: 30 forwarded")
        check(39.99 <= d["mean_delay_ms"] <= 60.0,
              f"{name}: mean applied delay {d['mean_delay_ms']:.2f} ms is about 40 ms")
    for s in socks:
        s.close()


def run_loss(echo, seed):
    """2000 pings through --loss 30 each way; returns (received seqs, netsim stats)."""
    proc, port = start_netsim(echo.port, "--latency", "5", "--loss", "30", "--seed", str(seed))
    try:
        base = echo.received
        sock = udp_socket()
        collector = Collector(sock)
        send_pings(sock, port, 2000)
        time.sleep(0.3)
        collector.close()
        stats = stop_netsim(proc)
    finally:
        proc.kill()
    sock.close()
    seqs = [seq for seq, _ in collector.arrivals]
    check_counters_match(stats, 2000, echo.received - base, len(seqs))
    return seqs, stats


def test_loss(echo):
    seqs, stats = run_loss(echo, 7)
    rate = len(set(seqs)) / 2000
    print(f"echo success rate {rate:.3f}")
    check(abs(rate - 0.49) <= 0.05, f"echo success rate {rate:.3f} is 0.7^2 = 0.49 +- 0.05")
    for name in ("up", "down"):
        d = stats[name]
        loss = d["dropped_loss"] / d["received"]
        check(abs(loss - 0.30) <= 0.05, f"{name}: loss {loss:.3f} is 0.30 +- 0.05")
    again, stats_again = run_loss(echo, 7)
    check(again == seqs, "the same seed and input give the same pings through")
    check(stats_again["up"]["dropped_loss"] == stats["up"]["dropped_loss"] and
          stats_again["down"]["dropped_loss"] == stats["down"]["dropped_loss"],
          "the same seed gives the same loss counters")


def test_dup(echo):
    proc, port = start_netsim(echo.port, "--latency", "5", "--dup", "50", "--seed", "3")
    try:
        base = echo.received
        sock = udp_socket()
        collector = Collector(sock)
        send_pings(sock, port, 400)
        time.sleep(0.3)
        collector.close()
        stats = stop_netsim(proc)
    finally:
        proc.kill()
    sock.close()
    seqs = [seq for seq, _ in collector.arrivals]
    check_counters_match(stats, 400, echo.received - base, len(seqs))
    dups = len(seqs) - len(set(seqs))
    print(f"400 pings, {len(seqs)} replies, {dups} duplicates")
    check(len(set(seqs)) == 400, "every ping came back at least once")
    check(dups > 0, "some pings came back more than once")
    for name in ("up", "down"):
        d = stats[name]
        share = d["duplicated"] / d["received"]
        check(abs(share - 0.5) <= 0.1, f"{name}: duplicated share {share:.3f} is 0.5 +- 0.1")
    check(len(seqs) == 400 + stats["up"]["duplicated"] + stats["down"]["duplicated"],
          "replies == 400 + extra copies upstream + extra copies downstream")


def test_reorder(echo):
    proc, port = start_netsim(echo.port, "--latency", "10", "--reorder", "20", "--seed", "5")
    try:
        base = len(echo.seqs)
        sock = udp_socket()
        collector = Collector(sock)
        send_pings(sock, port, 400, burst=1, pause=0.002)
        time.sleep(0.3)
        collector.close()
        stats = stop_netsim(proc)
    finally:
        proc.kill()
    sock.close()

    def late(order):
        """How many arrived after a ping that was sent later."""
        count, highest = 0, -1
        for seq in order:
            if seq < highest:
                count += 1
            highest = max(highest, seq)
        return count

    up_late = late(echo.seqs[base:])
    both_late = late([seq for seq, _ in collector.arrivals])
    print(f"reordered: up {stats['up']['reordered']} down {stats['down']['reordered']}; "
          f"seen late at the echo server {up_late}, at the client {both_late}")
    check(len(collector.arrivals) == 400, "all 400 pings came back")
    check(up_late > 0 and both_late > 0, "some pings arrived after their successors")
    check(up_late <= stats["up"]["reordered"],
          "no more late arrivals upstream than datagrams held back")
    for name in ("up", "down"):
        share = stats[name]["reordered"] / 400
        check(abs(share - 0.2) <= 0.07, f"{name}: held back {share:.3f} is 0.2 +- 0.07")


def test_queue_bound(echo):
    proc, port = start_netsim(echo.port, "--latency", "300", "--max-queue", "50")
    try:
        sock = udp_socket()
        send_pings(sock, port, 200, burst=200)
        time.sleep(0.1)
        stats = stop_netsim(proc)
    finally:
        proc.kill()
    sock.close()
    up = stats["up"]
    print(f"queue bound: {up}")
    check(up["received"] == 200, "netsim received the burst of 200")
    check(up["dropped_queue"] == 150 and up["in_flight"] == 50,
          "50 held in flight, 150 dropped by the queue bound")


def test_flags():
    for flags in (["--loss", "101"], ["--latency", "-1"], ["--dup", "-5"], ["--jitter", "x"]):
        p = Process([NETSIM, "--listen", "0", "--forward", "127.0.0.1:1", *flags],
                    "netsim")
        rc = p.wait(timeout=5)
        check(rc != 0 and p.stderr().strip() != "", f"{flags} refused with a message (rc {rc})")
    p = Process([NETSIM, "--listen", "0", "--forward", "nohost"], "netsim")
    check(p.wait(timeout=5) != 0 and "HOST:PORT" in p.stderr(), "--forward without a port refused")
    t0 = time.monotonic()
    p = Process([NETSIM, "--listen", "0", "--forward", "127.0.0.1:1",
                 "--duration", "0.5"], "netsim")
    rc = p.wait(timeout=5)
    took = time.monotonic() - t0
    stats = json.loads(p.stdout().strip().splitlines()[-1])
    check(rc == 0 and 0.5 <= took <= 2.0 and stats["up"]["received"] == 0,
          f"--duration 0.5 exits 0 with its counters after {took:.2f} s")


def test_game_over_bad_network():
    server = start_server(args.bin_dir)
    server_port = server.port
    proc = None
    try:
        proc, port = start_netsim(server_port, "--latency", "75", "--jitter", "30", "--loss", "5",
                                  "--dup", "1", "--reorder", "1", "--seed", "11")
        rc, report, bots = run_bots(args.bin_dir, port, 4, 12, "--seed", "3", "--bot-skill", "1")
        print(bots.stderr()[-1500:])
        stats = stop_netsim(proc)
        print("netsim:", json.dumps(stats))
        check(report is not None, "bots printed a JSON report")
        check(rc == 0, f"howl-bot exited 0 (got {rc})")
        check(len(report["bots"]) == 4, "four bots in the report")
        for b in report["bots"]:
            check(b["connected"], f"{b['name']} stayed connected")
            check(b["rtt_ms"] >= 130, f"{b['name']} rtt {b['rtt_ms']} ms is about 150 or more")
        total = report["totals"]["score"]
        check(total >= 1, f"at least one point scored (total {total})")
        check(stats["clients_seen"] == 4, f"netsim saw 4 clients ({stats['clients_seen']})")
        for name in ("up", "down"):
            d = stats[name]
            loss = d["dropped_loss"] / max(d["received"], 1)
            check(d["received"] > 1000 and 0.03 <= loss <= 0.07,
                  f"{name}: {d['received']} datagrams, loss {loss:.3f}")
            check(60.0 <= d["mean_delay_ms"] <= 90.0,
                  f"{name}: mean delay {d['mean_delay_ms']:.1f} ms is about 75")
        server.proc.send_signal(signal.SIGTERM)
        check(server.wait(timeout=5) == 0, "server exited 0 on SIGTERM")
    finally:
        if proc is not None:
            proc.kill()
        server.kill()


start = time.monotonic()
test_flags()
echo = EchoServer()
try:
    test_delay_and_clients(echo)
    test_loss(echo)
    test_dup(echo)
    test_reorder(echo)
    test_queue_bound(echo)
finally:
    echo.close()
test_game_over_bad_network()
print(f"netsim test took {time.monotonic() - start:.1f} s")
