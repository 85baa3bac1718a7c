"""Server CPU per tick under load, from real processes: howl-server at 128 Hz with 64 Hz
snapshots and 64 howl-bots in two processes of 32 over loopback. The server's CPU (user + system,
from /proc) is read when every bot has joined and again --seconds later, before the bots are told
to leave, so start-up and the quiet server before and after do not count.

  python3 tests/bench/server_load.py --bin-dir build/bin --source-dir . [--seconds 30]
      [--profile] [--floor [--floor-min-time S]] [--runs N]

--profile also records the server with perf (Debian package linux-perf) over the measured
window and prints its CPU by stage of the tick: each sample goes to the first stage, in the
order below, that one of its frames belongs to. perf's own overhead raises the CPU figure of
that run by roughly a tenth.

--floor then runs howl-bench's BM_LoopbackFloor/64 (the same datagrams and waits with no game and
no ENet, bench_loopback_floor.cpp) and prints what this host's network alone costs a server thread
beside the figure above, and the part of it that is howl's own, with what one system call costs
this host (BM_SystemCall). Only for the default 64 players at 128 Hz with 64 Hz snapshots, the
traffic that benchmark reproduces.

--floor-min-time S sets how long that benchmark runs (default 0.5 s of the server thread's CPU).

--runs N repeats the whole measurement N times, a fresh server and bots each time, and ends with
the median, least and greatest of each figure.
"""

import argparse
import json
import os
import re
import collections
import signal
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "integration"))
from howl_testlib import start_server  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--bin-dir", required=True)
parser.add_argument("--source-dir", default=".")
parser.add_argument("--seconds", type=float, default=30.0)
parser.add_argument("--players", type=int, default=64)
parser.add_argument("--tick-rate", type=int, default=128)
parser.add_argument("--snapshot-rate", type=int, default=64)
parser.add_argument("--profile", action="store_true")
parser.add_argument("--floor", action="store_true")
parser.add_argument("--runs", type=int, default=1)
# Google Benchmark's --benchmark_min_time for the floor, in seconds of the server thread's CPU:
# at about 0.15 ms a tick its default of 0.5 s is some 3,000 ticks, 25-40 s of wall clock.
parser.add_argument("--floor-min-time", type=float, default=0.5)
args = parser.parse_args()
if args.runs < 1:
    sys.exit("--runs must be at least 1")
if not args.floor_min_time > 0:
    sys.exit("--floor-min-time must be above 0")
if args.floor and (args.players, args.tick_rate, args.snapshot_rate) != (64, 128, 64):
    sys.exit("--floor measures the traffic of 64 players at 128 Hz with 64 Hz snapshots only")

# (stage, a substring of a frame that puts a sample there), checked in order.
STAGES = [
    ("movement (RunInputs)", "howl::Server::RunInputs"),
    ("snapshots (SendSnapshots)", "howl::Server::SendSnapshots"),
    # On loopback the sender's system call also runs the receive path into the bots' sockets,
    # work a real network leaves to the clients' machines.
    ("loopback delivery into the bots' sockets", "process_backlog"),
    ("sending: sendmmsg", "DatagramBatch::SendQueued"),
    ("decoding input (HandleReceive)", "howl::Server::HandleReceive"),
    ("receiving: recvmmsg and ENet", "EnetServer::Receive"),
    ("rest of the tick", "howl::Server::Tick"),
    ("waiting between ticks", "howl::RunTickLoop"),
]


def print_profile(data):
    script = subprocess.run(["perf", "script", "-i", data], check=True, capture_output=True,
                            text=True).stdout
    stages, leaves = collections.Counter(), collections.Counter()
    total = 0
    for sample in script.split("\n\n"):
        frames = [line.strip().split(" ", 1)[1].rsplit(" (", 1)[0].split("+0x")[0]
                  for line in sample.splitlines()[1:] if " " in line.strip()]
        if not frames:
            continue
        total += 1
        leaves[frames[0]] += 1
        stage = next((name for name, key in STAGES if any(key in f for f in frames)), "other")
        stages[stage] += 1
    print(f"profile: {total} samples")
    for name, n in stages.most_common():
        print(f"  {100 * n / total:5.1f}% {name}")
    print("  functions by self time:")
    for name, n in leaves.most_common(15):
        print(f"  {100 * n / total:5.1f}% {name[:100]}")

CLOCK_TICKS = os.sysconf("SC_CLK_TCK")


