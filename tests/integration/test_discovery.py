"""LAN discovery and the Find games search, on this machine only: two real howl-servers share one
discovery port, as two servers on one host do, and a ping broadcast to 127.255.255.255 (the
loopback network's broadcast address; nothing here sends beyond this machine) gets an answer
from each. `howl --list-servers` then lists both, a favourite and a typed address (queried with
A2S_INFO), and a bad favourite. A flood of pings from one socket gets no more answers than each
server's bucket allows, a server started with --no-discovery stays silent, and a discovery port
equal to the game port is refused. Last, when xvfb-run is installed, the Find games screen is
drawn by howl-check and its picture checked."""

import json
import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time

import howl_testlib
from howl_testlib import Process, check, free_udp_port, parse_args, start_server

# Each server's per-source discovery bucket (DiscoveryLimits() in server/query_service.cpp).
BURST = 5
RATE_PER_S = 2.0
PING_BYTES = 128
LOOPBACK_BROADCAST = "127.255.255.255"


def ping_socket():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_BROADCAST, 1)
    return s


def ping(nonce):
    return b"HOWLP\x01" + struct.pack("<I", nonce) + b"\0" * (PING_BYTES - 10)


def parse_answer(data):
    """(nonce, instance, protocol, game_port, players, max_players, bots, name, level) or None."""
    if len(data) < 27 or data[:6] != b"HOWLR\x01":
        return None
    nonce, instance, protocol, port, players, max_players, bots = struct.unpack_from(
        "<IQHHBBB", data, 6)
    at = 25
    name = data[at + 1:at + 1 + data[at]].decode()
    at += 1 + data[at]
    level = data[at + 1:at + 1 + data[at]].decode()
    return nonce, instance, protocol, port, players, max_players, bots, name, level


def collect(sock, seconds):
    """Every datagram that arrives on `sock` for `seconds`, as (bytes, address)."""
    got = []
    deadline = time.monotonic() + seconds
    sock.settimeout(0.05)
    while time.monotonic() < deadline:
        try:
            got.append(sock.recvfrom(2048))
        except socket.timeout:
            pass
    return got


args = parse_args()
tmp = tempfile.mkdtemp(prefix="howl-discovery-")
levels = os.path.join(args.source_dir, "assets", "levels")
shutil.copy(os.path.join(levels, "arena.bin"), tmp)
level = os.path.join(tmp, "pine-hollow.gltf")
shutil.copy(os.path.join(levels, "arena.gltf"), level)

