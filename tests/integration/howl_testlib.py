"""Shared helpers for integration tests: real howl processes on free loopback UDP ports."""

import argparse
import json
import math
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time


def parse_args():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--source-dir", required=True)
    # Scripts made of independent parts run one with --part NAME (CTest runs each as its own
    # test, in parallel; see HOWL_INTEGRATION_PARTS_* in CMakeLists.txt), or all without it.
    parser.add_argument("--part", help="run only this part of the script")
    return parser.parse_args()


def xvfb_run():
    """A drop-in for `xvfb-run` (`-a -s "SERVER ARGS" COMMAND...`) that lets Xvfb pick a free
    display itself, so parallel tests never share one; None without Xvfb."""
    if shutil.which("Xvfb") is None:
        return None
    return os.path.join(os.path.dirname(os.path.abspath(__file__)), "xvfb_exec.py")


def free_udp_port():
    """A UDP port on loopback that nothing is bound to right now, for an address where nothing
    must answer. A process that binds a port is given 0 instead and names the port it got
    (bound_port), so tests running in parallel never race for one."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Process:
    """A child process whose stdout/stderr lines are collected on background threads."""

    def __init__(self, args, name, env=None):
        self.name = name
        self.args = args
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     text=True, bufsize=1, env=env)
        self.out_lines = []
        self.err_lines = []
        self._threads = [
            threading.Thread(target=self._pump, args=(self.proc.stdout, self.out_lines), daemon=True),
            threading.Thread(target=self._pump, args=(self.proc.stderr, self.err_lines), daemon=True),
        ]
        for t in self._threads:
            t.start()

    def _pump(self, stream, lines):
        for line in stream:
            lines.append(line.rstrip("\n"))

    def wait(self, timeout):
        rc = self.proc.wait(timeout=timeout)
        for t in self._threads:
            t.join(timeout=2)
        return rc

    def stdout(self):
        return "\n".join(self.out_lines)

    def stderr(self):
        return "\n".join(self.err_lines)

    def wait_for_line(self, pattern, timeout, stream="out"):
        lines = self.out_lines if stream == "out" else self.err_lines
        deadline = time.time() + timeout
        regex = re.compile(pattern)
        while time.time() < deadline:
            for line in list(lines):
                if regex.search(line):
                    return line
            if self.proc.poll() is not None and stream == "out":
                break
            time.sleep(0.05)
        raise AssertionError(f"{self.name}: no line matching {pattern!r} within {timeout}s\n"
                             f"stdout:\n{self.stdout()}\nstderr:\n{self.stderr()}")

    def kill(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()


def bound_port(server, timeout=10):
    """The game port of a howl-server started with --port 0, from its start line."""
    line = server.wait_for_line(r" start .*port=\d+", timeout=timeout)
    return int(re.search(r" port=(\d+)", line).group(1))


def start_server(bin_dir, *extra, env=None):
    """A howl-server on a port the OS picks; its .port is that port."""
    server = Process([os.path.join(bin_dir, "howl-server"), "--port", "0", *extra], "server",
                     env=env)
    server.port = bound_port(server)
    return server


def run_bots(bin_dir, port, count, duration, *extra, timeout=None):
    args = [os.path.join(bin_dir, "howl-bot"), "--connect", f"127.0.0.1:{port}", "--count",
            str(count), "--duration", str(duration), "--report", "json", *extra]
    bots = Process(args, "bots")
    rc = bots.wait(timeout=timeout or duration + 30)
    report = json.loads(bots.stdout()) if bots.stdout().strip().startswith("{") else None
    return rc, report, bots


def server_scores(server_log):
    """Last logged total per player name, from 'score ... name=X ... total=N' lines."""
    scores = {}
    for line in server_log.splitlines():
        m = re.search(r" score id=\d+ name=(\S+) target=\S+ total=(\d+)", line)
        if m:
            scores[m.group(1)] = int(m.group(2))
    return scores


def check(condition, message):
    if not condition:
        print("FAIL:", message)
        sys.exit(1)
    print("ok:", message)


def start_netsim(bin_dir, forward_port, *flags):
    """howl-netsim in front of 127.0.0.1:forward_port; returns (process, listen port)."""
    proc = Process([os.path.join(bin_dir, "howl-netsim"), "--listen", "0", "--forward",
                    f"127.0.0.1:{forward_port}", *flags], "netsim")
    line = proc.wait_for_line(r"listening on \S+:\d+,", timeout=5, stream="err")
    port = int(re.search(r"listening on \S+:(\d+),", line).group(1))
    return proc, port


def stop_netsim(proc):
    """Stops howl-netsim and returns its exit report (JSON)."""
    proc.proc.send_signal(signal.SIGTERM)
    rc = proc.wait(timeout=5)
    check(rc == 0, f"netsim exited 0 on SIGTERM (got {rc})")
    return json.loads(proc.stdout().strip().splitlines()[-1])


def load_footfalls(path):
    """The JSON lines howl-bot --footfalls and howl-demo --footfalls write."""
    with open(path) as f:
        return [json.loads(line) for line in f]


def by_key(footfalls):
    return {(f["player"], f["leg"], f["tick"]): (f["x"], f["y"], f["z"]) for f in footfalls}


def compare_footfalls(a, b, what, min_players=4):
    """Every footfall of a player both saw appears in both, within one tick and 1 mm."""
    players = {f["player"] for f in a} & {f["player"] for f in b}
    check(len(players) >= min_players,
          f"{what}: both saw at least {min_players} players ({sorted(players)})")
    # A player first seen mid-stride plants its feet where it is seen: each side's first second
    # of a player (60 ticks at the default rate) depends on when that side began to see it, so
    # the comparison starts once both have seen it that long.
    def first_ticks(side):
        ticks = {}
        for f in side:
            ticks[f["player"]] = min(ticks.get(f["player"], f["tick"]), f["tick"])
        return ticks

    first_a, first_b = first_ticks(a), first_ticks(b)
    settled = {p: max(first_a[p], first_b[p]) + 60 for p in players}
    ka = {k: v for k, v in by_key(a).items() if k[0] in players and k[2] >= settled[k[0]]}
    kb = {k: v for k, v in by_key(b).items() if k[0] in players and k[2] >= settled[k[0]]}
    worst = 0.0
    unmatched = []
    for key, pos in ka.items():
        player, leg, tick = key
        near = [kb[(player, leg, t)] for t in (tick, tick - 1, tick + 1) if (player, leg, t) in kb]
        if not near:
            unmatched.append(key)
            continue
        worst = max(worst, min(math.dist(pos, p) for p in near))
    check(len(ka) > 200, f"{what}: enough footfalls to compare ({len(ka)} and {len(kb)})")
    check(not unmatched and len(ka) == len(kb),
          f"{what}: every footfall is in both within one tick ({len(ka)} and {len(kb)}; "
          f"unmatched {unmatched[:5]})")
    check(worst <= 0.001, f"{what}: footfalls within 1 mm (worst {worst * 1000:.3f} mm)")
