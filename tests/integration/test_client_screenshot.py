"""The real client in a real X server (Xvfb, Mesa's software GL): the check tool
`howl-check --frames N --screenshot` (the game's loop driven by tests/check) with the embedded
loopback server and bots, three times: the match as it starts, the staged
`--scene stairs` with the player and two bots standing on the arena's stairs, and the match with
the committed quadruped (`--character`), whose coat is a striped base colour texture. Each
picture is checked with the standard library only: not blank, red (inactive) targets, the local
player's orange coat and a laser from the scripted shot; the quadruped's coat also shows its
stripes through the player's tint, where the untextured wolf is flat-shaded. The bots shoot rarely (every 15 s, and not at
all in the scene), so no round ends during the run and the red targets are there to find. The
game binary `howl` has none of the check-mode flags."""

import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import howl_testlib as lib  # noqa: E402


def expect(condition, failure):
    if not condition:
        print("FAIL:", failure)
        sys.exit(1)


def read_png(path):
    """Returns (width, height, rows) with rows as lists of (r, g, b) for 8-bit RGB/RGBA PNGs."""
    with open(path, "rb") as f:
        data = f.read()
    expect(data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG file")
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            expect(depth == 8 and colour in (2, 6) and interlace == 0,
                      f"{path}: unsupported PNG (depth {depth}, colour type {colour})")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        filt = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if filt == 1:
                line[i] = (line[i] + a) & 255
            elif filt == 2:
                line[i] = (line[i] + b) & 255
            elif filt == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif filt == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        prev = line
    return width, height, rows


def is_target_red(r, g, b):
    return r > 140 and r > 1.8 * g and r > 1.8 * b


def is_wolf_orange(r, g, b):
    # The local player's fur: hue 12..45 degrees, clearly saturated, not dark. The arena's
    # browns stay below 0.3 saturation.
    hi, lo = max(r, g, b), min(r, g, b)
    if hi < 90 or hi != r or (hi - lo) / hi < 0.38:
        return False
    hue = 60.0 * (g - b) / (hi - lo)
    return 12.0 <= hue <= 45.0


def is_laser_cyan(r, g, b):
    # Cyan glow: blue and green high together, red well below both (the sky's blue has low green,
    # active targets' green has low blue).
    return b > 150 and g > 150 and b >= g - 15 and r < g - 40 and r < b - 40


def run_client(check, xvfb, tmp, name, extra):
    """Runs one check-mode capture; returns (stdout, rows) of its 1280x720 screenshot."""
    shot = os.path.join(tmp, f"{name}.png")
    env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1", XDG_CONFIG_HOME=tmp)
    if "ASAN_OPTIONS" in env:
        # Mesa's driver, loaded and unloaded by libglvnd, leaves two small allocations that
        # LeakSanitizer cannot attribute (their module is gone at exit). Address and UB checks
        # stay on; leaks of the shared code are checked in the server, bot and unit tests.
        env["ASAN_OPTIONS"] += ":detect_leaks=0"
    cmd = [xvfb, "-a", "-s", "-screen 0 1280x720x24", check, "--screenshot", shot, "--script-fire",
           "--bot-fire-interval", "15", "--stats", "--width", "1280", "--height", "720"] + extra
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=120)
    sys.stdout.write(proc.stdout)
    sys.stderr.write(proc.stderr)
    expect(proc.returncode == 0, f"{name}: howl-check exited with {proc.returncode}")
    expect("howl stats:" in proc.stdout, f"{name}: --stats printed no figures")
    expect(os.path.exists(shot), f"{name}: no screenshot written")
    keep = os.environ.get("HOWL_KEEP_SCREENSHOT")  # a folder to keep the pictures for a look
    if keep:
        shutil.copyfile(shot, os.path.join(keep, f"{name}.png"))
    width, height, rows = read_png(shot)
    expect((width, height) == (1280, 720),
           f"{name}: screenshot is {width}x{height}, expected 1280x720")
    # --script-fire aims the crosshair at a target it sees: inside the window, never off it.
    m = re.search(r"crosshair at (-?\d+) (-?\d+)", proc.stdout)
    expect(m is not None and 0 <= int(m.group(1)) < width and 0 <= int(m.group(2)) < height,
           f"{name}: the scripted crosshair is on screen ({m.group(0) if m else 'not printed'})")
    return proc.stdout, rows


