"""Demos: a real howl-server with a match log, recording the match itself (--record), and four
bots, one of them recording with `howl-bot --record`. `howl-demo --report json` on either
recording gives every finished round's scores exactly as the match log has them. A demo cut short, one from another protocol version,
a garbage file, a folder and a missing file each give one line on stderr and exit 2."""

import json
import os
import subprocess
import tempfile

from howl_testlib import Process, check, bound_port, parse_args

args = parse_args()
demo_tool = os.path.join(args.bin_dir, "howl-demo")


def run_demo(path, *flags):
    return subprocess.run([demo_tool, path, *flags], capture_output=True, text=True, timeout=120)


with tempfile.TemporaryDirectory() as tmp:
    log_path = os.path.join(tmp, "matches.jsonl")
    demo_path = os.path.join(tmp, "bot.howldemo")
    record_dir = os.path.join(tmp, "server_demos")
    os.mkdir(record_dir)
    server = Process([os.path.join(args.bin_dir, "howl-server"), "--port", "0",
                      "--match-log", log_path, "--intermission", "1", "--no-discovery",
                      "--record", record_dir], "server")
    port = bound_port(server)
    try:
        server.wait_for_line(r" start ", timeout=10)
        # Skill-1 bots end a round in a few seconds: 12 s holds several rounds.
        bots = Process([os.path.join(args.bin_dir, "howl-bot"), "--connect", f"127.0.0.1:{port}",
                        "--count", "4", "--duration", "12", "--quiet", "--bot-skill", "1",
                        "--record", demo_path], "bots")
        rc = bots.wait(timeout=60)
        check(rc == 0, f"howl-bot exits 0 ({rc}): {bots.stderr()}")
    finally:
        server.kill()

    with open(log_path) as f:
        logged = {r["round"]: r for r in map(json.loads, f.read().splitlines())}
    server_demos = sorted(os.listdir(record_dir))
    check(len(server_demos) == 1, f"the server recorded one match ({server_demos})")
    durations = {}
    for path, source, by in ((demo_path, "client", "bot-0"),
                             (os.path.join(record_dir, server_demos[0]), "server", "server")):
        result = run_demo(path, "--report", "json")
        check(result.returncode == 0, f"howl-demo plays the {source}'s recording: {result.stderr}")
        report = json.loads(result.stdout)
        durations[source] = report["duration_s"]
        check(report["level"] == "arena.gltf" and report["recorded_by"] == by
              and report["source"] == source,
              f"{source}: the header names the level and the recorder: {report['level']}, "
              f"{report['recorded_by']}, {report['source']}")
        check(len(report["players"]) == 4,
              f"{source}: four players in the demo ({len(report['players'])})")
        rounds = report["rounds"]
        check(len(rounds) >= 2, f"{source}: at least two finished rounds ({len(rounds)})")
        for r in rounds:
            check(r["round"] in logged, f"{source}: round {r['round']} is in the match log")
            demo_scores = sorted((p["name"], p["round_score"]) for p in r["players"])
            log_scores = sorted((p["name"], p["round_score"])
                                for p in logged[r["round"]]["players"])
            check(demo_scores == log_scores,
                  f"{source}: round {r['round']}: demo {demo_scores} equals the match log")
        check(sum(p["round_score"] for r in rounds for p in r["players"]) > 0,
              f"{source}: the bots scored in the rounds compared")

    with open(demo_path, "rb") as f:
        data = f.read()
    # Cut short, as a killed writer leaves it: replayed to its last whole record, with one
    # line saying where it ends.
    cut_path = os.path.join(tmp, "cut_short.howldemo")
    with open(cut_path, "wb") as f:
        f.write(data[: len(data) * 2 // 3])
    whole_duration = durations["client"]
    result = run_demo(cut_path, "--report", "json")
    lines = result.stderr.strip().splitlines()
    check(result.returncode == 0, f"cut short: replayed, exit 0 ({result.returncode}: "
                                  f"{result.stderr.strip()[-300:]})")
    check(len(lines) == 1 and lines[0].startswith("howl-demo: ") and "cut short at byte" in lines[0],
          f"cut short: one line saying where: {result.stderr.strip()!r}")
    if result.returncode == 0:
        cut = json.loads(result.stdout)
        check(0 < cut["duration_s"] < whole_duration and "cut_short" in cut,
              f"cut short: {cut['duration_s']:.1f} s of the {whole_duration:.1f} s")
    bad = {}
    # The protocol version is the u16 after the 8-byte magic and the u16 format version.
    old = bytearray(data)
    old[10] = (old[10] - 1) & 0xFF
    bad["older protocol"] = bytes(old)
    bad["garbage"] = bytes((i * 131 + 7) & 0xFF for i in range(5000))
    expect = {"older protocol": "protocol version",
              "garbage": "not a howl demo"}
    for name, content in bad.items():
        path = os.path.join(tmp, name.replace(" ", "_") + ".howldemo")
        with open(path, "wb") as f:
            f.write(content)
        result = run_demo(path)
        lines = result.stderr.strip().splitlines()
        check(result.returncode == 2, f"{name}: exit 2 ({result.returncode})")
        check(len(lines) == 1 and lines[0].startswith("howl-demo: ") and expect[name] in lines[0],
              f"{name}: one line naming the problem: {result.stderr.strip()!r}")
    for name, path in {"a folder": tmp, "a missing file": os.path.join(tmp, "none.howldemo")}.items():
        result = run_demo(path)
        check(result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1
              and ("folder" in result.stderr or "cannot open" in result.stderr),
              f"{name}: exit 2 with one line ({result.returncode}: {result.stderr.strip()!r})")
    print("demo: ok")
