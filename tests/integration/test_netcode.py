"""Netcode under a bad network: howl-server and 8 bots through howl-netsim at 150 ms RTT
(+-30 ms jitter each way), 5% loss, 1% duplication, 1% reordering for ~20 s: every bot stays
connected, the scores in the bot report match the server's log, and the figures the game is judged
by are printed: hit agreement (lag compensation), reconciliation error, interpolation underruns,
bandwidth. Then 250 ms RTT with 25% loss: still connected."""

import math
import os
import signal

from howl_testlib import (check, parse_args, run_bots, server_scores, start_netsim,
                          start_server, stop_netsim)

args = parse_args()
# Under AddressSanitizer every process runs several times slower, which skews timing (views lag
# further behind than the 250 ms rewind cap allows). The timing figures are asserted in the
# normal build; the sanitized pass checks connectivity, scores and memory safety.
with open(os.path.join(args.bin_dir, "howl-server"), "rb") as f:
    SANITIZED = b"AddressSanitizer" in f.read()


def play(latency, jitter, loss, seconds, bots=8, server_flags=(), bot_flags=(), netsim_flags=()):
    server = start_server(args.bin_dir, "--max-per-address", "0", *server_flags)
    port = server.port
    netsim, proxy_port = start_netsim(args.bin_dir, port, "--latency", str(latency), "--jitter",
                                      str(jitter), "--loss", str(loss), "--dup", "1", "--reorder",
                                      "1", "--seed", "5", *netsim_flags)
    try:
        rc, report, _ = run_bots(args.bin_dir, proxy_port, bots, seconds, "--seed", "11",
                                 "--quiet", "--bot-skill", "1", *bot_flags)
        net = stop_netsim(netsim)
        server.proc.send_signal(signal.SIGTERM)
        check(server.wait(timeout=5) == 0, "server exited 0")
        return rc, report, server.stdout(), net
    finally:
        netsim.kill()
        server.kill()


def loss5():
    rc, report, log, net = play(75, 30, 5, 20)
    t = report["totals"]
    check(rc == 0 and t["connected"], "150 ms / 5% loss: all 8 bots stayed connected")
    logged = server_scores(log)
    for b in report["bots"]:
        check(logged.get(b["name"], 0) == b["score"],
              f"{b['name']}: report score {b['score']} == server log {logged.get(b['name'], 0)}")
    print(f"figures: hit agreement {t['client_view_hits_confirmed']}/{t['client_view_hits']} "
          f"= {t['hit_agreement']}; prediction error mean {t['prediction_error_mean_m']:.4f} m "
          f"max {t['prediction_error_max_m']:.4f} m; underruns {t['interpolation_underruns_per_min']:.2f}"
          f"/min; down {t['bytes_in_per_s_mean']:.0f} B/s, up {t['bytes_out_per_s_mean']:.0f} B/s; "
          f"netsim loss up {net['up']['dropped_loss']}/{net['up']['received']}")
    check(t["client_view_hits"] >= 20, f"enough shots hit on the shooters' views ({t['client_view_hits']})")
    if not SANITIZED:
        # One-sided binomial bound: a build whose true agreement is 97% shows this many misses or
        # more with probability under 1/1000, so this fails less than once in 1,000 runs of a correct
        # build. (The in-process test measures the exact figure, 99.9%, over 5,000 hits.)
        hits, misses = t["client_view_hits"], t["client_view_hits"] - t["client_view_hits_confirmed"]
        tail = sum(math.comb(hits, i) * 0.03**i * 0.97**(hits - i) for i in range(misses, hits + 1))
        check(tail >= 0.001, f"{misses} misses of {hits} are consistent with >= 97% agreement "
                             f"(P = {tail:.2g})")
        check(t["prediction_error_mean_m"] < 0.01, "own-player reconciliation error stays near zero")
        # Typically 1-5 per minute here, more when the machine stalls; broken interpolation or clock
        # sync gives one nearly every snapshot (about 1800 per minute).
        check(t["interpolation_underruns_per_min"] < 30, "remote players rarely run out of snapshots")


def loss25():
    # "Stays connected": the bots join over the 250 ms link, then 25% loss each way starts. (Joining
    # through 25% loss can take ENet's doubling retransmission timeouts tens of seconds.) The default
    # silence timeout holds: the bots' inputs keep them heard.
    rc, report, log, net = play(125, 30, 25, 15, bots=4, netsim_flags=("--loss-after", "4"))
    for b in report["bots"]:
        if not b["connected"]:
            print(f"{b['name']}: {b.get('failure')}; server log: " +
                  " | ".join(l for l in log.splitlines() if b["name"] in l or "drop" in l))
    check(rc == 0 and report["totals"]["connected"], "250 ms / 25% loss: all 4 bots stayed connected")
    print(f"figures at 25% loss: hit agreement {report['totals']['hit_agreement']}, underruns "
          f"{report['totals']['interpolation_underruns_per_min']:.2f}/min")


# Each link is its own CTest test (--part loss5 or loss25), so both run side by side.
parts = {"loss5": loss5, "loss25": loss25}
for name in ([args.part] if args.part else parts):
    parts[name]()
