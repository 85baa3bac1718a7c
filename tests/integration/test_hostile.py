"""howl-hostile attacks a real howl-server while two honest bots play; every scenario gets a fresh
server so one attack's leftovers cannot fail the next. Checks, per scenario, what the abuse did
(it must have had no effect beyond the attacker being dropped with the right reason) and that the
honest bots stayed connected and kept receiving snapshots, and that a new honest player can join
right after the attack. Failures are collected and reported together, then the test fails."""

import json
import os
import re
import signal
import subprocess
import time

from howl_testlib import Process, bound_port, parse_args, run_bots

args = parse_args()
HOSTILE = os.path.join(args.bin_dir, "howl-hostile")
HONEST = 2
MAX_PLAYERS = 16
SNAPSHOT_RATE = 30  # the server default
MAX_SPEED = 5.0  # m/s, MoveParams::max_speed
SHOTS_PER_S = 4.0  # 1 / kFireCooldown
# Movement and fire rate are bounded per simulated input; the server may bank a few inputs
# (input credit), so a window of server time can hold slightly more than its share.
RATE_TOLERANCE = 1.05
failures = []
ran = []  # scenarios run, so that a --part naming none fails


def expect(condition, message):
    print(("ok: " if condition else "FAIL: ") + message, flush=True)
    if not condition:
        failures.append(message)
    return condition


def hostile(port, scenario, *extra, timeout=90):
    cmd = [HOSTILE, "--connect", f"127.0.0.1:{port}", "--scenario", scenario, *extra]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    lines = [l for l in p.stdout.splitlines() if l.startswith("{")]
    result = json.loads(lines[-1]) if lines else None
    print(f"howl-hostile {scenario}: {json.dumps(result)}", flush=True)
    if p.returncode != 0:
        print(p.stderr)
    return p.returncode, result


def stats_of(log):
    """key=value pairs of the server's final 'stats' line."""
    for line in reversed(log.splitlines()):
        if " stats " in line:
            return {k: v for k, v in re.findall(r"(\w+)=(\S+)", line.split(" stats ", 1)[1])}
    return {}


def scenario(name, attack, bot_seconds, server_flags=()):
    """Fresh server + honest bots; runs attack(port, server) and the checks every scenario shares.
    With --part, only the scenario of that name runs. True when it ran."""
    if args.part is not None and args.part != name:
        return False
    ran.append(name)
    print(f"--- {name}", flush=True)
    server = Process([os.path.join(args.bin_dir, "howl-server"), "--port", "0",
                      "--max-players", str(MAX_PLAYERS), "--hello-timeout", "2", *server_flags],
                     "server")
    try:
        port = bound_port(server)
    except AssertionError:
        expect(False, f"{name}: server starts with {' '.join(server_flags)} "
                      f"(rc={server.proc.poll()}, stderr: {server.stderr()[-300:]})")
        server.kill()
        return
    bots = Process([os.path.join(args.bin_dir, "howl-bot"), "--connect", f"127.0.0.1:{port}",
                    "--count", str(HONEST), "--duration", str(bot_seconds), "--report", "json",
                    "--name", "honest", "--quiet"], "honest")
    try:
        for i in range(HONEST):
            server.wait_for_line(rf" join id=\d+ name=honest-{i} ", timeout=10)
        attack(port, server)
        expect(server.proc.poll() is None, f"{name}: server is still running after the attack")
        rc, report, _ = run_bots(args.bin_dir, port, 1, 1.5, "--name", "fresh", "--quiet",
                                 timeout=30)
        expect(rc == 0 and report and report["bots"][0]["connected"],
               f"{name}: a new honest player joins right after the attack "
               f"({report['bots'][0].get('failure') if report else 'no report'})")
        bots_rc = bots.wait(timeout=bot_seconds + 30)
        report = json.loads(bots.stdout()) if bots.stdout().strip().startswith("{") else None
        expect(bots_rc == 0 and report is not None and report["totals"]["connected"],
               f"{name}: the honest bots stayed connected (rc={bots_rc})")
        if report:
            want = 0.5 * SNAPSHOT_RATE * report["totals"]["duration_s"]
            got = [b["snapshots"] for b in report["bots"]]
            expect(all(n >= want for n in got),
                   f"{name}: the honest bots kept receiving snapshots ({got}, want >= {want:.0f})")
    finally:
        bots.kill()
        if server.proc.poll() is None:
            server.proc.send_signal(signal.SIGTERM)
            try:
                rc = server.wait(timeout=10)
            except subprocess.TimeoutExpired:
                rc = None
            expect(rc == 0, f"{name}: server exits 0 on SIGTERM (rc={rc})")
        server.kill()
    log = server.stdout() + "\n" + server.stderr()
    expect("AddressSanitizer" not in log and "runtime error:" not in log,
           f"{name}: no sanitizer report from the server")
    scenario.last_log = server.stdout()
    scenario.last_stats = stats_of(server.stdout())
    print(f"{name}: server stats {scenario.last_stats}", flush=True)
    return True


