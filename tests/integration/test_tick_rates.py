"""Every tick rate plays: a real howl-server at --tick-rate 30, 60 and 128 with 8 real howl-bots
over loopback for 20 s each. The bots tick at the rate the server's Welcome gives, so the server
refuses none of their inputs as ahead of their clock; their own shots agree with the server's
verdicts; prediction reconciles to the millimetre; and the scores they report are the scores the
server logged (the bots report only once the server has answered their last shot)."""

import math
import os
import re
import signal

from howl_testlib import check, parse_args, run_bots, server_scores, start_server

args = parse_args()
with open(os.path.join(args.bin_dir, "howl-server"), "rb") as f:
    SANITIZED = b"AddressSanitizer" in f.read()


def binomial_tail(n, k, p):
    """P(X >= k) for X ~ Binomial(n, p)."""
    return sum(math.comb(n, i) * p**i * (1 - p)**(n - i) for i in range(k, n + 1))


total_hits = total_confirmed = 0
# Each rate is its own CTest test (--part 30, 60 or 128), so the three run side by side.
rates = (30, 60, 128) if args.part is None else (int(args.part),)
for rate in rates:
    server = start_server(args.bin_dir, "--max-per-address", "0", "--tick-rate", str(rate),
                          "--snapshot-rate", str(min(rate, 30)), "--intermission", "1")
    port = server.port
    try:
        rc, report, bots = run_bots(args.bin_dir, port, 8, 20, "--seed", str(rate), "--quiet",
                                    "--bot-skill", "1")
        server.proc.send_signal(signal.SIGTERM)
        check(server.wait(timeout=5) == 0, f"{rate} Hz: server exited 0")
    finally:
        server.kill()
    check(rc == 0 and report is not None and report["totals"]["connected"],
          f"{rate} Hz: all 8 bots stayed connected ({bots.stderr()[-500:] if rc else ''})")
    log = server.stdout()
    stats = re.search(r" stats .*", log).group(0)
    future = int(re.search(r"input_from_future=(\d+)", stats).group(1))
    rejected = int(re.search(r"rejected=(\d+)", stats).group(1))
    check(future == 0, f"{rate} Hz: no input refused as ahead of the client's clock ({future})")
    check(rejected == 0, f"{rate} Hz: honest bots make no violations at all ({rejected})")
    t = report["totals"]
    check(t["bots_with_unanswered_shots"] == 0,
          f"{rate} Hz: the server answered every bot's last shot before the report")
    logged = server_scores(log)
    for b in report["bots"]:
        check(logged.get(b["name"], 0) == b["score"],
              f"{rate} Hz: {b['name']} report score {b['score']} == server log "
              f"{logged.get(b['name'], 0)}")
    hits, confirmed = t["client_view_hits"], t["client_view_hits_confirmed"]
    print(f"figures at {rate} Hz: hit agreement {confirmed}/{hits}"
          f" = {confirmed / hits if hits else float('nan'):.4f}; reconciliation error mean "
          f"{1000 * t['prediction_error_mean_m']:.3f} mm max {1000 * t['prediction_error_max_m']:.1f}"
          f" mm; down {t['bytes_in_per_s_mean']:.0f} B/s, up {t['bytes_out_per_s_mean']:.0f} B/s")
    check(hits >= 40, f"{rate} Hz: enough shots hit on the bots' own views to judge ({hits})")
    total_hits += hits
    total_confirmed += confirmed
    if SANITIZED:
        continue  # the sanitizers slow every process several times: figures in the normal build
    # One-sided binomial bound: a build whose true agreement is 99% shows this many misses or
    # more with probability under 1/1000, so this fails less than once in 1,000 runs of a correct
    # build (on loopback a correct build misses far less than 1% of the time).
    misses = hits - confirmed
    tail = binomial_tail(hits, misses, 0.01)
    check(tail >= 0.001, f"{rate} Hz: {misses} misses of {hits} are consistent with >= 99% "
                         f"agreement (P = {tail:.2g})")
    check(t["prediction_error_mean_m"] < 0.001,
          f"{rate} Hz: reconciliation error mean below 1 mm ({t['prediction_error_mean_m']:.6f} m)")

print(f"figures over all rates: hit agreement {total_confirmed}/{total_hits}"
      f" = {total_confirmed / max(total_hits, 1):.4f}")
