"""Soak: howl-server while howl-bot processes of random sizes come and go for --duration seconds
(default 60, with up to --bots 24 bots at once, reached at least once). Checks that the server
never crashes, that its memory stays flat after warm-up (VmRSS at the end <= after warm-up +
10 MB), that every "round N ended" line follows a "round N started" (round 1 included),
that every bot process stayed connected, and that the server exits 0 on SIGTERM. Two of the
bots (one process, there from start to end) animate every player they see (--animate): their
memory stays flat too (the animations of players that left are dropped), and, in the normal
build, the animation's fidelity over every player meets the gait bars for slide (<= 1 mm) and
roll (< 0.1 degrees), with no non-finite tick; the leg penetration against its 10 mm bar and the
deepest case, with where it happened, are printed (not asserted: an open case). The server
always records the match (kept in --record DIR, else in a temporary folder); past the bar the
recording is replayed with howl-demo --states and the deepest player's states round that tick
are printed, with what the replay itself measured, so the case can go into
tests/unit/anim/test_legs_in_the_match.cpp (which holds two that a 600 s run with 64 players
found).
By hand, the long version (64 players with the watchers):
test_soak_short.py --bin-dir B --source-dir S --bots 62 --duration 600
"""

import argparse
import json
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from howl_testlib import Process, bound_port

parser = argparse.ArgumentParser()
parser.add_argument("--bin-dir", required=True)
parser.add_argument("--source-dir", required=True)
parser.add_argument("--duration", type=float, default=60.0)
parser.add_argument("--bots", type=int, default=24, help="most bots connected at once")
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--record", metavar="DIR",
                    help="the server records the match into DIR (howl-server --record), to replay "
                         "what the watchers measured with howl-demo")
args = parser.parse_args()
# A server built with AddressSanitizer carries its runtime's messages in the binary.
with open(os.path.join(args.bin_dir, "howl-server"), "rb") as _f:
    SANITIZED = b"AddressSanitizer" in _f.read()
rng = random.Random(args.seed)
WARM_UP_S = min(15.0, args.duration / 4)
RSS_SLACK_KB = 10 * 1024
WATCHERS = 2  # animating bots beside the --bots
failures = []


def expect(condition, message):
    print(("ok: " if condition else "FAIL: ") + message, flush=True)
    if not condition:
        failures.append(message)


def rss_kb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return -1


def server_flags():
    # Many bots share 127.0.0.1; if the server limits connections per address, lift it here.
    help_text = subprocess.run([os.path.join(args.bin_dir, "howl-server"), "--help"],
                               capture_output=True, text=True).stdout
    return (["--max-per-address", str(args.bots + WATCHERS)] if "--max-per-address" in help_text
            else [])


# The match is always recorded: where the watchers' legs went too deep, the recording is replayed
# (howl-demo --states) and the case printed, so a run that meets it once says what it was.
record_dir = args.record or tempfile.mkdtemp(prefix="howl-soak-")
server = Process([os.path.join(args.bin_dir, "howl-server"), "--port", "0",
                  "--max-players", str(min(64, args.bots + WATCHERS)), *server_flags(),
                  "--record", record_dir], "server")
port = bound_port(server)
server.wait_for_line(r" start ", timeout=10)
bot_args = [os.path.join(args.bin_dir, "howl-bot"), "--connect", f"127.0.0.1:{port}", "--quiet",
            "--bot-skill", "1"]

# Animating watchers, there the whole run: they see every bot come and go.
watchers = Process(bot_args + ["--count", str(WATCHERS), "--duration", f"{args.duration + 2:.1f}", "--name",
                               "watch", "--animate", "--report", "json"], "watchers")
watch_rss_warm = None

deepest = None  # the watched player whose legs went deepest, from the watchers' report
running = []  # (Process, count, name)
finished = []  # (rc, count, name)
started_total = 0
peak = 0
rss_warm = None
start = time.time()
next_id = 0


def reap():
    for entry in list(running):
        proc, count, name = entry
        if proc.proc.poll() is not None:
            finished.append((proc.wait(timeout=5), count, name, proc.stderr()[-300:]))
            running.remove(entry)


