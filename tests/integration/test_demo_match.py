"""A 30-second match of eight bots on a real howl-server that records it (--record) and keeps a
match log, watched by an idle bot that animates every player live (--animate --footfalls). The
bots play at full skill, so rounds end within it.
howl-demo replaying the server's recording:
- gives every finished round's scores exactly as the match log has them;
- puts every footfall where the live watcher saw it, within one tick and 1 mm;
- reports animation fidelity within the gait bars for every player: planted-foot slide <= 1 mm,
  leg penetration <= 10 mm, roll < 0.1 degrees, no non-finite tick.
The bars are those `howl-rig check` holds a rig to; here they are met by the animation of a real
match (bots run into walls, stop dead and turn on the spot), deterministically: the replay
animates the same snapshots the same way on every run. The same bars over a two-minute match at
the default skill are measured in-process on simulated time (MatchFidelity in
tests/unit/netcode/test_match_fidelity.cpp)."""

import json
import os
import subprocess
import tempfile

from howl_testlib import (Process, check, compare_footfalls, bound_port, load_footfalls,
                          parse_args)

args = parse_args()
bin_dir = args.bin_dir
MATCH_S = 30

with tempfile.TemporaryDirectory() as tmp:
    record_dir = os.path.join(tmp, "demos")
    os.mkdir(record_dir)
    log_path = os.path.join(tmp, "matches.jsonl")
    live = os.path.join(tmp, "live.jsonl")
    server = Process([os.path.join(bin_dir, "howl-server"), "--port", "0", "--no-discovery",
                      "--record", record_dir, "--match-log", log_path, "--intermission", "2",
                      "--max-per-address", "0"],
                     "server")
    port = bound_port(server)
    try:
        server.wait_for_line(r" start ", timeout=10)
        watcher = Process([os.path.join(bin_dir, "howl-bot"), "--connect", f"127.0.0.1:{port}",
                           "--count", "1", "--duration", str(MATCH_S + 4), "--idle", "--quiet",
                           "--name", "watch", "--animate", "--footfalls", live], "watcher")
        server.wait_for_line(r"watch-0", timeout=10)
        bots = Process([os.path.join(bin_dir, "howl-bot"), "--connect", f"127.0.0.1:{port}",
                        "--count", "8", "--duration", str(MATCH_S), "--quiet", "--seed", "21",
                        "--bot-skill", "1"],
                       "bots")
        check(bots.wait(timeout=MATCH_S + 60) == 0, "the eight bots stayed connected")
        check(watcher.wait(timeout=60) == 0, f"the watcher stayed connected: {watcher.stderr()}")
        server.wait_for_line(r" recorded ", timeout=10)
    finally:
        server.kill()

    demos = sorted(os.listdir(record_dir))
    check(len(demos) == 1, f"the server recorded the match in one demo ({demos})")
    replayed = os.path.join(tmp, "replayed.jsonl")
    result = subprocess.run([os.path.join(bin_dir, "howl-demo"), os.path.join(record_dir, demos[0]),
                             "--report", "json", "--footfalls", replayed],
                            capture_output=True, text=True, timeout=300)
    check(result.returncode == 0, f"howl-demo replays the match: {result.stderr}")
    report = json.loads(result.stdout)
    check(report["duration_s"] >= MATCH_S, f"the demo holds the match ({report['duration_s']:.1f} s)")

    with open(log_path) as f:
        logged = {r["round"]: r for r in map(json.loads, f.read().splitlines())}
    rounds = report["rounds"]
    check(len(rounds) >= 1 and len(rounds) == len(logged),
          f"every logged round is in the demo ({len(rounds)} and {len(logged)})")
    for r in rounds:
        demo_scores = sorted((p["name"], p["round_score"]) for p in r["players"])
        log_scores = sorted((p["name"], p["round_score"]) for p in logged[r["round"]]["players"])
        check(demo_scores == log_scores, f"round {r['round']}: the demo's scores equal the log's")

    compare_footfalls(load_footfalls(live), load_footfalls(replayed),
                      "the live watcher and the replay", min_players=8)

    animation = report["animation"]
    worst = animation["worst"]
    print(f"fidelity over {worst['players']} players, {worst['ticks']} ticks: slide "
          f"{worst['slide_max_mm']:.3f} mm, penetration {worst['penetration_max_mm']:.2f} mm, "
          f"roll {worst['roll_max_deg']:.4f} deg, aim {worst['aim_max_deg']:.4f} deg, grip "
          f"{worst['grip_max_mm']:.2f} mm")
    check(worst["players"] >= 9, f"every player animated ({worst['players']})")
    for p in animation["players"]:
        check(p["slide_max_mm"] <= 1.0 and p["penetration_max_mm"] <= 10.0
              and p["roll_max_deg"] < 0.1 and p["non_finite_ticks"] == 0,
              f"{p['name']}: slide {p['slide_max_mm']:.3f} mm, penetration "
              f"{p['penetration_max_mm']:.2f} mm, roll {p['roll_max_deg']:.4f} deg, "
              f"{p['non_finite_ticks']} non-finite ticks, over {p['ticks']} ticks")
    print("demo match: ok")
