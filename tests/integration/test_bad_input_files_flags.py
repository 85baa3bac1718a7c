"""Bad flags and bad level files: a clear error naming the problem, a non-zero exit, no crash. A
bad flag exits 2 in every binary, as bad input does in howl-rig and howl-demo."""

import json
import os
import shutil
import subprocess
import tempfile

from howl_testlib import check, free_udp_port, parse_args

args = parse_args()
server = os.path.join(args.bin_dir, "howl-server")
bot = os.path.join(args.bin_dir, "howl-bot")


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=20)
    return p.returncode, p.stdout + p.stderr


for flags, expect in [
    (["--port", "-1"], "--port"),
    (["--port", "70000"], "--port"),
    (["--max-players", "0"], "--max-players"),
    (["--tick-rate", "abc"], "--tick-rate"),
    (["--snapshot-rate", "100", "--tick-rate", "60"], "--snapshot-rate"),
    (["--name", ""], "--name"),
    (["--bogus"], "bogus"),
]:
    rc, out = run([server, *flags])
    check(rc == 2, f"howl-server {' '.join(flags)} exits {rc} (2: bad input)")
    check(expect in out, f"its message names {expect}: {out.strip().splitlines()[-1]}")

# Every binary: an unknown flag and a value out of range exit 2 with a line naming the flag,
# and --help exits 0.
binaries = {
    "howl": ["--bots", "99"],
    "howl-server": ["--tick-rate", "5"],
    "howl-bot": ["--count", "0"],
    "howl-demo": ["x.howldemo", "--report", "xml"],
    "howl-rig": ["skeleton", "x.gltf", "--metres-per-unit", "-1"],
    "howl-netsim": ["--listen", "70000", "--forward", "127.0.0.1:1"],
}
for name, out_of_range in binaries.items():
    path = os.path.join(args.bin_dir, name)
    if not os.path.exists(path):
        print(f"skip: {name} is not built")
        continue
    for flags in (["--bogus-flag"], out_of_range):
        rc, out = run([path, *flags])
        check(rc == 2 and out.strip() != "", f"{name} {' '.join(flags)} exits {rc} (2) with "
                                             f"{out.strip().splitlines()[-1] if out.strip() else 'nothing'}")
    rc, out = run([path, "--help"])
    check(rc == 0 and "--help" in out, f"{name} --help exits {rc} (0)")
howl = os.path.join(args.bin_dir, "howl")
if os.path.exists(howl):
    rc, out = run([howl, "--seek", "5"])
    check(rc == 2 and "--demo" in out, f"howl --seek without --demo exits {rc} (2): "
                                       f"{out.strip().splitlines()[-1] if out.strip() else ''}")

with tempfile.TemporaryDirectory() as tmp:
    missing = os.path.join(tmp, "missing.gltf")
    garbage = os.path.join(tmp, "garbage.gltf")
    with open(garbage, "w") as f:
        f.write("{ this is not json")
    empty = os.path.join(tmp, "empty.gltf")
    with open(empty, "w") as f:
        f.write('{"asset": {"version": "2.0"}, "scenes": [{"nodes": []}], "scene": 0}')
    for path in (missing, garbage, empty):
        rc, out = run([server, "--port", "0", "--level", path])
        check(rc != 0 and rc < 128, f"howl-server --level {os.path.basename(path)} exits {rc}")
        check(path in out, f"the error names the file: {out.strip().splitlines()[-1]}")
    # A folder, and spawn points past float range or past the snapshot grid.
    rc, out = run([server, "--port", "0", "--level", tmp])
    check(rc != 0 and rc < 128 and "is a folder" in out, f"howl-server --level FOLDER: {out.strip()}")
    arena = os.path.join(args.source_dir, "assets", "levels", "arena.gltf")
    shutil.copy(os.path.join(os.path.dirname(arena), "arena.bin"), tmp)
    for x, expect in [(1e39, "beyond float range"), (500.0, "snapshot grid")]:
        with open(arena) as f:
            doc = json.load(f)
        spawn = next(n for n in doc["nodes"] if n.get("name", "").startswith("spawn."))
        spawn["translation"] = [x, 0.0, 0.0]
        far = os.path.join(tmp, "far.gltf")
        with open(far, "w") as f:
            json.dump(doc, f)
        rc, out = run([server, "--port", "0", "--level", far])
        check(rc != 0 and rc < 128 and expect in out,
              f"howl-server with a spawn at x = {x:g} is refused: {out.strip().splitlines()[-1]}")
    rig = os.path.join(args.bin_dir, "howl-rig")
    if os.path.exists(rig):
        rc, out = run([rig, "check", tmp])
        check(rc == 2 and "is a folder" in out, f"howl-rig check FOLDER: {out.strip()}")
    rc, out = run([bot, "--level", garbage, "--duration", "1"])
    check(rc != 0 and rc < 128 and garbage in out, "howl-bot reports a broken level too")

rc, out = run([bot, "--connect", "nonsense:port:x", "--duration", "1"])
check(rc != 0 and rc < 128, f"howl-bot with a bad address exits {rc}")
check("port" in out, f"and says what is wrong: {out.strip().splitlines()[-1]}")

# Nobody at the address: the bot says so, naming it, and exits non-zero.
dead = f"127.0.0.1:{free_udp_port()}"
rc, out = run([bot, "--connect", dead, "--duration", "2", "--connect-timeout", "1"])
check(rc != 0 and rc < 128, f"howl-bot with no server exits {rc}")
check(f"no answer from the server at {dead}" in out, f"and names why: {out.strip().splitlines()[0]}")
