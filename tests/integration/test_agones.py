"""howl-server and the Agones SDK sidecar's REST API, against the stand-in sidecar in
tests/agones_sidecar/:
  1. Ready after the UDP port is bound, the level and protocol labels, the GameServer read back,
     a health ping at least every 2.5 s while the loop ticks, the players counter following real
     bots joining and leaving, then after --rounds 2 Shutdown and exit 0.
  2. A tick loop that stops ticking (HOWL_TEST_STALL_AFTER_S) stops the pings, and the sidecar's
     health model (period 5 s, failure threshold 3) marks the GameServer Unhealthy.
  3. A sidecar that comes up a second after the server still gets Ready (the server retries);
     the v1alpha1 counters path; SIGTERM sends Shutdown and exits 0.
  4. --rounds without Agones ends the server on its own.
  5. Bad Agones settings give a clear error and a non-zero exit before the port is bound.
Times on both sides are the same machine's clocks: the sidecar records each request's wall time,
the server stamps each log line."""

import datetime
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

from howl_testlib import Process, bound_port, check, parse_args

args = parse_args()
sys.dont_write_bytecode = True  # the sidecar module is imported from the source tree
sys.path.insert(0, os.path.join(args.source_dir, "tests", "agones_sidecar"))
from agones_sidecar import AgonesSidecar  # noqa: E402

SERVER = os.path.join(args.bin_dir, "howl-server")
BOT = os.path.join(args.bin_dir, "howl-bot")
with open(os.path.join(args.source_dir, "common", "net", "protocol.hpp")) as f:
    PROTOCOL = re.search(r"kProtocolVersion = (\d+);", f.read()).group(1)
HEALTH_GAP_S = 2.5  # the server pings every 2 s of tick time


def base_env(**extra):
    env = {k: v for k, v in os.environ.items()
           if k not in ("AGONES_SDK_HTTP_PORT", "HOWL_TEST_STALL_AFTER_S")}
    env.update(extra)
    return env


def log_time(line):
    """Wall-clock seconds of a server log line (its UTC stamp, truncated to the millisecond)."""
    stamp = line.split(" ", 1)[0]
    return datetime.datetime.strptime(stamp, "%Y-%m-%dT%H:%M:%S.%fZ").replace(
        tzinfo=datetime.timezone.utc).timestamp()


def free_tcp_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def make_level(tmp):
    """The arena with only its centre target, so bots end a round within a second or two. The
    name is no valid Kubernetes label value, so the level label shows the sanitizing."""
    src = os.path.join(args.source_dir, "assets", "levels")
    with open(os.path.join(src, "arena.gltf")) as f:
        doc = json.load(f)
    scene = doc["scenes"][doc.get("scene", 0)]
    scene["nodes"] = [i for i in scene["nodes"]
                      if not doc["nodes"][i]["name"].startswith("target.")
                      or doc["nodes"][i]["name"] == "target.00"]
    path = os.path.join(tmp, "Test Arena (1 target).gltf")
    with open(path, "w") as f:
        json.dump(doc, f)
    for buffer in doc["buffers"]:
        shutil.copy(os.path.join(src, buffer["uri"]), tmp)
    return path


def start_server(level, env, *extra):
    """howl-server on a port the OS picks; returns it and that port."""
    server = Process([SERVER, "--port", "0", "--level", level, *extra], "server", env=env)
    return server, bound_port(server)


def start_bots(port, level, count, duration, *extra):
    return Process([BOT, "--connect", f"127.0.0.1:{port}", "--count", str(count), "--duration",
                    str(duration), "--level", level, "--quiet", "--bot-skill", "1", *extra], "bots")


def distinct_runs(values):
    out = []
    for v in values:
        if not out or out[-1] != v:
            out.append(v)
    return out


def is_subsequence(needle, haystack):
    it = iter(haystack)
    return all(any(x == y for y in it) for x in needle)


def check_pings_while_ticking(pings, first_s, last_s, what):
    """Consecutive pings, and the ends of the ticking span, at most HEALTH_GAP_S apart."""
    times = [first_s] + [p["t"] for p in pings] + [last_s]
    gaps = [b - a for a, b in zip(times, times[1:])]
    check(len(pings) >= 3 and max(gaps) <= HEALTH_GAP_S,
          f"{what}: {len(pings)} health pings, longest gap {max(gaps):.2f} s <= {HEALTH_GAP_S} s")


