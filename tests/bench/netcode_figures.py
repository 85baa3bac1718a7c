"""Prints the netcode figures from real processes: bandwidth per client with 16 and 64 moving
bots and with 16 idle ones (loopback), and, through howl-netsim at 150 ms RTT (+-30 ms jitter each
way, 5% loss, 1% dup, 1% reorder), hit agreement with and without lag compensation,
reconciliation error and interpolation underruns.

  python3 tests/bench/netcode_figures.py --bin-dir build/bin --source-dir .
"""

import os
import signal
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "integration"))
from howl_testlib import (parse_args, run_bots, start_netsim,  # noqa: E402
                          start_server, stop_netsim)

args = parse_args()


def run(bots, seconds, bot_flags=(), server_flags=(), netsim=None):
    server = start_server(args.bin_dir, "--max-players", "64", "--max-per-address", "0",
                          *server_flags)
    port = server.port
    proxy = None
    target = port
    try:
        if netsim:
            proxy, target = start_netsim(args.bin_dir, port, *netsim)
        rc, report, _ = run_bots(args.bin_dir, target, bots, seconds, "--quiet", "--bot-skill", "1",
                                 *bot_flags)
        if proxy:
            stop_netsim(proxy)
        server.proc.send_signal(signal.SIGTERM)
        server.wait(timeout=5)
        stats = [l for l in server.stdout().splitlines() if " stats " in l]
        return rc, report["totals"], stats[-1] if stats else ""
    finally:
        if proxy:
            proxy.kill()
        server.kill()


def kb(x):
    return f"{x / 1000:.2f} KB/s"


for count, flags, label in ((16, (), "16 moving"), (64, (), "64 moving"),
                            (16, ("--idle",), "16 idle")):
    rc, t, stats = run(count, 15, flags)
    print(f"{label}: down {kb(t['bytes_in_per_s_mean'])} per client (snapshot payload "
          f"{kb(t['snapshot_payload_bytes_per_s_mean'])}), up {kb(t['bytes_out_per_s_mean'])}, "
          f"connected={t['connected']}")

bad = ("--latency", "75", "--jitter", "30", "--loss", "5", "--dup", "1", "--reorder", "1",
       "--seed", "5")
for label, server_flags in (("with lag compensation", ()),
                            ("without lag compensation", ("--no-lag-compensation",))):
    rc, t, _ = run(8, 30, ("--seed", "11"), server_flags, bad)
    print(f"150 ms / 5% loss, 8 bots, {label}: hits on the shooters' views "
          f"{t['client_view_hits']}, also hits on the server {t['client_view_hits_confirmed']} "
          f"({100 * t['hit_agreement']:.1f}%); reconciliation error mean "
          f"{1000 * t['prediction_error_mean_m']:.2f} mm, max {1000 * t['prediction_error_max_m']:.1f}"
          f" mm; underruns {t['interpolation_underruns_per_min']:.2f}/min; "
          f"down {kb(t['bytes_in_per_s_mean'])}, up {kb(t['bytes_out_per_s_mean'])}; "
          f"connected={t['connected']}")
