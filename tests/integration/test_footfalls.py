"""The same footfalls everywhere: a real howl-server, four bots playing on it directly, and two
idle bots that animate every player they see (howl-bot --animate) through howl-netsim at 150 ms
round trip and 5% loss each way. Both record the footfalls of every other player; for the
players both saw, the footfalls are the same set of (player, leg, tick) within one tick, at
positions within 1 mm. One watcher also records its connection, and howl-demo replaying it puts
every footfall where that watcher saw it live, within 1 mm; so does howl-demo replaying the
server's own recording of the match (howl-server --record), which lost nothing.

Why this holds under loss: the animation advances per server tick from the snapshots' players at
that tick, and each snapshot repeats the previous few snapshot ticks' players, so a lost one is
recovered. It could fail only if a watcher lost more than kMaxHistoryFrames + 1 = 4 snapshots in a
row while a watched player changed course: at 5% independent loss that is 0.05^4 = 6e-6 per
snapshot, about 0.01 such runs per test run of ~1,300 snapshots per watcher; netsim's seed
fixes the loss pattern per packet order, so most runs see none at all."""

import json
import os
import subprocess
import tempfile

from howl_testlib import (Process, check, compare_footfalls, bound_port, load_footfalls,
                          parse_args, start_netsim, stop_netsim)

args = parse_args()
bin_dir = args.bin_dir


with tempfile.TemporaryDirectory() as tmp:
    record_dir = os.path.join(tmp, "server_demos")
    os.mkdir(record_dir)
    server = Process([os.path.join(bin_dir, "howl-server"), "--port", "0", "--no-discovery",
                      "--record", record_dir], "server")
    port = bound_port(server)
    netsim = None
    watchers = []
    try:
        server.wait_for_line(r" start ", timeout=10)
        # No loss for the first 2 s, so both watchers' hellos get through before it starts.
        netsim, sim_port = start_netsim(bin_dir, port, "--latency", "75", "--loss", "5",
                                        "--loss-after", "2", "--seed", "11")
        for name in ("watchA", "watchB"):
            flags = ["--connect", f"127.0.0.1:{sim_port}", "--count", "1", "--duration", "24",
                     "--idle", "--quiet", "--animate", "--name", name,
                     "--footfalls", os.path.join(tmp, f"{name}.jsonl"), "--report", "json"]
            if name == "watchA":
                flags += ["--record", os.path.join(tmp, "watchA.howldemo")]
            watchers.append(Process([os.path.join(bin_dir, "howl-bot"), *flags], name))
        # The playing bots join once both watchers are in, so both see them from the start.
        server.wait_for_line(r"watchB-0", timeout=10)
        players = Process([os.path.join(bin_dir, "howl-bot"), "--connect", f"127.0.0.1:{port}",
                           "--count", "4", "--duration", "18", "--quiet", "--seed", "5"], "players")
        check(players.wait(timeout=60) == 0, "the four playing bots stayed connected")
        for w in watchers:
            check(w.wait(timeout=60) == 0, f"{w.name} stayed connected: {w.stderr()[-300:]}")
    finally:
        for w in watchers:
            w.kill()
        if netsim is not None:
            stats = stop_netsim(netsim)
            check(stats["down"]["dropped_loss"] > 20,
                  f"netsim dropped snapshots ({stats['down']['dropped_loss']})")
        server.kill()

    a = load_footfalls(os.path.join(tmp, "watchA.jsonl"))
    b = load_footfalls(os.path.join(tmp, "watchB.jsonl"))
    compare_footfalls(a, b, "two watchers at 150 ms, 5% loss")
    for w in watchers:
        report = json.loads(w.stdout())
        fidelity = report["totals"]["animation"]
        check(fidelity["non_finite_ticks"] == 0 and fidelity["ticks"] > 1000,
              f"{w.name}: {fidelity['ticks']} ticks animated, none non-finite")

    replayed = os.path.join(tmp, "replayed.jsonl")
    result = subprocess.run([os.path.join(bin_dir, "howl-demo"),
                             os.path.join(tmp, "watchA.howldemo"), "--footfalls", replayed],
                            capture_output=True, text=True, timeout=120)
    check(result.returncode == 0, f"howl-demo replays watchA's recording: {result.stderr}")
    compare_footfalls(a, load_footfalls(replayed), "watchA live and its demo replayed")

    demos = sorted(os.listdir(record_dir))
    check(len(demos) == 1, f"the server recorded the match in one demo ({demos})")
    from_server = os.path.join(tmp, "from_server.jsonl")
    result = subprocess.run([os.path.join(bin_dir, "howl-demo"), os.path.join(record_dir, demos[0]),
                             "--footfalls", from_server], capture_output=True, text=True,
                            timeout=120)
    check(result.returncode == 0, f"howl-demo replays the server's recording: {result.stderr}")
    compare_footfalls(a, load_footfalls(from_server), "watchA live and the server's recording replayed")
    print("footfalls: ok")