# (a) Garbage datagrams, including forged ENet connects nobody acknowledges.
def garbage(port, server):
    rc, r = hostile(port, "garbage-udp", "--duration", "3", "--rate", "5000")
    expect(rc == 0 and r is not None, "garbage-udp ran")
    if r:
        expect(r["datagrams_per_s"] >= 2000, f"thousands of datagrams per second "
                                             f"({r['datagrams_per_s']:.0f})")
    expect(not re.search(r" join .*addr=127\.0\.0\.2:", server.stdout()),
           "no garbage datagram became a player")


scenario("garbage-udp", garbage, bot_seconds=8)


# (b) Malformed, truncated, oversized and out-of-place messages.
def malformed(port, server):
    rc, r = hostile(port, "malformed", "--wait", "3")
    expect(rc == 0 and r is not None, "malformed ran")
    if not r:
        return
    for c in r["cases"]:
        expect(c["sent"] and c["dropped"] and c["reason_text"] == "malformed packet"
               and 0 <= c["after_s"] <= 2.0,
               f"malformed/{c['case']}: dropped with \"malformed packet\" within 2 s "
               f"(sent={c['sent']} dropped={c['dropped']} reason={c['reason_text']!r} "
               f"after={c['after_s']:.3f}s{' error=' + c['error'] if 'error' in c else ''})")
    malformed.cases = len(r["cases"])


malformed.cases = 0
if scenario("malformed", malformed, bot_seconds=12):
    counted = int(scenario.last_stats.get("malformed", -1))
    expect(counted >= malformed.cases,
           f"malformed: the server counted every malformed packet ({counted} >= {malformed.cases})")


# (c) Connects and never says hello (every scenario's server has --hello-timeout 2).
def no_hello(port, server):
    rc, r = hostile(port, "no-hello", "--wait", "5")
    expect(rc == 0 and r is not None and r["connected"], "no-hello connected")
    if r:
        expect(r["dropped"] and r["reason_text"] == "no hello in time"
               and 1.5 <= r["after_s"] <= 3.5,
               f"no-hello: dropped with \"no hello in time\" about 2 s after connecting "
               f"(dropped={r['dropped']} reason={r['reason_text']!r} after={r['after_s']:.2f}s)")


scenario("no-hello", no_hello, bot_seconds=8)


# Joins, then sends nothing: dropped for idling (server started with --idle-timeout 2).
def idle(port, server):
    rc, r = hostile(port, "idle", "--wait", "6")
    expect(rc == 0 and r is not None and r.get("joined"), "idle joined")
    if r:
        expect(r["dropped"] and r["reason_text"] == "idle for too long"
               and 1.5 <= r["after_s"] <= 4.5,
               f"idle: dropped with \"idle for too long\" about 2 s after joining "
               f"(dropped={r['dropped']} reason={r['reason_text']!r} after={r['after_s']:.2f}s)")


scenario("idle", idle, bot_seconds=10, server_flags=("--idle-timeout", "2"))


def check_cheater(tag, r):
    """Shared judgement of speed and invalid-input results."""
    m, s = r["movement"], r["shots"]
    dropped_ok = not r["dropped"] or r["reason_text"] == "too many invalid messages"
    expect(dropped_ok, f"{tag}: not dropped, or dropped as abuse ({r['reason_text']!r})")
    expect(r["undecodable"] == 0 and r["implausible_snapshots"] == 0,
           f"{tag}: every snapshot decodes and places it inside the level "
           f"(undecodable={r['undecodable']} implausible={r['implausible_snapshots']})")
    expect(m["max_window_speed"] <= MAX_SPEED * RATE_TOLERANCE,
           f"{tag}: never faster than {MAX_SPEED} m/s over any 1 s of server time "
           f"(max {m['max_window_speed']:.2f}, mean {m['mean_speed']:.2f} m/s)")
    expect(s["non_finite_shots"] == 0, f"{tag}: no shot event with a non-finite point")
    expect(s["max_shots_in_1s"] <= SHOTS_PER_S and s["shots_per_s"] <= SHOTS_PER_S * RATE_TOLERANCE,
           f"{tag}: at most {SHOTS_PER_S:.0f} shots per second "
           f"(max {s['max_shots_in_1s']} in 1 s, {s['shots_per_s']:.2f}/s over {s['own_shots']})")


