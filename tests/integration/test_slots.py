"""A slot is free the moment its player is gone. On a 2-player server, one of two bots is killed
with SIGKILL (no disconnect reaches the server): the server notices the silence, logs the drop
and the leave with their reason, and admits a new player within 2.5 s of the kill (the silence
timeout is 1.75 s, plus up to a tick and the new bot's start and handshake). A bot that leaves
normally frees its slot at once too."""

import os
import signal
import time

from howl_testlib import Process, check, parse_args, start_server

args = parse_args()
with open(os.path.join(args.bin_dir, "howl-server"), "rb") as f:
    # Timing is the point here, but sanitizers slow start-up and the handshake several times:
    # the sanitized pass checks the order of events and not the 2.5 s.
    SANITIZED = b"AddressSanitizer" in f.read()


def bot(port, name, duration):
    return Process([os.path.join(args.bin_dir, "howl-bot"), "--connect", f"127.0.0.1:{port}",
                    "--count", "1", "--duration", str(duration), "--name", name, "--quiet",
                    "--connect-timeout", "2"], name)


server = start_server(args.bin_dir, "--max-players", "2", "--idle-timeout", "3")
port = server.port
procs = []
try:
    stay = bot(port, "stay", 30)
    doomed = bot(port, "doomed", 30)
    procs += [stay, doomed]
    server.wait_for_line(r" join id=\d+ name=stay-0", timeout=10)
    server.wait_for_line(r" join id=\d+ name=doomed-0", timeout=10)
    time.sleep(0.5)
    doomed.proc.send_signal(signal.SIGKILL)
    killed_at = time.monotonic()
    doomed.wait(timeout=5)

    # Keep trying to join, as an impatient player would, until one attempt gets in.
    joined_at = None
    attempts = 0
    while joined_at is None and time.monotonic() - killed_at < 15:
        attempts += 1
        newcomer = bot(port, f"new{attempts}", 2)
        procs.append(newcomer)
        deadline = time.monotonic() + 3
        while time.monotonic() < deadline and newcomer.proc.poll() is None:
            if any(f"name=new{attempts}-0" in l and " join " in l for l in server.out_lines):
                joined_at = time.monotonic()
                break
            time.sleep(0.02)
    log = server.stdout()
    check(joined_at is not None, f"a new player got in after the kill ({attempts} attempts)")
    waited = joined_at - killed_at
    print(f"admitted {waited:.2f} s after the kill, attempt {attempts}")
    check(" drop id=" in log and 'reason="connection timed out"' in log,
          "the killed bot is dropped as timed out")
    check(any("leave" in l and "name=doomed-0" in l and "timed out" in l for l in log.splitlines()),
          "its leave gives the reason")
    if not SANITIZED:
        check(waited <= 2.5, f"the slot was free within 2.5 s of the kill ({waited:.2f} s)")
    check(stay.proc.poll() is None, "the other player is still playing")

    # A normal leave: the newcomer quits after 2 s; another gets in at once.
    for p in procs[2:]:
        p.wait(timeout=10)
    late = bot(port, "late", 1)
    procs.append(late)
    check(late.wait(timeout=10) == 0, "a player joins right after another one left")
finally:
    for p in procs:
        if p.proc.poll() is None:
            p.proc.kill()
    server.kill()