def check_picture(name, rows):
    counts = {"red": 0, "wolf": 0, "laser": 0}
    lum_sum = lum_sq = 0.0
    colours = set()
    n = 0
    for y in range(0, len(rows), 2):  # every other row and column is plenty and 4x faster
        row = rows[y]
        for x in range(0, len(row), 2):
            r, g, b = row[x]
            lum = 0.299 * r + 0.587 * g + 0.114 * b
            lum_sum += lum
            lum_sq += lum * lum
            n += 1
            colours.add((r >> 3, g >> 3, b >> 3))
            if is_target_red(r, g, b):
                counts["red"] += 1
            elif is_wolf_orange(r, g, b):
                counts["wolf"] += 1
            elif is_laser_cyan(r, g, b):
                counts["laser"] += 1
    mean = lum_sum / n
    stddev = max(lum_sq / n - mean * mean, 0.0) ** 0.5
    print(f"{name} screenshot: mean luminance {mean:.1f}, stddev {stddev:.1f}, {len(colours)} "
          f"colours, sampled pixels red {counts['red']}, wolf {counts['wolf']}, "
          f"laser {counts['laser']}")
    expect(stddev > 12.0 and len(colours) > 200, f"{name}: the screenshot is blank or nearly so")
    expect(counts["red"] >= 30, f"{name}: no red target pixels in the screenshot")
    expect(counts["wolf"] >= 60, f"{name}: no orange wolf (local player) pixels in the screenshot")
    expect(counts["laser"] >= 12, f"{name}: no laser pixels in the screenshot")