def rounds_counter_and_shutdown(level):
    sidecar = AgonesSidecar(initial_delay_s=1.0).start()
    server, port = start_server(level, base_env(AGONES_SDK_HTTP_PORT=str(sidecar.port)),
                          "--rounds", "2", "--intermission", "0.5")
    bots = []
    try:
        start_line = server.wait_for_line(r" start ", timeout=1)
        ready = sidecar.wait_for("/ready", timeout=5)[0]
        check(sidecar.records[0]["path"] == "/ready" and ready["status"] == 200,
              "Ready is the first request and the sidecar took it")
        check(log_time(start_line) <= ready["wall"],
              "Ready came after the server bound its port and logged its start")
        sidecar.wait_for("/metadata/label", timeout=5, count=2)
        check(sidecar.labels == {"agones.dev/sdk-howl-level": "Test-Arena-1-target",
                                 "agones.dev/sdk-howl-protocol": PROTOCOL},
              f"labels: level stem sanitized, protocol version ({sidecar.labels})")
        server.wait_for_line(r" agones gameserver state=Ready name=howl-test-gs", timeout=5)
        check(True, "the server logged the GameServer state it read back")

        # Two bots that only stand there join and leave: the counter goes up and back down.
        idle = start_bots(port, level, 2, 4, "--idle", "--name", "idle")
        bots.append(idle)
        check(idle.wait(timeout=30) == 0, "idle bots played and left cleanly")
        for i in range(2):
            server.wait_for_line(rf" leave id=\d+ name=idle-{i} ", timeout=5)
        deadline = time.monotonic() + 5
        while sidecar.counters["players"]["count"] != 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        check(sidecar.counters["players"]["count"] == 0, "the counter is back to 0 after leaves")

        # Two bots that fire end both rounds; the server stops after the second intermission.
        bots.append(start_bots(port, level, 2, 30, "--name", "fire"))
        rc = server.wait(timeout=40)
        check(rc == 0, f"server exited 0 on its own after --rounds 2 (got {rc})")
    finally:
        for b in bots:
            b.kill()
        server.kill()
        sidecar.stop()

    out = server.stdout()
    check("round 2 ended" in out and "round 3 started" not in out,
          "two rounds ended and no third started")
    done_line = next(line for line in server.out_lines if " rounds done rounds=2" in line)
    shutdowns = sidecar.requests("/shutdown")
    check(len(shutdowns) == 1 and shutdowns[0]["status"] == 200, "one Shutdown, accepted")
    check(sidecar.records[-1]["path"] == "/shutdown", "Shutdown was the last request")
    check(log_time(done_line) <= shutdowns[0]["wall"], "Shutdown came after the rounds were done")
    check(sidecar.state == "Shutdown", "the GameServer is Shutdown")
    check_pings_while_ticking(sidecar.requests("/health"), ready["t"], shutdowns[0]["t"],
                              "ticking")

    updates = sidecar.requests("/v1beta1/counters/players")
    check(all(u["method"] == "PATCH" and u["status"] == 200 for u in updates),
          f"{len(updates)} counter updates, all PATCH /v1beta1/counters/players, all accepted")
    values = distinct_runs([int(u["body"]["count"]) for u in updates])
    check(values[0] == 0 and is_subsequence([0, 2, 0], values) and values[-1] > 0
          and max(values) <= 2,
          f"the players counter followed joins and leaves: {' -> '.join(map(str, values))}")


def stalled_loop_goes_unhealthy(level):
    sidecar = AgonesSidecar(initial_delay_s=1.0, period_s=5.0, failure_threshold=3).start()
    env = base_env(AGONES_SDK_HTTP_PORT=str(sidecar.port), HOWL_TEST_STALL_AFTER_S="4")
    server, port = start_server(level, env)
    try:
        sidecar.wait_for("/ready", timeout=5)
        stall_line = server.wait_for_line(r" test stall: ticking stops", timeout=10)
        # Three failed 5 s checks after the last ping: within about 20 s of the stall.
        deadline = time.monotonic() + 25
        while sidecar.state != "Unhealthy" and time.monotonic() < deadline:
            time.sleep(0.1)
        check(sidecar.state == "Unhealthy", "the sidecar marked the stalled GameServer Unhealthy")
        pings = sidecar.requests("/health")
        stall_wall = log_time(stall_line)
        check(len(pings) >= 2, f"{len(pings)} pings while the loop ticked")
        late = [p for p in pings if p["wall"] > stall_wall + 0.5]
        check(not late, f"no ping after the loop stopped ticking ({len(late)} late)")
        quiet = sidecar.unhealthy_at - pings[-1]["t"]
        check(quiet >= 10.0, f"no ping for {quiet:.1f} s before Unhealthy (two periods at least)")

        server.proc.send_signal(signal.SIGTERM)
        rc = server.wait(timeout=10)
        check(rc == 0, f"the stalled server still exits 0 on SIGTERM (got {rc})")
        check(len(sidecar.requests("/shutdown")) == 1, "and sends Shutdown")
    finally:
        server.kill()
        sidecar.stop()


