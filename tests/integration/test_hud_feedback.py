"""The HUD's feedback and the shoulder camera in the real client under Xvfb (howl-check, fixed
1/60 s steps, the embedded loopback server, no bots), checked by pixels:

- hit marker and "+1" (--scene wall, which has a clear shot): the player shoots the red target
  nearest the view centre; a few frames after the server confirms the hit, four white ticks sit
  on the crosshair's diagonals and a light yellow "+1" rises above the target.
- shoulder camera beside a wall: the same scene aiming without firing (--fire-lead 0), which is
  also the control for the above (no ticks, no "+1"). The player stands with the arena's wall
  just beyond its right shoulder; the view is not inside or flat against the wall: no single
  colour fills the frame and the wolf (orange) is in sight.
- blocked shot (--scene blocked): the crosshair is on a target past a pillar that stands in the
  gun's line; the crosshair dims and the red cross marks where the shot would land, on the
  pillar left of and below the crosshair. The other two pictures have no red cross.
- round-end banner (--after-round-end, three skilled bots clear the round in a few seconds): a
  dark panel with light lines centred above the scoreboard; the wall picture is the control.

HOWL_KEEP_SCREENSHOT=DIR keeps the pictures (hit_marker.png, wall.png, blocked.png,
round_end.png)."""

import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import howl_testlib as lib  # noqa: E402
from test_client_screenshot import expect, is_wolf_orange, read_png, run_client  # noqa: E402

# Frames counted in the hit run and the frame from the end its shot fires on: the local match's
# server confirms the hit 3 frames after the shot, the marker then shows for 15 frames (0.25 s)
# and the "+1" for 60, so the last frame (9 after the shot) has both.
HIT_FRAMES = 60
HIT_FIRE_LEAD = 10


def crosshair(out, name):
    m = re.search(r"crosshair at (-?\d+) (-?\d+)", out)
    expect(m is not None, f"{name}: howl-check printed no crosshair position")
    return int(m.group(1)), int(m.group(2))


def is_tick_white(r, g, b):
    return r >= 235 and g >= 235 and b >= 235


def is_popup_yellow(r, g, b):
    # The "+1": (255, 240, 100) at full opacity, yellower than the wolf's orange (hue under
    # 45 degrees) and brighter than any lit surface of the arena.
    return r >= 230 and g >= 205 and 40 <= b <= 170 and r - b >= 80


def is_cross_red(r, g, b):
    # The blocked marker's red (255, 60, 40) where its stroke covers the pixel: brighter and more
    # saturated than the lit targets' red (0.85, 0.08, 0.06 shaded).
    return r >= 245 and 35 <= g <= 90 and 15 <= b <= 70


def count(rows, x0, y0, x1, y1, test):
    n = 0
    for y in range(max(y0, 0), min(y1, len(rows) - 1) + 1):
        row = rows[y]
        for x in range(max(x0, 0), min(x1, len(row) - 1) + 1):
            if test(*row[x]):
                n += 1
    return n


def tick_counts(rows, c):
    """White pixels in each of the four boxes on the crosshair's diagonals (9 to 15 px out on
    each axis: past the crosshair's ring, clear of its axis lines), clockwise from top left."""
    cx, cy = c
    boxes = [(-15, -15, -9, -9), (9, -15, 15, -9), (9, 9, 15, 15), (-15, 9, -9, 15)]
    return [count(rows, cx + a, cy + b, cx + d, cy + e, is_tick_white) for a, b, d, e in boxes]


def popup_count(rows, c):
    """Yellow "+1" pixels in the column above the target (under the crosshair) it rises in."""
    cx, cy = c
    return count(rows, cx - 40, cy - 110, cx + 40, cy - 12, is_popup_yellow)


def red_cross(rows):
    """The blocked marker's pixels: (count, bounding box) over the whole frame."""
    pts = [(x, y) for y, row in enumerate(rows) for x, p in enumerate(row) if is_cross_red(*p)]
    if not pts:
        return 0, None
    xs, ys = [x for x, _ in pts], [y for _, y in pts]
    return len(pts), (min(xs), min(ys), max(xs), max(ys))


def check_hit_marker_and_wall(check, xvfb, tmp):
    """The wall scene twice: shooting (the hit marker and "+1"), then aiming alone (the control,
    and the picture of the camera beside the wall)."""
    scene = ["--bots", "0", "--scene", "wall", "--frames", str(HIT_FRAMES)]
    out, rows = run_client(check, xvfb, tmp, "hit_marker",
                           scene + ["--fire-lead", str(HIT_FIRE_LEAD)])
    expect("scene staged" in out, "hit_marker: the player did not reach its spot")
    c = crosshair(out, "hit_marker")
    ticks, popup = tick_counts(rows, c), popup_count(rows, c)
    print(f"hit_marker: crosshair at {c}, white tick pixels per diagonal {ticks}, "
          f"'+1' pixels {popup}")
    expect(min(ticks) >= 4, f"hit_marker: no hit-marker tick on every diagonal ({ticks})")
    expect(popup >= 20, f"hit_marker: no '+1' above the target ({popup} yellow pixels)")
    n, _ = red_cross(rows)
    expect(n == 0, f"hit_marker: {n} blocked-marker red pixels with a clear line to the target")

    out, rows = run_client(check, xvfb, tmp, "wall", scene + ["--fire-lead", "0"])
    expect("scene staged" in out, "wall: the player did not reach its spot")
    c0 = crosshair(out, "wall")
    ticks0, popup0 = tick_counts(rows, c0), popup_count(rows, c0)
    print(f"wall (no shot): crosshair at {c0}, white tick pixels per diagonal {ticks0}, "
          f"'+1' pixels {popup0}")
    expect(abs(c0[0] - c[0]) <= 3 and abs(c0[1] - c[1]) <= 3,
           f"wall: aims elsewhere ({c0}) than the run that shot ({c})")
    expect(max(ticks0) == 0, f"wall: white on the crosshair's diagonals without a hit {ticks0}")
    expect(popup0 == 0, "wall: '+1'-yellow pixels above the target without a point")
    check_wall_view(rows)
    return rows