discovery_port = free_udp_port()
servers = []
bots = None
try:
    servers.append(start_server(args.bin_dir, "--name", "Den Alpha", "--max-players", "6",
                                "--discovery-port", str(discovery_port)))
    servers.append(start_server(args.bin_dir, "--name", "Den Beta", "--level", level,
                                "--discovery-port", str(discovery_port)))
    port_a, port_b = servers[0].port, servers[1].port
    for s in servers:
        s.wait_for_line(rf" discovery port={discovery_port}$", timeout=5)
    bots = Process([os.path.join(args.bin_dir, "howl-bot"), "--connect", f"127.0.0.1:{port_a}",
                    "--count", "1", "--duration", "60", "--quiet"], "bots")
    servers[0].wait_for_line(r" join id=\d+ name=bot-0 .* bot$", timeout=15)

    # One ping, broadcast on loopback: both servers hear it and answer.
    sock = ping_socket()
    sock.sendto(ping(0xC0FFEE), (LOOPBACK_BROADCAST, discovery_port))
    answers = {}
    for data, addr in collect(sock, 1.0):
        a = parse_answer(data)
        check(a is not None and len(data) <= PING_BYTES,
              f"a {len(data)}-byte answer from {addr}, no longer than the ping")
        check(a[0] == 0xC0FFEE, "the answer carries the ping's nonce")
        answers[a[1]] = a
    by_name = {a[7]: a for a in answers.values()}
    check(sorted(by_name) == ["Den Alpha", "Den Beta"],
          f"both servers answered one broadcast ping ({sorted(by_name)})")
    alpha, beta = by_name["Den Alpha"], by_name["Den Beta"]
    check(alpha[3] == port_a and beta[3] == port_b, "each answer names its game port")
    check(alpha[8] == "arena" and beta[8] == "pine-hollow",
          f"each answer names its level ({alpha[8]}, {beta[8]})")
    check((alpha[4], alpha[5], alpha[6]) == (1, 6, 1),
          f"Den Alpha: 1 of 6 players, a bot ({alpha[4:7]})")
    check((beta[4], beta[5], beta[6]) == (0, 16, 0), f"Den Beta: empty, 16 slots ({beta[4:7]})")
    check(alpha[2] == beta[2] and alpha[2] > 0, f"protocol version {alpha[2]}")

    # The client's search without a window: LAN, favourites (one bad) and a typed address.
    config = os.path.join(tmp, "config")
    os.makedirs(os.path.join(config, "howl"))
    with open(os.path.join(config, "howl", "favourites.txt"), "w") as f:
        f.write(f"# test favourites\n127.0.0.1:{port_a}\n127.0.0.1:0\n")
    env = dict(os.environ, XDG_CONFIG_HOME=config)
    env.pop("DISPLAY", None)
    howl = os.path.join(args.bin_dir, "howl")
    check(os.path.exists(howl), f"{howl} is built")
    out = subprocess.run([howl, "--list-servers", "--lan-address", LOOPBACK_BROADCAST,
                          "--discovery-port", str(discovery_port), "--query",
                          f"127.0.0.1:{port_b}"], env=env, capture_output=True, text=True,
                         timeout=30)
    check(out.returncode == 0, f"howl --list-servers exited 0 ({out.returncode}: {out.stderr})")
    listed = json.loads(out.stdout)["servers"]
    print(json.dumps(listed, indent=1))
    lan = {s["name"]: s for s in listed if s["source"] == "lan"}
    check(sorted(lan) == ["Den Alpha", "Den Beta"], f"both LAN servers listed ({sorted(lan)})")
    check(lan["Den Alpha"]["address"] == f"127.0.0.1:{port_a}", "Den Alpha's address to join")
    check(lan["Den Beta"]["level"] == "pine-hollow", "Den Beta's level")
    check(lan["Den Alpha"]["players"] == 1 and lan["Den Alpha"]["bots"] == 1,
          "Den Alpha's player and bot")
    for s in lan.values():
        check(s["compatible"] and 0 <= s["ping_ms"] < 1000, f"{s['name']}: ping {s['ping_ms']} ms")
    favourites = [s for s in listed if s["source"] == "favourite"]
    check(len(favourites) == 2, "both favourites listed")
    check(favourites[0]["state"] == "answered" and favourites[0]["name"] == "Den Alpha" and
          favourites[0]["max_players"] == 6, "the favourite answered A2S_INFO")
    check(favourites[1]["state"] == "bad address" and favourites[1].get("error"),
          f"the bad favourite says why ({favourites[1].get('error')})")
    direct = [s for s in listed if s["source"] == "direct"]
    check(len(direct) == 1 and direct[0]["name"] == "Den Beta" and
          direct[0]["level"] == "pine-hollow", "the typed address answered A2S_INFO")

    # The flood: each server answers from a bucket of BURST that refills at RATE_PER_S, and can
    # only answer a ping between the flood's first send and the moment we stop listening, on
    # the same monotonic clock: more answers than BURST + RATE_PER_S * window from one server
    # cannot happen with a correct build, so the bound has no statistical slack to lose (the +1
    # covers rounding of the window).
    flood = ping_socket()
    flood.setblocking(False)
    start = time.monotonic()
    sent = 0
    per_server = {}
    while time.monotonic() - start < 1.0 and sent < 1000:
        try:
            flood.sendto(ping(sent), (LOOPBACK_BROADCAST, discovery_port))
            sent += 1
        except BlockingIOError:
            pass
        try:
            while True:
                data, _ = flood.recvfrom(2048)
                a = parse_answer(data)
                per_server[a[7]] = per_server.get(a[7], 0) + 1
        except BlockingIOError:
            pass
    for data, _ in collect(flood, 0.5):
        a = parse_answer(data)
        per_server[a[7]] = per_server.get(a[7], 0) + 1
    window = time.monotonic() - start
    bound = BURST + RATE_PER_S * window + 1
    check(sent > 100, f"the flood sent {sent} pings")
    for name in ("Den Alpha", "Den Beta"):
        n = per_server.get(name, 0)
        check(n <= bound, f"{name}: {n} answers to {sent} pings over {window:.2f} s "
                          f"(bound {bound:.1f})")

    # A server with --no-discovery on the same port stays silent; the others answer again once
    # their buckets have refilled.
    servers.append(start_server(args.bin_dir, "--name", "Den Quiet",
                                "--no-discovery", "--discovery-port", str(discovery_port)))
    time.sleep(BURST / RATE_PER_S + 0.5)
    sock.sendto(ping(7), (LOOPBACK_BROADCAST, discovery_port))
    names = sorted(parse_answer(d)[7] for d, _ in collect(sock, 1.0))
    check(names == ["Den Alpha", "Den Beta"], f"--no-discovery does not answer ({names})")
    check(not any("discovery port=" in l for l in servers[2].out_lines),
          "the quiet server opened no discovery port")
    sock.close()

    clash = free_udp_port()
    out = subprocess.run([os.path.join(args.bin_dir, "howl-server"), "--port", str(clash),
                          "--discovery-port", str(clash)], capture_output=True, text=True,
                         timeout=10)
    check(out.returncode == 2 and "--discovery-port" in out.stderr,
          f"a discovery port equal to the game port is refused ({out.stderr.strip()})")

    # The screen itself: howl-check draws the Find games screen over the local match.
    xvfb = howl_testlib.xvfb_run()
    check_tool = os.path.join(args.bin_dir, "howl-check")
    if xvfb is None or not os.path.exists(check_tool):
        print("skip: the Find games screenshot needs xvfb-run and howl-check")
    else:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        from test_client_screenshot import read_png  # noqa: E402
        time.sleep(1.0)  # two more discovery tokens for the screen's ping and its resend
        shot = os.path.join(tmp, "find-games.png")
        screen_env = dict(env, LIBGL_ALWAYS_SOFTWARE="1")
        if "ASAN_OPTIONS" in screen_env:
            screen_env["ASAN_OPTIONS"] += ":detect_leaks=0"  # as test_client_screenshot.py
        out = subprocess.run(
            [xvfb, "-a", "-s", "-screen 0 1280x720x24", check_tool, "--find-games",
             "--lan-address", LOOPBACK_BROADCAST, "--discovery-port", str(discovery_port),
             "--frames", "90", "--screenshot", shot, "--bots", "1", "--width", "1280",
             "--height", "720"], env=screen_env, capture_output=True, text=True, timeout=180)
        print(out.stdout[-1000:], out.stderr[-1000:])
        check(out.returncode == 0, f"howl-check --find-games exited 0 ({out.returncode})")
        check("find games: 2 on this network, 1 of 2 favourites answered" in out.stdout,
              "the screen's search found both LAN servers and the favourite")
        width, height, rows = read_png(shot)
        window = title = section = 0
        for y in range(140, 580, 2):
            for x in range(280, 1000, 2):
                r, g, b = rows[y][x]
                if r < 40 and g < 40 and b < 40 and abs(r - g) < 8 and abs(g - b) < 8:
                    window += 1  # the window's near-black background
                if 30 <= r <= 55 and 60 <= g <= 90 and 105 <= b <= 140:
                    title += 1  # the active title bar's blue
                if r > 200 and 170 <= g <= 230 and 90 <= b <= 150:
                    section += 1  # the section titles' amber
        print(f"find games screenshot: window {window}, title {title}, section {section}")
        check(window > 20000, "the Find games window is drawn in the middle of the screen")
        check(title > 500, "with its title bar")
        check(section > 30, "and its section titles")
    bots.proc.send_signal(signal.SIGTERM)
finally:
    if bots is not None:
        bots.kill()
    for s in servers:
        s.kill()
    shutil.rmtree(tmp, ignore_errors=True)