def late_sidecar_alpha_api_and_sigterm(level):
    sdk_port = free_tcp_port()
    server, port = start_server(level, base_env(AGONES_SDK_HTTP_PORT=str(sdk_port)),
                          "--agones-api", "v1alpha1")
    sidecar = None
    try:
        server.wait_for_line(r" agones ready retrying: .*cannot connect", timeout=5)
        time.sleep(1.0)
        sidecar = AgonesSidecar(port=sdk_port, api="v1alpha1").start()
        up = time.monotonic()
        ready = sidecar.wait_for("/ready", timeout=6)[0]
        check(ready["status"] == 200, f"Ready got through {ready['t'] - up:.2f} s after the "
              "sidecar came up")
        line = server.wait_for_line(r" agones ready attempts=\d+", timeout=5)
        attempts = int(re.search(r"attempts=(\d+)", line).group(1))
        check(attempts >= 2, f"the server retried Ready ({attempts} attempts)")
        counter = sidecar.wait_for("/v1alpha1/counters/players", timeout=5)[0]
        check(counter["status"] == 200 and counter["body"] == {"count": "0"},
              f"the counter went to the v1alpha1 path: {counter['raw']}")
        sidecar.wait_for("/health", timeout=5)

        start = time.monotonic()
        server.proc.send_signal(signal.SIGTERM)
        rc = server.wait(timeout=10)
        elapsed = time.monotonic() - start
        check(rc == 0, f"server exited 0 on SIGTERM (got {rc})")
        check(elapsed < 3.0, f"within 3 s ({elapsed:.2f} s)")
        shutdowns = sidecar.requests("/shutdown")
        check(len(shutdowns) == 1 and sidecar.records[-1]["path"] == "/shutdown",
              "SIGTERM sent Shutdown, the last request")
        check(not [r for r in sidecar.records if r["path"].startswith("/v1beta1")],
              "nothing went to the v1beta1 path")
    finally:
        server.kill()
        if sidecar is not None:
            sidecar.stop()


def rounds_without_agones(level):
    server, port = start_server(level, base_env(), "--rounds", "1", "--intermission", "0.5")
    bots = start_bots(port, level, 2, 30)
    try:
        rc = server.wait(timeout=30)
        check(rc == 0, f"without Agones, --rounds 1 ends the server with 0 (got {rc})")
        check(" agones " not in server.stdout(), "and it never spoke to Agones")
        check('shutdown reason="the match is over" clients=2' in server.stdout(),
              "it tells its players the match is over")
        # A match that ended as planned is no failure for the players in it.
        brc = bots.wait(timeout=15)
        check(brc == 0, f"howl-bot exits 0 when the server ends the match (got {brc}: "
                        f"{bots.stderr()[-300:]})")
    finally:
        bots.kill()
        server.kill()


def bad_settings(level):
    def run(flags, env):
        p = subprocess.run([SERVER, "--port", "0", "--level", level, *flags],
                           capture_output=True, text=True, timeout=20, env=env)
        return p.returncode, p.stdout + p.stderr

    for value in ("abc", "0", "70000", "", "93 58"):
        rc, out = run([], base_env(AGONES_SDK_HTTP_PORT=value))
        check(rc != 0 and rc < 128 and "AGONES_SDK_HTTP_PORT" in out and " start " not in out,
              f"AGONES_SDK_HTTP_PORT={value!r} is refused before starting (exit {rc})")
    for flags, expect in [(["--agones", "--agones-api", "v2"], "--agones-api"),
                          (["--rounds", "0"], "--rounds"),
                          (["--rounds", "x"], "--rounds"),
                          (["--agones", "--agones-player-counter", "a/b"],
                           "--agones-player-counter")]:
        rc, out = run(flags, base_env())
        check(rc != 0 and rc < 128 and expect in out,
              f"howl-server {' '.join(flags)} exits {rc} naming {expect}")
    rc, out = run([], base_env(HOWL_TEST_STALL_AFTER_S="-1"))
    check(rc != 0 and rc < 128 and "HOWL_TEST_STALL_AFTER_S" in out,
          f"a bad HOWL_TEST_STALL_AFTER_S is refused (exit {rc})")


with tempfile.TemporaryDirectory() as tmp:
    level = make_level(tmp)
    bad_settings(level)
    rounds_counter_and_shutdown(level)
    late_sidecar_alpha_api_and_sigterm(level)
    rounds_without_agones(level)
    stalled_loop_goes_unhealthy(level)