def cpu_seconds(pid):
    """(user, system) CPU seconds of a process so far."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return int(fields[11]) / CLOCK_TICKS, int(fields[12]) / CLOCK_TICKS  # utime, stime


def joined(server):
    return len(re.findall(r" join id=", server.stdout())) - len(
        re.findall(r" leave id=", server.stdout()))


def measure():
    """One load run: prints its figures and returns (server ms a tick, floor ms or None)."""
    server = start_server(args.bin_dir, "--tick-rate", str(args.tick_rate), "--snapshot-rate",
                          str(args.snapshot_rate), "--max-players", str(args.players),
                          "--max-per-address", "0")
    port = server.port
    bots = []
    try:
        half = args.players // 2
        for i, count in enumerate((half, args.players - half)):
            bots.append(subprocess.Popen(
                [os.path.join(args.bin_dir, "howl-bot"), "--connect", f"127.0.0.1:{port}",
                 "--count", str(count), "--duration", str(args.seconds + 60), "--quiet", "--seed",
                 str(i + 1), "--bot-skill", "1"],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        deadline = time.monotonic() + 30
        while joined(server) < args.players:
            if time.monotonic() > deadline:
                sys.exit(f"only {joined(server)} of {args.players} bots joined")
            time.sleep(0.1)
        profile_dir = tempfile.TemporaryDirectory() if args.profile else None
        perf = None
        if profile_dir:
            perf = subprocess.Popen(
                ["perf", "record", "-q", "-F", "2000", "--call-graph", "dwarf,16384", "-p",
                 str(server.proc.pid), "-o", os.path.join(profile_dir.name, "perf.data"), "--",
                 "sleep", str(args.seconds)], stdout=subprocess.DEVNULL)
        cpu0, t0 = cpu_seconds(server.proc.pid), time.monotonic()
        time.sleep(args.seconds)
        cpu1, t1 = cpu_seconds(server.proc.pid), time.monotonic()
        still = joined(server)
        ticks = (t1 - t0) * args.tick_rate
        user, system = cpu1[0] - cpu0[0], cpu1[1] - cpu0[1]
        # The system share is the kernel's: the datagrams' way through the network stack (loopback
        # delivery into the bots' sockets included) and the sleep between ticks.
        server_ms = (user + system) * 1000 / ticks
        print(f"{args.players} bots, {args.tick_rate} Hz ticks, {args.snapshot_rate} Hz snapshots: "
              f"server CPU {user + system:.2f} s over {t1 - t0:.1f} s ({ticks:.0f} ticks) = "
              f"{server_ms:.3f} ms a tick (user {user * 1000 / ticks:.3f}, "
              f"system {system * 1000 / ticks:.3f}); {still} players at the end")
        if perf:
            perf.wait(timeout=60)
        # The bots leave on SIGTERM as at the end of --duration, which only bounds a stray run.
        for b in bots:
            b.send_signal(signal.SIGTERM)
        for b in bots:
            b.wait(timeout=60)
        if still < args.players:
            sys.exit(f"only {still} of {args.players} players were still playing at the end")
        if profile_dir:
            print_profile(os.path.join(profile_dir.name, "perf.data"))
        # The stats line the server logs on SIGTERM: how many datagrams each system call moved.
        server.proc.send_signal(signal.SIGTERM)
        server.wait(timeout=10)
        stats = re.search(r"datagrams_out=(\d+) send_calls=(\d+) datagrams_in=(\d+) "
                          r"receive_calls=(\d+)", server.stdout())
        sizes = re.search(r"snapshots=(\d+) full_snapshots=\d+ snapshot_payload_bytes=(\d+) "
                          r"snapshot_history_bytes=(\d+)", server.stdout())
        if not (stats and sizes):
            sys.exit("the server's stats line is missing or changed its form")
        count, payload, history = (int(v) for v in sizes.groups())
        print(f"snapshots {count}: {payload / max(count, 1):.0f} bytes each, of which "
              f"{history / max(count, 1):.0f} the history")
        out, sends, into, receives = (int(v) for v in stats.groups())
        print(f"over the server's life, joins included: datagrams out {out} in {sends} "
              f"sendmmsg calls ({out / max(sends, 1):.1f} a call), in {into} in {receives} "
              f"recvmmsg calls ({into / max(receives, 1):.1f} a call)")
        # With the server stopped, so the two do not share the machine.
        floor_ms = None
        if args.floor:
            bench = subprocess.run(
                [os.path.join(args.bin_dir, "howl-bench"),
                 "--benchmark_filter=BM_LoopbackFloor/64/|BM_SystemCall",
                 "--benchmark_format=json", f"--benchmark_min_time={args.floor_min_time}"],
                check=True, capture_output=True, text=True).stdout
            results = {b["name"].split("/")[0]: b for b in json.loads(bench)["benchmarks"]}
            floor_ms = results["BM_LoopbackFloor"]["server_ms_per_tick"]
            print(f"network floor (BM_LoopbackFloor/64): {floor_ms:.3f} ms a tick; the server's "
                  f"own work above it: {server_ms - floor_ms:.3f} ms a tick; a system call costs "
                  f"{results['BM_SystemCall']['cpu_time']:.0f} ns here (BM_SystemCall)")
        return server_ms, floor_ms
    finally:
        for b in bots:
            if b.poll() is None:
                b.kill()
        server.kill()


# The host's speed drifts by a third between runs minutes apart (steal time, neighbours on the
# same machine), more than most changes move the figure: compare medians of several runs.
results = []
for run in range(args.runs):
    if args.runs > 1:
        print(f"-- run {run + 1} of {args.runs}")
    results.append(measure())
if args.runs > 1:
    def spread(values):
        return (f"median {statistics.median(values):.3f}, min {min(values):.3f}, "
                f"max {max(values):.3f} ms a tick")
    print(f"over {args.runs} runs: server CPU {spread([r[0] for r in results])}")
    if args.floor:
        print(f"  network floor {spread([r[1] for r in results])}")
        print(f"  the server's own work above it {spread([r[0] - r[1] for r in results])}")