# (d) Inputs at 10x the tick rate with huge sequence jumps, full axes, fire held.
def speed(port, server):
    rc, r = hostile(port, "speed", "--duration", "5", "--input-rate", "600")
    expect(rc == 0 and r is not None, "speed ran")
    if not r:
        return
    expect(r["packets_per_s"] >= 400, f"speed: inputs really went at ~10x the tick rate "
                                      f"({r['packets_per_s']:.0f} packets/s)")
    check_cheater("speed", r)
    if not r["dropped"]:
        expect(r["movement"]["mean_speed"] >= 1.0 and r["shots"]["own_shots"] >= 5,
               f"speed: the measurement means something: it moved and fired "
               f"({r['movement']['mean_speed']:.2f} m/s, {r['shots']['own_shots']} shots)")


scenario("speed", speed, bot_seconds=10)


# (d) Out-of-range axes, aim points at the edge of the quantized range, unknown buttons, view
# times and acks that make no sense. Each rejection is counted and logged at most once per second.
def invalid_input(port, server):
    rc, r = hostile(port, "invalid-input", "--duration", "4")
    expect(rc == 0 and r is not None, "invalid-input ran")
    if not r:
        return
    check_cheater("invalid-input", r)
    invalid_input.seconds = 4


invalid_input.seconds = 4
if scenario("invalid-input", invalid_input, bot_seconds=9):
    rejects = [l for l in scenario.last_log.splitlines()
               if re.search(r" reject .*name=invalid", l) or re.search(r" reject .*id=2\b", l)]
    expect(len(rejects) >= 1, "invalid-input: the server logged rejecting its inputs "
                              "('reject id=N name=invalid ...' lines)")
    expect(len(rejects) <= invalid_input.seconds + 2,
           f"invalid-input: rejections logged at most once per second ({len(rejects)} lines)")
    rejected = int(scenario.last_stats.get("rejected", -1))
    expect(rejected > 0,
           f"invalid-input: the stats line counts rejected inputs (rejected={rejected})")


# (e) A flood of connections from 200 hosts on 200 addresses.
def flood(port, server):
    rc, r = hostile(port, "flood", "--hosts", "200", "--sources", "200", "--duration", "4",
                    "--give-up", "10", timeout=120)
    expect(rc == 0 and r is not None, "flood ran")
    if not r:
        return
    room = MAX_PLAYERS - HONEST
    full = r["refused"].get("server is full", 0)
    expect(r["joined"] == room and r["still_joined"] == room,
           f"flood: exactly the free slots were taken ({r['joined']} joined, room for {room})")
    expect(full == 200 - room and r["unanswered"] == 0 and r["pending"] == 0,
           f"flood: every other attempt was told \"server is full\" ({full} told, "
           f"{r['unanswered']} never answered, {r['pending']} left pending, "
           f"other reasons {dict((k, v) for k, v in r['refused'].items() if k != 'server is full')})")


if scenario("flood", flood, bot_seconds=20):
    refused = int(scenario.last_stats.get("refused", -1))
    expect(refused >= 200 - (MAX_PLAYERS - HONEST),
           f"flood: the server counted the refusals (refused={refused})")


# (e) Ten connections from one address against --max-per-address 3.
def per_address(port, server):
    rc, r = hostile(port, "flood", "--hosts", "10", "--sources", "1", "--source", "127.0.0.3",
                    "--duration", "3", "--give-up", "6")
    expect(rc == 0 and r is not None, "per-address flood ran")
    if not r:
        return
    told = r["refused"].get("too many connections from this address", 0)
    expect(r["joined"] == 3 and told == 7,
           f"per-address: 3 joined from one address and 7 were told \"too many connections from "
           f"this address\" ({r['joined']} joined, refusals {r['refused']}, "
           f"{r['unanswered']} unanswered)")


scenario("per-address", per_address, bot_seconds=14, server_flags=("--max-per-address", "3"))

print()
expect(ran, f"a scenario ran (--part {args.part})")
if failures:
    print(f"{len(failures)} expectation(s) failed:")
    for f in failures:
        print("  -", f)
    raise SystemExit(1)
print("every expectation held")