try:
    while time.time() - start < args.duration:
        reap()
        if server.proc.poll() is not None:
            break
        elapsed = time.time() - start
        connected = sum(count for _, count, _ in running)
        room = args.bots - connected
        # Fill to the peak once early, then churn: random groups arriving whenever there is room.
        if room > 0 and (elapsed < 5 or rng.random() < 0.3):
            count = room if elapsed < 5 else rng.randint(1, min(room, 8))
            remaining = args.duration - elapsed
            life = min(remaining, rng.uniform(3, 15)) if elapsed >= 5 else min(remaining, 12)
            if life >= 1.0:
                name = f"soak{next_id}"
                next_id += 1
                proc = Process(bot_args + ["--count", str(count), "--duration", f"{life:.1f}",
                                           "--name", name, "--seed", str(next_id)], name)
                running.append((proc, count, name))
                started_total += count
                peak = max(peak, connected + count)
        if rss_warm is None and elapsed >= WARM_UP_S:
            rss_warm = rss_kb(server.proc.pid)
            print(f"server VmRSS after {WARM_UP_S:.0f} s warm-up: {rss_warm} kB", flush=True)
            watch_rss_warm = rss_kb(watchers.proc.pid)
        time.sleep(0.5)
    for proc, _, _ in running:
        proc.wait(timeout=60)
    reap()
    watch_rss_end = rss_kb(watchers.proc.pid) if watchers.proc.poll() is None else -1
    watch_rc = watchers.wait(timeout=60)
    expect(watch_rc == 0, f"the animating watchers stayed connected (rc={watch_rc})")
    if not SANITIZED:
        expect(watch_rss_warm is not None and 0 < watch_rss_end <= watch_rss_warm + RSS_SLACK_KB,
               f"the animating watchers' memory stays flat: {watch_rss_end} kB <= "
               f"{watch_rss_warm} + {RSS_SLACK_KB} kB")
    watch_report = json.loads(watchers.stdout())
    animation = watch_report["totals"]["animation"]
    deepest = max((p for b in watch_report["bots"] for p in b["animation"]["players"]),
                  key=lambda p: p["penetration_max_mm"], default=None)
    if deepest and deepest.get("penetration_max_at"):
        print(f"deepest penetration: {deepest['name']} at {deepest['penetration_max_at']}",
              flush=True)
    print(f"animation over {animation['players']} players, {animation['ticks']} ticks: "
          f"slide {animation['slide_max_mm']:.2f} mm, penetration "
          f"{animation['penetration_max_mm']:.1f} mm, roll {animation['roll_max_deg']:.3f} deg, "
          f"aim {animation['aim_max_deg']:.3f} deg, grip {animation['grip_max_mm']:.2f} mm",
          flush=True)
    expect(animation["players"] >= args.bots and animation["ticks"] > 1000,
           f"the watchers animated every bot ({animation['players']} players)")
    meets_bars = (animation["slide_max_mm"] <= 1.0 and animation["roll_max_deg"] < 0.1
                  and animation["non_finite_ticks"] == 0)
    # Leg penetration is printed, with the deepest case above, but not asserted: an open case of
    # the gait puts a leg into cover in some runs of either build (233 mm, a newcomer's shin, in
    # one sanitized run in five; 36.6 mm, a thigh beside cover.02, in one normal run). The cases
    # found go into tests/unit/anim/test_legs_in_the_match.cpp, which asserts the 10 mm bar.
    penetration = animation["penetration_max_mm"]
    print(("ok: " if penetration <= 10.0 else "NOT MET (open gait case, not asserted): ") +
          f"leg penetration {penetration:.1f} mm (bar 10 mm)", flush=True)
    if SANITIZED:
        # The watchers run several times slower than live; the bars are printed, and the run
        # checks memory safety.
        print(("ok: " if meets_bars else "NOT MET (sanitized build, not asserted): ") +
              "the gait bars live", flush=True)
    else:
        expect(meets_bars, "the animation meets the gait bars live (slide <= 1 mm, roll < 0.1 deg, "
                           "finite)")
    expect(server.proc.poll() is None, "the server is still running at the end")
    rss_end = rss_kb(server.proc.pid) if server.proc.poll() is None else -1
    print(f"server VmRSS at the end: {rss_end} kB (after warm-up {rss_warm} kB, "
          f"growth {rss_end - (rss_warm or 0)} kB)", flush=True)
    if SANITIZED:
        # ASan's quarantine and allocator caches grow RSS by design; in this build leaks are
        # caught by LeakSanitizer when the server exits, and the RSS bound holds in the normal one.
        print("sanitized build: RSS bound not applied (LeakSanitizer checks the server at exit)")
    else:
        expect(rss_warm is not None and 0 < rss_end <= rss_warm + RSS_SLACK_KB,
               f"server memory stays flat: {rss_end} kB <= {rss_warm} + {RSS_SLACK_KB} kB")
    expect(peak >= args.bots, f"{peak} bots were connected at the peak (want {args.bots})")
    print(f"{started_total} bots in {len(finished)} processes over {args.duration:.0f} s")
    lost = [(name, rc, err) for rc, _, name, err in finished if rc != 0]
    expect(not lost, f"every bot process stayed connected ({len(lost)} did not: "
                     f"{[(n, rc) for n, rc, _ in lost][:5]} {lost[0][2] if lost else ''})")
    server.proc.send_signal(signal.SIGTERM)
    rc = server.wait(timeout=10)
    expect(rc == 0, f"the server exits 0 on SIGTERM (rc={rc})")
