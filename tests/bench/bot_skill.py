"""Bot skill, measured in real matches: for each --bot-skill level, a real howl-server and one
real howl-bot process of --bots bots at that skill over loopback play until --rounds rounds have
ended; then one bot at --strong against one at --weak (two howl-bot processes) for --h2h-rounds
rounds. Prints round length (mean, min, max seconds, from the server's log: a round's start, or
the last bot's join for the first, to its end) and hit rate (the bots' report: hits / shots the
server answered), and who scored more in each head-to-head round.

    python3 tests/bench/bot_skill.py --bin-dir build/bin [--skills 0.2 0.5 0.8 1.0] [--rounds 3]

The matches run side by side (they are real-time and light), so the whole run takes about as long
as the slowest skill's rounds (a few minutes at 0.2)."""

import argparse
import datetime
import json
import os
import re
import signal
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "integration"))
from howl_testlib import Process, bound_port  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--bin-dir", required=True)
parser.add_argument("--skills", type=float, nargs="+", default=[0.2, 0.5, 0.8, 1.0])
parser.add_argument("--bots", type=int, default=3, help="bots per skill level")
parser.add_argument("--rounds", type=int, default=3, help="rounds per skill level")
parser.add_argument("--strong", type=float, default=1.0)
parser.add_argument("--weak", type=float, default=0.3)
parser.add_argument("--h2h-rounds", type=int, default=5)
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--intermission", type=float, default=1.0, help="seconds between rounds")
parser.add_argument("--timeout", type=float, default=1800.0, help="seconds any match may take")
args = parser.parse_args()

LOG_TIME = re.compile(r"^(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d+)Z ")


def log_time(line):
    m = LOG_TIME.match(line)
    return datetime.datetime.fromisoformat(m.group(1)).timestamp() if m else None


class Match:
    """A howl-server and its howl-bot processes (name prefix -> skill), playing until `rounds`
    rounds have ended."""

    def __init__(self, label, groups, rounds):
        self.label, self.groups, self.rounds = label, groups, rounds
        self.server = Process([os.path.join(args.bin_dir, "howl-server"), "--port", "0",
                               "--intermission", str(args.intermission), "--no-discovery"],
                              f"server {label}")
        self.port = bound_port(self.server)
        self.bots = []
        for i, (prefix, skill, count) in enumerate(groups):
            self.bots.append(Process(
                [os.path.join(args.bin_dir, "howl-bot"), "--connect", f"127.0.0.1:{self.port}",
                 "--count", str(count), "--duration", str(args.timeout), "--report", "json",
                 "--quiet", "--name", prefix, "--bot-skill", str(skill),
                 "--seed", str(args.seed + i)], f"bots {label} {prefix}"))
        self.done = False
        self.reports = []

    def ended(self):
        lines = list(self.server.out_lines)
        return sum(1 for line in lines if re.search(r" round \d+ ended", line))

    def finish(self):
        for b in self.bots:
            b.proc.send_signal(signal.SIGTERM)
        for b in self.bots:
            b.wait(timeout=30)
            out = b.stdout()
            self.reports.append(json.loads(out[out.index("{"):]) if "{" in out else None)
        self.server.proc.send_signal(signal.SIGTERM)
        self.server.wait(timeout=10)
        self.done = True

    def kill(self):
        for p in self.bots + [self.server]:
            p.kill()

    def rounds_played(self):
        """[(seconds, {name: round score})] for each round that ended."""
        expected = sum(count for _, _, count in self.groups)
        joins, start, out = [], None, []
        for line in self.server.out_lines:
            t = log_time(line)
            if " join id=" in line:
                joins.append(t)
            m = re.search(r" round (\d+) (started|ended)(?: scores=(\S*))?", line)
            if not m:
                continue
            if m.group(2) == "started":
                start = t
            elif start is not None:
                # The first round started with the server, before the bots were in.
                begin = max(start, joins[expected - 1]) if len(joins) >= expected else start
                scores = {}
                for item in filter(None, (m.group(3) or "").split(",")):
                    name, points = item.rsplit(":", 1)
                    scores[name] = int(points)
                out.append((t - begin, scores))
                start = None
        return out[:self.rounds]


matches = [Match(f"skill {s}", [("s", s, args.bots)], args.rounds) for s in args.skills]
h2h = Match("head-to-head", [("strong", args.strong, 1), ("weak", args.weak, 1)], args.h2h_rounds)
everything = matches + [h2h]
deadline = time.time() + args.timeout
try:
    while not all(m.done for m in everything):
        if time.time() > deadline:
            print("FAIL: the matches did not reach their rounds in time")
            sys.exit(1)
        for m in everything:
            if not m.done and m.ended() >= m.rounds:
                m.finish()
        time.sleep(0.2)
finally:
    for m in everything:
        m.kill()

print(f"{args.bots} howl-bots per skill level, one howl-server each, loopback; "
      f"{args.intermission:g} s intermission\n")
print("| skill | rounds | round mean s | min s | max s | hits / shots | hit rate |")
print("|---|---|---|---|---|---|---|")
for s, m in zip(args.skills, matches):
    lengths = [t for t, _ in m.rounds_played()]
    totals = m.reports[0]["totals"] if m.reports[0] else {"hits": 0, "shots": 0}
    hits, shots = totals["hits"], totals["shots"]
    print(f"| {s:g} | {len(lengths)} | {sum(lengths) / len(lengths):.1f} | {min(lengths):.1f} | "
          f"{max(lengths):.1f} | {hits} / {shots} | {hits / shots if shots else 0:.2f} |")

rounds = h2h.rounds_played()
strong_wins = sum(1 for _, sc in rounds if sc.get("strong-0", 0) > sc.get("weak-0", 0))
weak_wins = sum(1 for _, sc in rounds if sc.get("weak-0", 0) > sc.get("strong-0", 0))
print(f"\nhead-to-head, one bot at skill {args.strong:g} (strong-0) against one at "
      f"{args.weak:g} (weak-0):")
for i, (t, sc) in enumerate(rounds):
    print(f"  round {i + 1}: {sc.get('strong-0', 0)} - {sc.get('weak-0', 0)} ({t:.1f} s)")
hit_rates = []
for prefix, r in zip(("strong", "weak"), h2h.reports):
    t = r["totals"] if r else {"hits": 0, "shots": 0}
    hit_rates.append(f"{prefix} {t['hits']}/{t['shots']}")
print(f"  skill {args.strong:g} scored more in {strong_wins} of {len(rounds)} rounds, skill "
      f"{args.weak:g} in {weak_wins}; hits/shots: {', '.join(hit_rates)}")
