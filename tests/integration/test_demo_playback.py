"""howl --demo in the real client under Xvfb (howl-check, fixed 1/60 s steps): a demo recorded
by a bot watching four playing bots is played back from two seek positions. Both runs exit 0,
--stats reports the playback's animation of every recorded player with no non-finite tick, and
the two pictures differ (the players moved between the two moments). A garbage file given to
--demo gives one line on stderr and exit 2; a demo cut short plays, saying where it ends.
HOWL_KEEP_SCREENSHOT=DIR keeps the pictures (demo_seek_S.png for each seek S)."""

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import howl_testlib as lib  # noqa: E402
from test_client_screenshot import expect, run_client  # noqa: E402

args = lib.parse_args()
xvfb = lib.xvfb_run()
expect(xvfb is not None, "xvfb-run is installed")
check = os.path.join(args.bin_dir, "howl-check")

with tempfile.TemporaryDirectory() as tmp:
    demo = os.path.join(tmp, "watch.howldemo")
    server = lib.Process([os.path.join(args.bin_dir, "howl-server"), "--port", "0",
                          "--no-discovery"], "server")
    port = lib.bound_port(server)
    try:
        server.wait_for_line(r" start ", timeout=10)
        watcher = lib.Process([os.path.join(args.bin_dir, "howl-bot"), "--connect",
                               f"127.0.0.1:{port}", "--count", "1", "--duration", "13", "--idle",
                               "--quiet", "--name", "watch", "--record", demo], "watcher")
        server.wait_for_line(r"watch-0", timeout=10)
        players = lib.Process([os.path.join(args.bin_dir, "howl-bot"), "--connect",
                               f"127.0.0.1:{port}", "--count", "4", "--duration", "11", "--quiet",
                               "--seed", "4"], "players")
        expect(players.wait(timeout=60) == 0, "the playing bots stayed connected")
        expect(watcher.wait(timeout=60) == 0, f"the watcher recorded: {watcher.stderr()}")
    finally:
        server.kill()

    # The seek positions come from the demo's own length: a watcher starved on a loaded machine
    # records less than its --duration, and a seek past the last packet shows a view that no
    # longer moves.
    report = subprocess.run([os.path.join(args.bin_dir, "howl-demo"), demo, "--report", "json"],
                            capture_output=True, text=True, timeout=120)
    expect(report.returncode == 0, f"howl-demo read the demo: {report.stderr}")
    duration = json.loads(report.stdout)["duration_s"]
    expect(duration >= 8.0, f"the watcher recorded {duration:.1f} s (at least 8 s)")
    early, late = 3, int(duration * 0.75)
    print(f"ok: the demo lasts {duration:.1f} s; seeking to {early} s and {late} s")
    rows = {}
    for seek in (early, late):
        out, rows[seek] = run_client(check, xvfb, tmp, f"demo_seek_{seek}",
                                     ["--demo", demo, "--seek", str(seek), "--frames", "30"])
        m = re.search(r"animation fidelity over (\d+) players, (\d+) ticks: .* (\d+) non-finite",
                      out)
        expect(m is not None, f"seek {seek}: --stats printed the animation's fidelity")
        expect(int(m.group(1)) >= 4 and int(m.group(3)) == 0,
               f"seek {seek}: {m.group(1)} players animated (at least the four playing), "
               f"{m.group(3)} non-finite ticks")
        print(f"ok: seek {seek}: {m.group(1)} players, {m.group(2)} ticks animated")
    a, b = rows[early], rows[late]
    changed = sum(1 for ra, rb in zip(a, b) for pa, pb in zip(ra, rb)
                  if max(abs(pa[i] - pb[i]) for i in range(3)) > 30)
    share = changed / (1280 * 720)
    expect(share > 0.002, f"the two seek positions show different moments ({share:.2%} changed)")
    print(f"ok: the pictures at {early} s and {late} s differ in {share:.2%} of pixels")

    with open(demo, "rb") as f:
        data = f.read()
    bad = {"garbage": bytes((i * 37 + 11) & 0xFF for i in range(3000))}
    env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1", XDG_CONFIG_HOME=tmp)
    if "ASAN_OPTIONS" in env:
        # As in run_client: Mesa's driver leaves two small allocations LeakSanitizer cannot
        # attribute; the playback that opens a window (the demo cut short) would trip on them.
        env["ASAN_OPTIONS"] += ":detect_leaks=0"
    for name, content in bad.items():
        path = os.path.join(tmp, name.replace(" ", "_") + ".howldemo")
        with open(path, "wb") as f:
            f.write(content)
        proc = subprocess.run([xvfb, "-a", "-s", "-screen 0 640x360x24", check, "--demo", path,
                               "--frames", "5"], env=env, capture_output=True, text=True,
                              timeout=60)
        lines = [line for line in proc.stderr.splitlines() if line.startswith("howl")]
        expect(proc.returncode == 2, f"{name}: exit 2 ({proc.returncode}): {proc.stderr}")
        expect(len(lines) == 1, f"{name}: one line on stderr: {proc.stderr!r}")
        print(f"ok: {name}: exit 2, {lines[0]}")
    # Cut short, as a killed writer leaves it: played to its last whole record, saying so once.
    path = os.path.join(tmp, "cut_short.howldemo")
    with open(path, "wb") as f:
        f.write(data[: len(data) // 2])
    proc = subprocess.run([xvfb, "-a", "-s", "-screen 0 640x360x24", check, "--demo", path,
                           "--frames", "5"], env=env, capture_output=True, text=True, timeout=60)
    lines = [line for line in proc.stderr.splitlines() if line.startswith("howl")]
    expect(proc.returncode == 0, f"cut short: played, exit 0 ({proc.returncode}): {proc.stderr}")
    expect(len(lines) == 1 and "cut short at byte" in lines[0] and "playing what it holds" in lines[0],
           f"cut short: one line saying where: {proc.stderr!r}")
    print(f"ok: cut short: played, {lines[0] if lines else ''}")
    print("demo playback: ok")
