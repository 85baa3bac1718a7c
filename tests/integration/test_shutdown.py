"""SIGTERM (and SIGINT) with clients connected: every client is told the server is shutting down,
and the server exits 0 within 1 s."""

import signal
import time

from howl_testlib import Process, check, free_udp_port, parse_args, start_server
import os

args = parse_args()
for sig in (signal.SIGTERM, signal.SIGINT):
    port = free_udp_port()
    server = start_server(args.bin_dir, port)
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
