"""SIGTERM (and SIGINT) with clients connected: every client is told the server is shutting down,
and the server exits 0 within 1 s."""

import shutil
import signal
import tempfile
import time

import howl_testlib
from howl_testlib import Process, check, parse_args, start_server
import os

args = parse_args()
for sig in (signal.SIGTERM, signal.SIGINT):
    server = start_server(args.bin_dir)
    port = server.port
    bots = Process([os.path.join(args.bin_dir, "howl-bot"), "--connect", f"127.0.0.1:{port}",
                    "--count", "3", "--duration", "30", "--report", "json"], "bots")
    try:
        for i in range(3):
            server.wait_for_line(rf" join id=\d+ name=bot-{i} ", timeout=10)
        start = time.time()
        server.proc.send_signal(sig)
        rc = server.wait(timeout=5)
        elapsed = time.time() - start
        check(rc == 0, f"server exit code 0 after {signal.Signals(sig).name} (got {rc})")
        check(elapsed < 1.0, f"server exited within 1 s ({elapsed:.3f} s)")
        check("shutdown reason=\"server is shutting down\" clients=3" in server.stdout(),
              "server told its three clients")
        bots_rc = bots.wait(timeout=40)
        check(bots_rc != 0, "the bots noticed they were dropped")
        told = bots.stderr().count("refused: server is shutting down")
        check(told == 3, f"all three bots were told why ({told})")
    finally:
        server.kill()
        bots.kill()

# The graphical client under Xvfb: a server that shuts down ends the game in order: the client
# says "server shut down" and stays open on the screen that says so (its picture and buttons:
# integration.connection_lifecycle.shutdown).
xvfb = howl_testlib.xvfb_run()
check_bin = os.path.join(args.bin_dir, "howl-check")
if xvfb and os.path.exists(check_bin):
    server = start_server(args.bin_dir)
    port = server.port
    env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1", XDG_CONFIG_HOME=tempfile.mkdtemp())
    if "ASAN_OPTIONS" in env:
        env["ASAN_OPTIONS"] += ":detect_leaks=0"  # Mesa's unattributable allocations
    client = Process([xvfb, "-a", "-s", "-screen 0 320x240x24", check_bin, "--connect",
                      f"127.0.0.1:{port}", "--frames", "100000", "--width", "320",
                      "--height", "240"], "client", env=env)
    try:
        server.wait_for_line(r" join id=\d+ name=", timeout=60)
        server.proc.send_signal(signal.SIGTERM)
        check(server.wait(timeout=5) == 0, "server exit code 0")
        client.wait_for_line(r"^howl: server shut down: ", timeout=10)
        client.wait_for_line(r"^howl: screen connection shut-down", timeout=10)
        time.sleep(0.5)
        check(client.proc.poll() is None,
              "the client stays open on the server-shut-down screen instead of closing")
    finally:
        server.kill()
        client.kill()
else:
    print("skip: the graphical client's shutdown (no xvfb-run or howl-check)")