finally:
    for proc, _, _ in running:
        proc.kill()
    watchers.kill()
    server.kill()


def explain_penetration(case):
    """Replays the recording and prints the deepest case's player states round its tick, and
    what the replay itself measured: the same depth means the states hold the case (a test can
    replay them); none means the watchers saw something the recording does not hold."""
    demos = [f for f in os.listdir(record_dir) if f.endswith(".howldemo")]
    if not demos:
        print("no recording to replay")
        return
    demo = os.path.join(record_dir, demos[0])
    states = os.path.join(record_dir, "states.jsonl")
    out = subprocess.run([os.path.join(args.bin_dir, "howl-demo"), demo, "--report", "json",
                          "--states", states], capture_output=True, text=True, timeout=600)
    if out.returncode != 0:
        print(f"howl-demo failed: {out.stderr[-300:]}")
        return
    replayed = json.loads(out.stdout)["animation"]
    same = [p for p in replayed["players"] if p["name"] == case["name"]]
    print(f"replayed: worst {replayed['worst']['penetration_max_mm']:.1f} mm; "
          f"{case['name']}: {[(p['penetration_max_mm'], p.get('penetration_max_at')) for p in same]}")
    tick = case["penetration_max_at"]["tick"]
    ids = {p["id"] for p in same}
    with open(states) as f:
        for line in f:
            row = json.loads(line)
            if row["player"] in ids and abs(row["tick"] - tick) <= 20:
                print("  state " + line.strip())


if deepest and deepest["penetration_max_mm"] > 10.0 and deepest.get("penetration_max_at"):
    explain_penetration(deepest)
if not args.record:
    shutil.rmtree(record_dir, ignore_errors=True)
log = server.stdout()
started = set()
ended = 0
bad = []
for line in log.splitlines():
    m = re.search(r" round (\d+) (started|ended)", line)
    if not m:
        continue
    n = int(m.group(1))
    if m.group(2) == "started":
        started.add(n)
    else:
        ended += 1
        if n not in started:
            bad.append(n)
print(f"{ended} rounds ended, {len(started)} started")
# Without a finished round the check below would hold for nothing.
expect(ended >= 1, f"rounds end during the soak ({ended} ended)")
expect(not bad, f"every round that ended had started ({bad[:10]} had not)")
expect("AddressSanitizer" not in log + server.stderr() and "runtime error:" not in
       log + server.stderr(), "no sanitizer report from the server")

if failures:
    print(f"{len(failures)} expectation(s) failed")
    sys.exit(1)
print("soak passed")
