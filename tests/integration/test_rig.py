"""howl-rig, the tool for people bringing their own model: `check` on every committed rig (its
exit code agrees with its JSON report and its CSV has a row per frame), `skeleton` on every
committed model, and bad input of each kind (a missing or malformed profile, an unknown joint, a
bad level, a bad flag) exits 2 with one line naming the file and the problem."""

import csv
import glob
import json
import os
import subprocess
import tempfile

from howl_testlib import check, parse_args

args = parse_args()
rig = os.path.join(args.bin_dir, "howl-rig")
chars = os.path.join(args.source_dir, "assets", "characters")
BAR_NAMES = {"penetration", "slide", "roll", "aim", "foot_angle", "grip", "non_finite"}


def run(*cmd):
    p = subprocess.run([rig, *cmd], capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def bad(expect_in_message, *cmd):
    rc, out, err = run(*cmd)
    lines = err.strip().splitlines()
    check(rc == 2, f"howl-rig {' '.join(cmd)} exits 2 (got {rc})")
    check(len(lines) == 1 and lines[0].startswith("howl-rig: "), f"one line on stderr: {err!r}")
    for text in expect_in_message:
        check(text in lines[0], f"the message names {text!r}: {lines[0]}")


profiles = sorted(glob.glob(os.path.join(chars, "*.rig.json")))
check(len(profiles) >= 4, f"{len(profiles)} committed rigs")
with tempfile.TemporaryDirectory() as tmp:
    for profile in profiles:
        name = os.path.basename(profile)[: -len(".rig.json")]
        csv_path = os.path.join(tmp, name + ".csv")
        rc, out, err = run("check", profile, "--report", "json", "--csv", csv_path)
        check(rc in (0, 1), f"check {name} exits {rc} (0 or 1)")
        report = json.loads(out)
        check(report["frames"] == 10000, f"{name}: 10,000 frames")
        check({b["name"] for b in report["bars"]} == BAR_NAMES, f"{name}: every bar reported")
        failed = [b["name"] for b in report["bars"] if not b["pass"]]
        check(report["failed"] == failed, f"{name}: 'failed' lists the missed bars")
        check((rc == 0) == report["pass"] == (not failed), f"{name}: exit {rc} agrees with pass")
        if failed:
            check(all(f in err for f in failed), f"{name}: stderr names what it misses: {err.strip()}")
        legs = report["legs"]
        check(len(legs) >= 2 and all(l["stances"] > 60 for l in legs), f"{name}: every leg steps")
        check(report["overall"]["stances"] == sum(l["stances"] for l in legs), f"{name}: overall")
        for b in report["bars"]:
            print(f"  {name:10s} {b['name']:12s} {'PASS' if b['pass'] else 'FAIL' if b['applies'] else 'n/a '}"
                  f" {b['value']:10.4f} {b['unit']}")
        with open(csv_path) as f:
            rows = list(csv.DictReader(f))
        check(len(rows) == 10000, f"{name}: the CSV has a row per frame")
        worst = max(float(r[k]) for r in rows for k in r if k.startswith("penetration"))
        check(abs(worst - report["overall"]["max_penetration_mm"]) < 0.01,
              f"{name}: the CSV's deepest penetration {worst} mm is the report's")
        # The text table names every leg.
        rc2, text, _ = run("check", profile)
        check(rc2 == rc and all(l["name"] in text for l in legs), f"{name}: the table names the legs")

    for model, mapping in [("wolf.gltf", []),
                           ("quadruped.gltf", ["--up", "0,0,1", "--forward", "0,-1,0",
                                               "--metres-per-unit", "0.01"]),
                           ("badger.gltf", ["--up", "0,1,0", "--forward", "1,0,0",
                                            "--metres-per-unit", "0.001"]),
                           ("hexapod.gltf", ["--up", "0,0,1", "--forward", "1,0,0",
                                             "--metres-per-unit", "0.0254"])]:
        rc, out, err = run("skeleton", os.path.join(chars, model), *mapping)
        check(rc == 0, f"skeleton {model} exits 0 ({err.strip()})")
        lowest = float(out.strip().splitlines()[-1].split("y = ")[1].split()[0])
        check(-0.001 <= lowest < 0.05, f"{model}: feet on the ground after its mapping ({lowest} m)")

    wolf = os.path.join(chars, "wolf.rig.json")
    missing = os.path.join(tmp, "missing.rig.json")
    bad([missing], "check", missing)
    malformed = os.path.join(tmp, "malformed.rig.json")
    with open(malformed, "w") as f:
        f.write('{ "model": "wolf.gltf", ')
    bad([malformed, "JSON"], "check", malformed)
    with open(wolf) as f:
        text = f.read()
    unknown = os.path.join(tmp, "unknown.rig.json")
    with open(unknown, "w") as f:
        f.write(text.replace('"wolf.gltf"', json.dumps(os.path.join(chars, "wolf.gltf")))
                .replace('"shin_L"', '"knee_left"'))
    bad([unknown, "knee_left"], "check", unknown)
    no_model = os.path.join(tmp, "no_model.rig.json")
    with open(no_model, "w") as f:
        f.write(text.replace('"wolf.gltf"', '"nowhere.gltf"'))
    bad(["nowhere.gltf"], "check", no_model)
    bad([os.path.join(tmp, "no.gltf")], "check", wolf, "--level", os.path.join(tmp, "no.gltf"))
    garbage = os.path.join(tmp, "garbage.gltf")
    with open(garbage, "w") as f:
        f.write("{ this is not json")
    bad([garbage], "check", wolf, "--level", garbage)
    bad(["--report"], "check", wolf, "--report", "xml")
    bad(["--bogus"], "check", wolf, "--bogus")
    bad([], "frobnicate")
    bad([], )
    unwritable = os.path.join(tmp, "no-such-dir", "out.csv")
    bad([unwritable], "check", wolf, "--csv", unwritable)
    bad([os.path.join(tmp, "none.gltf")], "skeleton", os.path.join(tmp, "none.gltf"))
    bad(["--up"], "skeleton", os.path.join(chars, "wolf.gltf"), "--up", "0,1")
    bad(["perpendicular"], "skeleton", os.path.join(chars, "wolf.gltf"), "--forward", "0,1,0")
    bad(["--metres-per-unit"], "skeleton", os.path.join(chars, "wolf.gltf"), "--metres-per-unit", "0")
    rc, out, _ = run("--help")
    check(rc == 0 and "check" in out and "skeleton" in out, "--help exits 0 and lists both commands")