def check_wall_view(rows):
    """Beside the wall the view is not inside it or flat against it: no one colour fills the
    frame and the wolf is in sight."""
    buckets, wolf, n = {}, 0, 0
    for y in range(0, len(rows), 2):
        for x in range(0, len(rows[y]), 2):
            r, g, b = rows[y][x]
            key = (r >> 4, g >> 4, b >> 4)
            buckets[key] = buckets.get(key, 0) + 1
            wolf += is_wolf_orange(r, g, b)
            n += 1
    top = max(buckets.values()) / n
    print(f"wall: most common colour {top:.0%} of the frame, {len(buckets)} colours, "
          f"wolf {wolf / n:.0%} of the frame")
    expect(top < 0.35, f"wall: one flat colour fills {top:.0%} of the frame (inside the wall?)")
    expect(len(buckets) > 60, f"wall: only {len(buckets)} colours in the frame")
    expect(wolf >= 300, f"wall: the wolf is hardly in sight ({wolf} sampled orange pixels)")


def check_blocked(check, xvfb, tmp):
    # Aiming without firing: the marker alone, without the shot's spark on the pillar.
    out, rows = run_client(check, xvfb, tmp, "blocked", ["--bots", "0", "--scene", "blocked",
                                                         "--frames", "20", "--fire-lead", "0"])
    expect("scene staged" in out, "blocked: the player did not reach its spot")
    c = crosshair(out, "blocked")
    n, box = red_cross(rows)
    print(f"blocked: crosshair at {c}, red cross pixels {n} in {box}")
    expect(n >= 25, f"blocked: no red cross ({n} pixels)")
    x0, y0, x1, y1 = box
    expect(x1 - x0 <= 26 and y1 - y0 <= 26, f"blocked: the red pixels are no single marker {box}")
    mx, my = (x0 + x1) / 2, (y0 + y1) / 2
    # The gun's line meets the pillar left of the camera's ray and below it.
    expect(mx < c[0] - 8 and 0 < my - c[1] < 150,
           f"blocked: the marker ({mx:.0f}, {my:.0f}) is not left of and below the crosshair {c}")
    # The crosshair dims to red: none of its white left on its ring.
    white = count(rows, c[0] - 12, c[1] - 12, c[0] + 12, c[1] + 12, is_tick_white)
    expect(white == 0, f"blocked: {white} white crosshair pixels; it should dim while blocked")


def run_round_end(check, xvfb, tmp):
    """The match with three skilled bots that fire freely (run_client's slow bots would take
    minutes to clear a round), from the first intermission; returns (stdout, rows)."""
    shot = os.path.join(tmp, "round_end.png")
    env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1", XDG_CONFIG_HOME=tmp)
    if "ASAN_OPTIONS" in env:
        env["ASAN_OPTIONS"] += ":detect_leaks=0"  # Mesa's, as in run_client
    cmd = [xvfb, "-a", "-s", "-screen 0 1280x720x24", check, "--screenshot", shot, "--bots", "3",
           "--bot-skill", "1", "--after-round-end", "--frames", "10", "--width", "1280",
           "--height", "720"]
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=180)
    sys.stdout.write(proc.stdout)
    sys.stderr.write(proc.stderr)
    expect(proc.returncode == 0, f"round_end: howl-check exited with {proc.returncode}")
    expect("round over after" in proc.stdout, "round_end: no round ended")
    keep = os.environ.get("HOWL_KEEP_SCREENSHOT")
    if keep:
        shutil.copyfile(shot, os.path.join(keep, "round_end.png"))
    width, height, rows = read_png(shot)
    expect((width, height) == (1280, 720), f"round_end: screenshot is {width}x{height}")
    return proc.stdout, rows


def banner_figures(rows):
    """(dark, light) pixel fractions where the round-end banner goes: 380 px wide, centred,
    its bottom 10 px above the scoreboard at 0.3 of the height (here x 460..820, y 60..200)."""
    dark = light = n = 0
    for y in range(60, 201):
        for x in range(460, 821):
            r, g, b = rows[y][x]
            dark += max(r, g, b) < 75
            light += min(r, g, b) >= 200
            n += 1
    return dark / n, light / n


def check_round_end(check, xvfb, tmp, control_rows):
    _, rows = run_round_end(check, xvfb, tmp)
    dark, light = banner_figures(rows)
    dark0, light0 = banner_figures(control_rows)
    print(f"round_end: banner box {dark:.0%} dark panel, {light:.1%} light text "
          f"(without a round end: {dark0:.0%}, {light0:.1%})")
    # The dark translucent panel with light lines on it ("Round 1 over", the winner, points).
    expect(dark >= 0.6 and light >= 0.01, "round_end: no round-end banner")
    expect(dark0 < 0.3, "round_end: the picture without a round end is dark there too")


def main():
    args = lib.parse_args()
    check = os.path.join(args.bin_dir, "howl-check")
    expect(os.path.exists(check), f"{check} not built")
    xvfb = lib.xvfb_run()
    expect(xvfb is not None, "xvfb-run not installed (scripts/install-deps.sh installs xvfb)")
    with tempfile.TemporaryDirectory() as tmp:
        wall_rows = check_hit_marker_and_wall(check, xvfb, tmp)
        check_blocked(check, xvfb, tmp)
        check_round_end(check, xvfb, tmp, wall_rows)
    print("hud feedback: ok")


if __name__ == "__main__":
    main()
