"""Valve server queries (A2S) on the game port: a real howl-server with a chosen name and level,
two real howl-bot processes in the match, and qstat's `quakestat -a2s` asking for the info, the
rules and the players (it follows the challenge). Then what a stranger can do with the port:
garbage with the query header gets no answer, a challenge is never larger than its request, and
a flood from one socket gets no more replies than the per-source token bucket allows; the server
answers again once the bucket has refilled, and the bots stay connected throughout."""

import os
import shutil
import signal
import socket
import struct
import subprocess
import tempfile
import time
import xml.etree.ElementTree as ET

from howl_testlib import Process, check, parse_args, start_server

# The server's per-source bucket (RateLimiter::Limits in common/net/query_responder.hpp).
BURST = 10
RATE_PER_S = 5.0
HEADER = b"\xff\xff\xff\xff"


def quakestat(port):
    """quakestat's XML for 127.0.0.1:port with rules and players, parsed."""
    out = subprocess.run(["quakestat", "-a2s", f"127.0.0.1:{port}", "-R", "-P", "-xml", "-utf8"],
                         capture_output=True, text=True, timeout=30)
    check(out.returncode == 0, f"quakestat exited 0 (got {out.returncode}: {out.stderr.strip()})")
    server = ET.fromstring(out.stdout).find("server")
    check(server is not None, "quakestat reported a server")
    return server


def wait_until_bots_joined(server, names, timeout):
    for name in names:
        server.wait_for_line(rf" join id=\d+ name={name} .* bot$", timeout=timeout)


args = parse_args()
check(shutil.which("quakestat") is not None, "quakestat (package qstat) is installed")
tmp = tempfile.mkdtemp(prefix="howl-query-")
# The arena under another name: the map a query reports is the level file's stem.
levels = os.path.join(args.source_dir, "assets", "levels")
shutil.copy(os.path.join(levels, "arena.bin"), tmp)
level = os.path.join(tmp, "moonlit-den.gltf")
shutil.copy(os.path.join(levels, "arena.gltf"), level)

server = start_server(args.bin_dir, "--name", "Query Den", "--level", level,
                      "--max-players", "6")