def coat_stripes(rows):
    """Light-dark alternations per pixel column down the local player's coat: columns through
    the orange pixels' box (2nd to 98th percentile), counting switches between lit coat (at
    least 0.6 of the coat's 90th-percentile luminance) and dark reddish pixels (at most 0.55 of
    it) with anything else skipped. A flat-shaded body switches only at a few face edges; the
    quadruped's stripes switch several times in every column across its back."""
    def lum(p):
        return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]

    def dark_reddish(r, g, b):
        hi, lo = max(r, g, b), min(r, g, b)
        return hi == r and hi > 0 and (hi - lo) / hi >= 0.3

    coat = [(x, y) for y, row in enumerate(rows) for x, p in enumerate(row)
            if is_wolf_orange(*p)]
    expect(len(coat) >= 200, "too few orange coat pixels to look for stripes")
    xs = sorted(x for x, _ in coat)
    ys = sorted(y for _, y in coat)
    cut = len(coat) // 50
    x0, x1, y0, y1 = xs[cut], xs[-cut - 1], ys[cut], ys[-cut - 1]
    lums = sorted(lum(rows[y][x]) for x, y in coat)
    ref = lums[len(lums) * 9 // 10]
    switches = 0
    for x in range(x0, x1 + 1):
        state = None
        for y in range(y0, y1 + 1):
            p = rows[y][x]
            kind = None
            if is_wolf_orange(*p) and lum(p) >= 0.6 * ref:
                kind = "lit"
            elif dark_reddish(*p) and lum(p) <= 0.55 * ref:
                kind = "dark"
            if kind and kind != state:
                switches += state is not None
                state = kind
    return switches / (x1 - x0 + 1)


def check_game_rejects(howl, tmp):
    """The check mode is test scaffolding: the game binary refuses its flags before it opens a
    window (so it needs no X server here)."""
    shot = os.path.join(tmp, "game.png")
    for flags in (["--frames", "30"], ["--screenshot", shot], ["--script-fire"],
                  ["--scene", "stairs"]):
        env = dict(os.environ, XDG_CONFIG_HOME=tmp)
        env.pop("DISPLAY", None)
        proc = subprocess.run([howl] + flags, env=env, capture_output=True, text=True, timeout=30)
        rc = proc.returncode
        expect(rc != 0 and rc < 128, f"howl {' '.join(flags)} exits {rc} (non-zero, no crash)")
        expect("not expected" in proc.stderr and "OpenGL" not in proc.stdout,
               f"howl {' '.join(flags)}: not refused as an unknown flag: {proc.stderr.strip()}")
    expect(not os.path.exists(shot), "howl --screenshot wrote a picture")


def check_settings_clamped(howl, tmp):
    """Out-of-range settings are clamped, each with one warning naming the key and the range; a
    value of the wrong type is named and the rest of the file still applies. The warnings print
    before any window opens, so no X server is needed."""
    conf = os.path.join(tmp, "conf")
    os.makedirs(os.path.join(conf, "howl"), exist_ok=True)
    with open(os.path.join(conf, "howl", "config.json"), "w") as f:
        f.write('{"volume": "loud", "fov_deg": 179.9, "mouse_sensitivity": 1e30, '
                '"keys": {"forward": -5}}')
    env = dict(os.environ, XDG_CONFIG_HOME=conf)
    env.pop("DISPLAY", None)
    proc = subprocess.run([howl], env=env, capture_output=True, text=True, timeout=30)
    for line in ("fov_deg 179.9 is outside 40..110; using 110",
                 "mouse_sensitivity 1e+30 is outside 0.05..20; using 20",
                 "keys.forward -5 is not a key code in 32..348; keeping 87",
                 'volume "loud" is not a number; keeping 0.8'):
        expect(proc.stderr.count(line) == 1, f"settings: one warning '{line}': {proc.stderr}")
    print("settings: out-of-range values clamped with one warning each")


def main():
    args = lib.parse_args()
    howl = os.path.join(args.bin_dir, "howl")
    check = os.path.join(args.bin_dir, "howl-check")
    expect(os.path.exists(howl), f"{howl} not built")
    expect(os.path.exists(check), f"{check} not built")
    xvfb = lib.xvfb_run()
    expect(xvfb is not None, "xvfb-run not installed (scripts/install-deps.sh installs xvfb)")
    with tempfile.TemporaryDirectory() as tmp:
        check_game_rejects(howl, tmp)
        check_settings_clamped(howl, tmp)
        # The match as it starts: the player at its spawn looking into the arena.
        _, rows = run_client(check, xvfb, tmp, "match", ["--frames", "120", "--bots", "2"])
        check_picture("match", rows)
        wolf_stripes = coat_stripes(rows)
        # The staged scene: the player and both bots walk (through the server, animated from
        # their predicted and interpolated motion) onto the stairs and stand on different steps
        # before the frames count; the player then shoots a target.
        out, rows = run_client(check, xvfb, tmp, "stairs",
                               ["--scene", "stairs", "--frames", "30", "--bots", "2"])
        expect("scene staged" in out, "stairs: the players did not all reach their steps")
        check_picture("stairs", rows)
        # The same match with the textured quadruped: its base colour texture, factor and vertex
        # colours are drawn with the player's tint on top, not replaced by it.
        quadruped = os.path.join(args.source_dir, "assets", "characters", "quadruped.rig.json")
        _, rows = run_client(check, xvfb, tmp, "quadruped",
                             ["--frames", "120", "--bots", "2", "--character", quadruped])
        check_picture("quadruped", rows)
        stripes = coat_stripes(rows)
        print(f"coat light-dark switches per column: quadruped {stripes:.2f}, wolf "
              f"{wolf_stripes:.2f}")
        expect(stripes >= 1.5, f"quadruped: its coat is flat ({stripes:.2f} light-dark switches "
               "per column, the striped texture gives several)")
        # A rig without arms carries the gun the simulation fires from, and the beam leaves it.
        found, dark, end = beam_leaves_a_gun(rows)
        print(f"quadruped: the beam starts at {end} with {dark} dark gun pixels round it")
        expect(found, f"quadruped: the beam starts at {end} with a gun there ({dark} dark "
               "pixels round it, at least 20)")
    print("client screenshot: ok")


def beam_leaves_a_gun(rows):
    """The scripted shot's beam starts at a gun: its end nearest the bottom of the picture (the
    player's end: the shot goes forward and up from the player) has the gun's dark metal beside
    it, rather than the arena's light floor or air. Returns (found, dark pixels, beam end)."""
    cyan = [(x, y) for y, row in enumerate(rows) for x, (r, g, b) in enumerate(row)
            if is_laser_cyan(r, g, b)]
    if not cyan:
        return False, 0, None
    ex, ey = max(cyan, key=lambda p: p[1])
    dark = 0
    for y in range(max(ey - 20, 0), min(ey + 21, len(rows))):
        for x in range(max(ex - 20, 0), min(ex + 21, len(rows[0]))):
            r, g, b = rows[y][x]
            dark += max(r, g, b) < 95 and max(r, g, b) - min(r, g, b) < 30
    return dark >= 20, dark, (ex, ey)


if __name__ == "__main__":
    main()
