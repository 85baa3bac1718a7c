"""A server killed with SIGKILL mid-match leaves a demo that plays. howl-server --record with four
bots at the default skill (so no round need have finished) is killed 30 s into the match.
howl-demo replays the file it left: to within 1 s of the kill, saying in one line where the file
was cut, and naming every player with the score the server had given them (the server hands the
file to the OS every half second, so at most the last second's points may be missing)."""

import datetime
import json
import os
import re
import signal
import subprocess
import tempfile
import time

from howl_testlib import Process, bound_port, check, parse_args

args = parse_args()
MATCH_S = 30.0
LOSS_ALLOWED_S = 1.0


def stamp(line):
    """Seconds since the epoch of a log line's UTC timestamp."""
    text = line.split(" ", 1)[0]
    return datetime.datetime.strptime(text, "%Y-%m-%dT%H:%M:%S.%fZ").replace(
        tzinfo=datetime.timezone.utc).timestamp()


def totals_at(log, t):
    """Each player's match total as the server logged it by time t."""
    totals = {}
    for line in log:
        m = re.search(r" score id=\d+ name=(\S+) .*total=(\d+)", line)
        if m and stamp(line) <= t:
            totals[m.group(1)] = int(m.group(2))
    return totals


with tempfile.TemporaryDirectory() as tmp:
    server = Process([os.path.join(args.bin_dir, "howl-server"), "--port", "0", "--no-discovery",
                      "--record", tmp], "server")
    port = bound_port(server)
    bots = Process([os.path.join(args.bin_dir, "howl-bot"), "--connect", f"127.0.0.1:{port}",
                    "--count", "4", "--duration", str(MATCH_S + 30), "--quiet", "--seed", "5"],
                   "bots")
    try:
        started = stamp(server.wait_for_line(r" recording ", timeout=15))
        for i in range(4):
            server.wait_for_line(rf" join id=\d+ name=bot-{i} ", timeout=15)
        time.sleep(max(0.0, started + MATCH_S - time.time()))
        server.proc.send_signal(signal.SIGKILL)
        killed = time.time()
        server.wait(timeout=10)
    finally:
        bots.kill()
        server.kill()
    log = server.out_lines
    demos = [f for f in os.listdir(tmp) if f.endswith(".howldemo")]
    check(len(demos) == 1, f"the killed server left one demo ({demos})")
    result = subprocess.run([os.path.join(args.bin_dir, "howl-demo"), os.path.join(tmp, demos[0]),
                             "--report", "json"], capture_output=True, text=True, timeout=120)
    lines = result.stderr.strip().splitlines()
    check(result.returncode == 0, f"howl-demo replays it (exit {result.returncode}: "
                                  f"{result.stderr.strip()[-300:]})")
    check(len(lines) == 1 and "cut short at byte" in lines[0],
          f"and says in one line where it was cut: {result.stderr.strip()!r}")
    report = json.loads(result.stdout)
    played = report["duration_s"]
    lived = killed - started
    check(lived - LOSS_ALLOWED_S <= played <= lived + 0.2,
          f"it plays {played:.2f} s of the {lived:.2f} s the match ran before the kill")
    scores = {p["name"]: p["score"] for p in report["players"]}
    check(sorted(scores) == [f"bot-{i}" for i in range(4)],
          f"it names every player ({sorted(scores)})")
    before, by_kill = totals_at(log, killed - LOSS_ALLOWED_S), totals_at(log, killed)
    for name, score in sorted(scores.items()):
        check(before.get(name, 0) <= score <= by_kill.get(name, 0),
              f"{name}: {score} points, as the server had given by the kill "
              f"({before.get(name, 0)} a second before, {by_kill.get(name, 0)} at it)")
    check(sum(by_kill.values()) > 0, f"the bots scored before the kill ({by_kill})")
    print(f"rounds finished before the kill: {len(report['rounds'])}")
    print("demo crash: ok")
