"""howl-server + howl-bot --count 4 for ~15 s: all connect and stay, at least one target is
activated, and the bot report's scores match the server's log."""

import os
import signal

from howl_testlib import check, parse_args, run_bots, server_scores, start_server

args = parse_args()
server = start_server(args.bin_dir)
port = server.port
try:
    rc, report, bots = run_bots(args.bin_dir, port, 4, 15, "--seed", "3", "--bot-skill", "1")
    print(bots.stderr()[-2000:])
    check(report is not None, "bots printed a JSON report")
    check(rc == 0, f"howl-bot exited 0 (got {rc})")
    check(len(report["bots"]) == 4, "four bots in the report")
    for b in report["bots"]:
        check(b["connected"], f"{b['name']} stayed connected")
        check(b["snapshots"] > 300, f"{b['name']} received {b['snapshots']} snapshots")
        for key in ("score", "shots", "hits", "rtt_ms", "bytes_in_per_s", "bytes_out_per_s"):
            check(key in b, f"{b['name']} reports {key}")
    # Every laser a bot draws for its own shot starts at the gun it predicted; over loopback the
    # prediction is exact, so each one is within 1 cm of the origin the server fired from.
    t = report["totals"]
    print(f"beam origins: {t['beam_origins_checked']} checked, worst "
          f"{1000 * t['beam_origin_error_max_m']:.3f} mm from the server's")
    check(t["beam_origins_checked"] >= 1 and t["beam_origins_checked"] == t["shots"],
          f"every answered shot's beam origin was compared ({t['beam_origins_checked']} of "
          f"{t['shots']})")
    check(t["beam_origin_error_max_m"] <= 0.01,
          f"beam origins within 1 cm of the server's ({t['beam_origin_error_max_m']:.4f} m)")
    total = report["totals"]["score"]
    check(total >= 1, f"at least one target was activated (total score {total})")

    server.proc.send_signal(signal.SIGTERM)
    check(server.wait(timeout=5) == 0, "server exited 0 on SIGTERM")
    logged = server_scores(server.stdout())
    for b in report["bots"]:
        check(logged.get(b["name"], 0) == b["score"],
              f"{b['name']}: report score {b['score']} == server log {logged.get(b['name'], 0)}")
    check(sum(logged.values()) == total, "server's total equals the bots' total")
    print("server log tail:\n" + "\n".join(server.stdout().splitlines()[-5:]))
finally:
    server.kill()
