#!/usr/bin/env python3
"""Runs a command in a fresh Xvfb, as `xvfb-run -a -s "SERVER ARGS" COMMAND...` does, except that
Xvfb picks a free display itself (-displayfd) instead of the script guessing one, so tests that
run in parallel never race for a display number. Exits with the command's status; Xvfb and the
command end with this process even when it is killed."""

import ctypes
import os
import select
import signal
import subprocess
import sys

PR_SET_PDEATHSIG = 1


def die_with_parent():
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)


def main(argv):
    server_args = []
    i = 0
    while i < len(argv) and argv[i].startswith("-"):
        if argv[i] == "-a":  # xvfb-run's "any free display": always so here
            i += 1
        elif argv[i] == "-s" and i + 1 < len(argv):
            server_args = argv[i + 1].split()
            i += 2
        elif argv[i] == "--":
            i += 1
            break
        else:
            print(f"xvfb_exec: unknown option {argv[i]}", file=sys.stderr)
            return 2
    command = argv[i:]
    if not command:
        print("xvfb_exec: no command", file=sys.stderr)
        return 2
    read_fd, write_fd = os.pipe()
    xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(write_fd), "-nolisten", "tcp", *server_args],
                            pass_fds=(write_fd,), stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            preexec_fn=die_with_parent)
    os.close(write_fd)
    display = b""
    try:
        while not display.endswith(b"\n"):
            ready, _, _ = select.select([read_fd], [], [], 20)
            chunk = os.read(read_fd, 16) if ready else b""
            if not chunk:
                print("xvfb_exec: Xvfb did not start", file=sys.stderr)
                return 1
            display += chunk
        env = dict(os.environ, DISPLAY=":" + display.decode().strip())
        child = subprocess.Popen(command, env=env, preexec_fn=die_with_parent)
        # Passed on, as a shell passes them to its foreground job.
        for sig in (signal.SIGTERM, signal.SIGINT):
            signal.signal(sig, lambda s, _f: child.send_signal(s))
        rc = child.wait()
        return rc if rc >= 0 else 128 - rc
    finally:
        os.close(read_fd)
        xvfb.terminate()
        try:
            xvfb.wait(timeout=5)
        except subprocess.TimeoutExpired:
            xvfb.kill()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
