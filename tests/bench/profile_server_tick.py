"""Where the server tick's CPU goes: records howl-bench's BM_ServerTick/64 with perf (DWARF call
graphs) and prints, for the samples inside howl::Server::Tick only (the bots' sessions run in the
same thread but outside it), the functions by self time and by inclusive time.

  python3 tests/bench/profile_server_tick.py --bin-dir build/bin [--seconds 1]

Needs `perf` (Debian package linux-perf) and a kernel that lets this user sample.
"""

import argparse
import collections
import os
import subprocess
import sys
import tempfile

parser = argparse.ArgumentParser()
parser.add_argument("--bin-dir", required=True)
parser.add_argument("--seconds", type=float, default=1.0)
parser.add_argument("--root", default="howl::Server::Tick")
parser.add_argument("--top", type=int, default=25)
args = parser.parse_args()

with tempfile.TemporaryDirectory() as tmp:
    data = os.path.join(tmp, "perf.data")
    subprocess.run(["perf", "record", "-q", "-F", "1000", "--call-graph", "dwarf,16384", "-o",
                    data, os.path.join(args.bin_dir, "howl-bench"),
                    "--benchmark_filter=BM_ServerTick/64",
                    f"--benchmark_min_time={args.seconds}"], check=True)
    script = subprocess.run(["perf", "script", "-i", data], check=True, capture_output=True,
                            text=True).stdout

self_time, inclusive = collections.Counter(), collections.Counter()
total = 0
for sample in script.split("\n\n"):
    frames = []
    for line in sample.splitlines()[1:]:
        parts = line.strip().split(" ", 1)
        if len(parts) == 2:
            frames.append(parts[1].rsplit(" (", 1)[0].split("+0x")[0])
    if not frames or not any(args.root in f for f in frames):
        continue
    total += 1
    self_time[frames[0]] += 1
    for f in set(frames):
        inclusive[f] += 1
if total == 0:
    sys.exit(f"no samples under {args.root}")
print(f"{total} samples under {args.root}")
print("-- self")
for name, n in self_time.most_common(args.top):
    print(f"{100 * n / total:5.1f}% {name[:110]}")
print("-- inclusive")
for name, n in inclusive.most_common(args.top + 5):
    print(f"{100 * n / total:5.1f}% {name[:110]}")