port = server.port
bots = []
try:
    for prefix in ("alpha", "beta"):
        bots.append(Process([os.path.join(args.bin_dir, "howl-bot"), "--connect",
                             f"127.0.0.1:{port}", "--count", "1", "--duration", "20", "--name",
                             prefix, "--quiet"], prefix))
    wait_until_bots_joined(server, ["alpha-0", "beta-0"], timeout=15)

    info = quakestat(port)
    check(info.get("status") == "UP", f"the server answers ({info.get('status')})")
    check(info.findtext("name") == "Query Den", f"name is the --name ({info.findtext('name')})")
    check(info.findtext("map") == "moonlit-den",
          f"map is the level's stem ({info.findtext('map')})")
    check(info.findtext("gametype") == "howl", f"game folder is howl ({info.findtext('gametype')})")
    check(info.findtext("numplayers") == "2", f"two players ({info.findtext('numplayers')})")
    check(info.findtext("maxplayers") == "6",
          f"max players is --max-players ({info.findtext('maxplayers')})")
    rules = {r.get("name"): r.text for r in info.iter("rule")}
    check(rules.get("bots") == "2", f"both players are bots ({rules.get('bots')})")
    check(rules.get("game_port") == str(port),
          f"the extra data carries the game port ({rules.get('game_port')})")
    check(rules.get("version") == rules.get("protocol_version") and rules.get("version"),
          f"version is the protocol version ({rules.get('version')})")
    for name in ("tick_rate", "snapshot_rate", "round", "intermission", "targets_left"):
        check(name in rules, f"rule {name} = {rules.get(name)}")
    check(rules.get("tick_rate") == "60", "tick_rate is the server's")
    players = {p.findtext("name"): p for p in info.iter("player")}
    check(sorted(players) == ["alpha-0", "beta-0"],
          f"the player list names both bots ({sorted(players)})")
    for name, p in players.items():
        check(int(p.findtext("score")) >= 0, f"{name} has a score ({p.findtext('score')})")
        seconds = int(p.findtext("time").rstrip("s"))
        check(0 <= seconds <= 30, f"{name} has been connected {seconds} s")

    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    probe.settimeout(0.5)
    target = ("127.0.0.1", port)

    # Garbage behind the query header, and the old challenge request whose answer would be larger
    # than the question: consumed, never answered.
    garbage = [HEADER, HEADER + b"W", HEADER + b"U", HEADER + b"TSource Engine Query",
               HEADER + b"V\x01\x02\x03", HEADER + b"Z" * 300, HEADER + b"T" + os.urandom(40)]
    for g in garbage:
        probe.sendto(g, target)
    try:
        data, _ = probe.recvfrom(2048)
        check(False, f"garbage was answered ({data[:16]!r})")
    except socket.timeout:
        check(True, f"{len(garbage)} garbage datagrams got no answer")

    # A challenge is the only answer an unproved address gets; it is no larger than the request.
    for request in (HEADER + b"U" + HEADER, HEADER + b"TSource Engine Query\0"):
        probe.sendto(request, target)
        data, _ = probe.recvfrom(2048)
        check(data[:5] == HEADER + b"A" and len(data) <= len(request),
              f"{request[4:5]!r} without a challenge: a {len(data)}-byte challenge for "
              f"{len(request)} bytes")
    challenge = data[5:9]
    probe.sendto(HEADER + b"TSource Engine Query\0" + challenge, target)
    data, _ = probe.recvfrom(2048)
    check(data[:5] == HEADER + b"I", "with the challenge, A2S_INFO is answered")
    probe.close()

    # The flood: every reply the server sends from one source takes a token from its bucket, which
    # holds at most BURST and refills at RATE_PER_S. The server can only answer a datagram between
    # the flood's first send and the moment we stop listening, both read on the same monotonic
    # clock as the server's, so more replies than BURST + RATE_PER_S * window cannot happen with a
    # correct build: the bound has no statistical slack to lose (the +1 covers rounding of the
    # window), and the test fails only if the limiter lets through more than it should.
    flood = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    flood.setblocking(False)
    request = HEADER + b"U" + HEADER
    start = time.monotonic()
    sent = replies = 0
    while time.monotonic() - start < 1.0 and sent < 2000:
        try:
            flood.sendto(request, target)
            sent += 1
        except BlockingIOError:
            pass
        try:
            while True:
                flood.recvfrom(2048)
                replies += 1
        except BlockingIOError:
            pass
    flood.settimeout(0.05)
    listen_until = time.monotonic() + 0.5
    while time.monotonic() < listen_until:
        try:
            flood.recvfrom(2048)
            replies += 1
        except socket.timeout:
            pass
    window = time.monotonic() - start
    flood.close()
    bound = BURST + RATE_PER_S * window + 1
    check(sent > 200, f"the flood sent {sent} requests")
    check(1 <= replies <= bound,
          f"{replies} replies to {sent} requests over {window:.2f} s (bound {bound:.1f})")

    # Empty buckets refill in BURST / RATE_PER_S seconds; quakestat needs four replies.
    time.sleep(BURST / RATE_PER_S + 0.5)
    info = quakestat(port)
    check(info.get("status") == "UP" and info.findtext("numplayers") == "2",
          "after the flood, queries are answered again")

    for b in bots:
        rc = b.wait(timeout=40)
        check(rc == 0, f"{b.name}: howl-bot exited 0, so its bot stayed connected (got {rc})")
    server.proc.send_signal(signal.SIGTERM)
    check(server.wait(timeout=5) == 0, "server exited 0 on SIGTERM")
    line = next((l for l in server.out_lines if " query answered=" in l), "")
    counts = {k: int(v) for k, v in (kv.split("=") for kv in line.split(" query ")[1].split())}
    print("server:", line)
    check(counts["limited"] > 0,
          f"the server counted the requests it dropped ({counts['limited']})")
    check(counts["ignored"] >= len(garbage),
          f"the server counted the garbage ({counts['ignored']})")
finally:
    for b in bots:
        b.kill()
    server.kill()
    shutil.rmtree(tmp, ignore_errors=True)
