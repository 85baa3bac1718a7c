"""Plays howl as a person does: the real client in a real window under Xvfb, driven only through
X input events (xdotool) and read only from the screen (the root window's pixels).

The player looks at the screen for red targets, moves the pointer onto one, leads it by how far
it moved on screen between two looks, clicks, and waits to see whether the server gave a point.
Points come from the server's log ("score ... distance=D"), never from the client. It plays
standing and walking, from both shoulders, turning the camera with the right mouse button to
bring other targets into view, on the arena's static and rail targets; when a whole turn shows
none it walks toward the view with the most sky (the open), and the other way when that walk
gets nowhere.

What is judged is the issue's figure: of the clicks with the crosshair on a target, the share
that score. A click whose crosshair showed dimmed red in the frame it was read in (the gun's
line blocked: the HUD's warning heeded too late) and a miss with no target's red under the
pointer in the last frame before the click (the target moved on, or behind something, after the
look: the hand, not the game) are counted apart and printed. That reading is checked on the
hits: nearly every hit must read as on a target.

--part clean: a direct loopback link; at least 95% of clicks on a target score.
--part lag: through howl-netsim at 100 ms round trip (50 ms each way) and 2% loss each way; at
least 90% score.

Each part plays PLAY_S seconds and judges at least MIN_CLICKS clicks. Its pass rate over repeated
runs is not yet 20 of 20, so CTest labels it "person" and the default run leaves it out
(scripts/test.sh --person runs it).

HOWL_KEEP_SCREENSHOT=DIR keeps the screen of every missed click and the last one."""

import math
import os
import re
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import howl_testlib as lib  # noqa: E402
import x_display  # noqa: E402

WIDTH, HEIGHT = 640, 360
EDGE = 0.04 * WIDTH + 24  # px: the camera pans inside the edge band (CameraSettings.edge_margin)
STEP = 2                  # px between the pixels the player looks at
MIN_AREA = 10             # looked-at pixels (40 px^2): smaller is past 40 m or barely showing
CLICKS = 30               # per part, made within PLAY_S
MIN_CLICKS = 16           # a part that makes fewer has measured too little to judge
PLAY_S = 240              # s of play per part: the last targets of a round take a while to
                          # find, so a part spans about two rounds
PARK = (WIDTH * 0.5, 30)  # px: up in the sky, clear of the panning band and of the targets
SCORE_WAIT_S = 1.0        # how long a click's point may take to show in the server's log
WALK_SETTLE_S = 0.4       # s: walking speed is reached well within it (movement's acceleration)
TURN_PX = 700             # px of right-drag a look round: 1.4 rad, under the 1.6 rad the
                          # 640x360 view spans across, so the looks overlap a little
TURNS_ROUND = 5           # looks that make a whole turn (5 x 1.4 rad)


def red(r, g, b):
    # The targets' red (0.9, 0.06, 0.04) under any light; the player's orange fur has twice the
    # green share, the level is grey.
    return r > 60 and g * 2 < r and b * 2 < r


def blobs(screen):
    """Red regions on screen, each as {centre, area, aim}: `aim` is its deepest pixel (the
    centre of what is left after eroding it), so a target partly behind a pillar is clicked on
    its visible part."""
    cols = range(0, screen.width, STEP)
    mask = set()
    for y in range(0, screen.height, STEP):
        row = y * screen.stride
        data = screen.data
        for x in cols:
            i = row + x * 4
            if red(data[i + 2], data[i + 1], data[i]):
                mask.add((x, y))
    found = []
    while mask:
        seed = mask.pop()
        region = [seed]
        frontier = [seed]
        while frontier:
            x, y = frontier.pop()
            for n in ((x + STEP, y), (x - STEP, y), (x, y + STEP), (x, y - STEP)):
                if n in mask:
                    mask.remove(n)
                    region.append(n)
                    frontier.append(n)
        if len(region) < MIN_AREA:
            continue
        xs = [p[0] for p in region]
        ys = [p[1] for p in region]
        box = ((max(xs) - min(xs)) // STEP + 1) * ((max(ys) - min(ys)) // STEP + 1)
        # A target is a filled disc (it fills about 0.78 of its box, less when cut by an edge);
        # the HUD's red cross in a ring, where a blocked shot would land, is thin lines.
        if len(region) < 0.55 * box:
            continue
        cx = sum(p[0] for p in region) / len(region)
        cy = sum(p[1] for p in region) / len(region)
        core = set(region)
        first = {p for p in core if all(((p[0] + dx, p[1] + dy) in core)
                                        for dx, dy in ((STEP, 0), (-STEP, 0), (0, STEP),
                                                       (0, -STEP)))}
        # A target is solid: some of it survives one erosion. The HUD's marker where a blocked
        # shot would land (a red cross in a ring) is lines a pixel or two wide.
        if not first:
            continue
        while True:
            inner = {p for p in core if all(((p[0] + dx, p[1] + dy) in core)
                                            for dx, dy in ((STEP, 0), (-STEP, 0), (0, STEP),
                                                           (0, -STEP)))}
            if not inner:
                break
            core = inner
        if len(xs) and max(xs) - min(xs) <= 22 and max(ys) - min(ys) <= 22:
            # The blocked-shot marker: between the arms of its cross, 5 px out from its middle
            # on the axes, the background shows; inside a target's disc that size it is red.
            mx, my = int(round(cx)), int(round(cy))
            gaps = sum(1 for dx, dy in ((5, 0), (-5, 0), (0, 5), (0, -5))
                       if 0 <= mx + dx < screen.width and 0 <= my + dy < screen.height and
                       not red(*screen.pixel(mx + dx, my + dy)))
            if gaps >= 3:
                continue
        kx = sum(p[0] for p in core) / len(core)
        ky = sum(p[1] for p in core) / len(core)
        aim = min(core, key=lambda p: (p[0] - kx) ** 2 + (p[1] - ky) ** 2)
        found.append({"centre": (cx, cy), "area": len(region), "aim": aim})
    return found


def sky(r, g, b):
    # The sky's blue (the horizon haze to the zenith); the level's greys and the floor's
    # green-grey have at most half that much more blue than red.
    return b > 200 and b - r > 25


def openness(screen):
    """The share of the screen that shows sky: a person walks toward the view with the most,
    away from the walls and into the open."""
    seen = total = 0
    for y in range(0, screen.height, 8):
        for x in range(0, screen.width, 8):
            total += 1
            seen += sky(*screen.pixel(x, y))
    return seen / max(total, 1)


def covers_target(screen, at):
    """Whether a target's red lies under the pointer at `at`: 3 px out from it all round, inside
    the crosshair's ring (8-10 px out) whether the crosshair is drawn there yet or a few pixels
    off, where the pointer was a frame ago."""
    x, y = at
    on = 0
    for k in range(8):
        a = k * math.pi / 4
        px, py = int(round(x + 3 * math.cos(a))), int(round(y + 3 * math.sin(a)))
        if 0 <= px < screen.width and 0 <= py < screen.height:
            on += red(*screen.pixel(px, py))
    return on >= 5


def same_view(a, b):
    """Whether two screens show much the same view (the player did not get anywhere): fewer than
    a fifth of a coarse grid of pixels changed by more than a little."""
    changed = total = 0
    for y in range(0, a.height, 12):
        for x in range(0, a.width, 12):
            total += 1
            changed += sum(abs(p - q) for p, q in zip(a.pixel(x, y), b.pixel(x, y))) > 30
    return changed < 0.2 * total


def clickable(blob):
    x, y = blob["aim"]
    # Away from the panning edges and from the HUD's panel in the top-left corner.
    if x < EDGE or x > WIDTH - EDGE or y < EDGE or y > HEIGHT - EDGE:
        return False
    return not (x < 240 and y < 100)


class Player:
    def __init__(self, display, server, keep_dir):
        self.d = display
        self.server = server
        self.keep_dir = keep_dir
        self.clicks = []  # one dict per click: scored, distance, moving, walking, shoulder
        self.shoulder = "right"
        self.walking = False
        self.blocked = 0  # targets passed over with the crosshair red (the gun's line blocked)

    def score_lines(self):
        return [line for line in self.server.stdout().splitlines() if " score id=" in line]

    def next_frame(self, after, timeout=2.0):
        """The first screen that differs from `after`: the game has drawn another frame."""
        deadline = time.monotonic() + timeout
        while True:
            screen = self.d.capture()
            if screen.data != after.data or time.monotonic() > deadline:
                return screen
            time.sleep(0.005)

    def look(self):
        """Two frames in a row: the targets in the second, with their motion on screen (px/s)
        from the first, and the time between frames."""
        a = self.next_frame(self.d.capture())
        b = self.next_frame(a)
        before = blobs(a)
        now = blobs(b)
        dt = max(b.taken_at - a.taken_at, 1e-3)
        for blob in now:
            blob["velocity"] = (0.0, 0.0)
            blob["moving"] = False
            if not before:
                continue
            prev = min(before, key=lambda p: (p["centre"][0] - blob["centre"][0]) ** 2 +
                       (p["centre"][1] - blob["centre"][1]) ** 2)
            dx = blob["centre"][0] - prev["centre"][0]
            dy = blob["centre"][1] - prev["centre"][1]
            if dx * dx + dy * dy < 40 ** 2:
                blob["velocity"] = (dx / dt, dy / dt)
                blob["moving"] = dx * dx + dy * dy > 1.0
        return b, now, dt

    def shoot_one(self):
        """Clicks one target on screen: False when none is in view, "blocked" when the crosshair
        on it says the gun's line is blocked."""
        # The pointer waits in the sky, so the crosshair covers no target.
        self.d.move_pointer(*PARK)
        screen, found, frame_s = self.look()
        found = [b for b in found if clickable(b)]
        self.last_openness = openness(screen)
        if not found:
            self.empty_looks = getattr(self, "empty_looks", 0) + 1
            if self.keep_dir and self.empty_looks % 10 == 0:
                screen.write_png(os.path.join(self.keep_dir, f"empty_{self.empty_looks}.png"))
            return False
        # The biggest first, as a person takes the easiest shot.
        target = max(found, key=lambda b: b["area"])
        vx, vy = target["velocity"]

        def ahead(delay):
            # Where the target will be on screen `delay` seconds from now.
            lead = time.monotonic() - screen.taken_at + delay
            return target["aim"][0] + vx * lead, target["aim"][1] + vy * lead

        # On it, the crosshair says whether the gun has a clear line: white, or dimmed red where
        # something in front of the gun would take the shot. A person moves on rather than
        # firing into the wall.
        on = ahead(frame_s)
        if not clickable({"aim": on}):
            return False  # on its way off the screen
        self.d.move_pointer(*on)
        check, state = self.crosshair_at(on)
        if state != "clear":
            self.blocked += state == "blocked"
            return "blocked" if state == "blocked" else False
        # With the crosshair on it, where it is now: the middle of the red round the pointer
        # (the crosshair's own lines hide a little of it). Off it, a person looks again.
        reach = max(12.0, 2.0 * (target["area"] * STEP * STEP / 3.14159) ** 0.5)
        px, py = int(round(on[0])), int(round(on[1]))
        sx = sy = n = 0
        for yy in range(max(py - int(reach), 0), min(py + int(reach) + 1, HEIGHT)):
            for xx in range(max(px - int(reach), 0), min(px + int(reach) + 1, WIDTH)):
                if (xx - px) ** 2 + (yy - py) ** 2 <= reach * reach and red(*check.pixel(xx, yy)):
                    sx += xx
                    sy += yy
                    n += 1
        if n < 4:
            return False
        cx, cy = sx / n, sy / n
        before = len(self.score_lines())
        # The click is read at the game's next frame, which aims through the frame it draws
        # before that: half a frame ahead on average.
        lead = time.monotonic() - check.taken_at + 0.5 * frame_s
        x, y = cx + vx * lead, cy + vy * lead
        self.d.move_pointer(x, y)
        # What the player sees as it clicks: the last frame drawn before the click takes effect
        # (the one after may already show the hit: the target lit green, the beam's glow).
        seen = self.d.capture()
        self.d.click(1)
        # The frame the click was read in: walking on, the gun's line may have closed in the
        # moment since the look, and the crosshair says so.
        at_click, state = self.crosshair_at((x, y), timeout=0.3)
        deadline = time.monotonic() + SCORE_WAIT_S
        lines = []
        while time.monotonic() < deadline:
            lines = self.score_lines()
            if len(lines) > before:
                break
            time.sleep(0.05)
        scored = len(lines) > before
        distance = None
        if scored:
            m = re.search(r" distance=([\d.]+)", lines[before])
            distance = float(m.group(1)) if m else None
        self.clicks.append({"scored": scored, "distance": distance, "moving": target["moving"],
                            "blocked": state == "blocked" and not scored,
                            "covered": covers_target(seen, (x, y)),
                            "walking": self.walking, "shoulder": self.shoulder,
                            "area": target["area"], "at": (round(x), round(y))})
        if scored and self.keep_dir and len(self.clicks) <= 10:
            seen.write_png(os.path.join(self.keep_dir, f"person_hit_{len(self.clicks)}.png"))
        if not scored and self.keep_dir:
            n = len(self.clicks)
            screen.write_png(os.path.join(self.keep_dir, f"person_miss_{n}_look.png"))
            check.write_png(os.path.join(self.keep_dir, f"person_miss_{n}_on_it.png"))
            seen.write_png(os.path.join(self.keep_dir, f"person_miss_{n}_seen.png"))
            at_click.write_png(os.path.join(self.keep_dir, f"person_miss_{n}_click.png"))
        return True

    @staticmethod
    def crosshair(screen, at):
        """The crosshair drawn at `at`: "clear" (white), "blocked" (dimmed red: something in
        front of the gun takes the shot), or None where it is not drawn (yet)."""
        # Its four ticks run 11-18 px out from its centre.
        x, y = int(round(at[0])), int(round(at[1]))
        white = pink = 0
        for dx, dy in ((15, 0), (-15, 0), (0, 15), (0, -15)):
            if 0 <= x + dx < screen.width and 0 <= y + dy < screen.height:
                r, g, b = screen.pixel(x + dx, y + dy)
                white += min(r, g, b) > 225 and max(r, g, b) - min(r, g, b) < 20
                # The dimmed red is drawn two-thirds opaque: over a dark wall it is as dark as
                # (180, 90, 85), over the sky as pale as (235, 150, 150).
                pink += r > 150 and g < 0.75 * r and b < 0.75 * r
        if pink >= 2:
            return "blocked"
        return "clear" if white >= 2 else None

    def crosshair_at(self, at, timeout=1.0):
        """The first frame with the crosshair drawn at `at`, and its state."""
        deadline = time.monotonic() + timeout
        screen = self.d.capture()
        while True:
            state = self.crosshair(screen, at)
            if state is not None or time.monotonic() > deadline:
                return screen, state
            screen = self.next_frame(screen, timeout=0.5)

    def turn(self, px, py=0):
        """Right-drag the camera round by `px` pixels and up or down by `py` (sensitivity 1: 500
        px a radian)."""
        # In strokes that fit inside the window (and clear of its panning edges), as a hand
        # lifts and drags again. One xdotool run: the motion events come at a hand's pace, a
        # frame or so apart.
        strokes = max(1, int(max(abs(px), abs(py)) // 400) + (max(abs(px), abs(py)) % 400 > 0))
        sx, sy = px / strokes, py / strokes
        x0 = int(WIDTH * 0.5 - sx * 0.5)
        y0 = int(HEIGHT * 0.5 - sy * 0.5)
        chain = []
        for _ in range(strokes):
            chain += ["mousemove", x0, y0, "mousedown", 3]
            for k in range(1, 9):
                chain += ["sleep", "0.03", "mousemove", int(x0 + sx * k / 8),
                          int(y0 + sy * k / 8)]
            chain += ["mouseup", 3, "sleep", "0.03"]
        chain += ["mousemove", int(WIDTH * 0.5), int(HEIGHT * 0.5)]
        self.d.xdotool(*chain)
        time.sleep(0.25)

    def swap_shoulder(self):
        self.d.key("q")
        self.shoulder = "left" if self.shoulder == "right" else "right"
        time.sleep(0.4)

    def walk(self, on):
        if on and not self.walking:
            self.d.key_down("w")
            # Up to speed before the look, as a person already walking is: a target's motion
            # on screen between the two frames is then the motion it keeps until the click.
            time.sleep(WALK_SETTLE_S)
        elif not on and self.walking:
            self.d.key_up("w")
        self.walking = on


def play(part):
    args = lib.parse_args()
    why = x_display.available()
    lib.check(why is None, f"a driven display: {why}")
    keep = os.environ.get("HOWL_KEEP_SCREENSHOT")
    if keep:
        os.makedirs(keep, exist_ok=True)
    display = x_display.Display(WIDTH, HEIGHT)
    server = lib.start_server(args.bin_dir, "--no-discovery", "--intermission", "1")
    netsim = None
    port = server.port
    if part == "lag":
        netsim, port = lib.start_netsim(args.bin_dir, server.port, "--latency", "50", "--loss",
                                        "2", "--seed", "27")
    env = dict(display.env, LIBGL_ALWAYS_SOFTWARE="1",
               XDG_CONFIG_HOME=os.path.join(keep or "/tmp", f"person-{part}-{os.getpid()}"))
    if "ASAN_OPTIONS" in env:
        env["ASAN_OPTIONS"] += ":detect_leaks=0"  # Mesa's unattributed allocations
    client = lib.Process([os.path.join(args.bin_dir, "howl"), "--connect", f"127.0.0.1:{port}",
                          "--name", "person", "--width", str(WIDTH), "--height", str(HEIGHT),
                          "--mute"], "client", env=env)
    player = Player(display, server, keep)
    player.client = client
    try:
        server.wait_for_line(r" join id=\d+ name=person", timeout=20)
        time.sleep(2.0)  # the first snapshots, the camera placed
        display.move_pointer(WIDTH * 0.5, HEIGHT * 0.5)
        # As a person plays: shoot what is in view, a third of the shots on the move; turn the
        # camera when nothing is; step aside when the gun's line is blocked; walk on after a
        # turn all the way round; change shoulders every few shots.
        # The camera starts looking down on the player; level it so that far targets sit
        # inside the screen rather than in its top edge.
        player.turn(0, -130)
        started = time.monotonic()
        heading = 0.0  # px of right-drag turned since the start (500 px a radian)
        looks = []     # (heading, openness) of the empty looks since the last shot or walk
        attempt = 0
        while len(player.clicks) < CLICKS and time.monotonic() - started < PLAY_S:
            attempt += 1
            if client.proc.poll() is not None:
                lib.check(False, f"the client is running: {client.stderr()}")
            if len(player.clicks) // 6 % 2 != ["right", "left"].index(player.shoulder):
                player.swap_shoulder()
            player.walk(attempt % 3 == 0)
            shot = player.shoot_one()
            player.walk(False)
            if shot == "blocked":
                side = "d" if attempt % 2 else "a"
                display.key_down(side)
                time.sleep(0.5)
                display.key_up(side)
            elif not shot:
                looks.append((heading, player.last_openness))
                if len(looks) >= TURNS_ROUND:
                    # Nothing all the way round: somewhere else, toward the most open view.
                    best = max(looks, key=lambda look: look[1])[0]
                    round_px = 2 * math.pi * 500
                    delta = (best - heading + round_px / 2) % round_px - round_px / 2
                    player.turn(delta)
                    heading += delta
                    before = display.capture()
                    player.walk(True)
                    time.sleep(2.5)
                    player.walk(False)
                    if same_view(before, display.capture()):
                        # Walked into something and stayed: the other way.
                        player.turn(round_px / 2)
                        heading += round_px / 2
                        player.walk(True)
                        time.sleep(2.5)
                        player.walk(False)
                    looks = []
                else:
                    player.turn(TURN_PX)
                    heading += TURN_PX
            if shot:
                looks = []
    finally:
        player.walk(False)
        if keep:
            display.capture().write_png(os.path.join(keep, f"person_{part}_last.png"))
        client.proc.terminate()
        try:
            client.proc.wait(timeout=20)
        except Exception:
            client.proc.kill()
        if netsim is not None:
            lib.stop_netsim(netsim)
        server.proc.terminate()
        server.wait(10)
        print("\n".join(l for l in server.out_lines if " score " in l or " stats " in l or "reject" in l))
        display.close()

    blocked_at_click = [c for c in player.clicks if c["blocked"]]
    # Clicks the crosshair showed blocked in the frame they were read in are the HUD's warning
    # heeded too late, not the aim missing; a miss whose crosshair covered no target in that
    # frame (the target moved on, or went behind something, after the look) is the player's
    # hand, not the game: both counted apart. What is judged is what the issue asks: of the
    # clicks with the crosshair on a target, how many score.
    off_at_click = [c for c in player.clicks
                    if not c["scored"] and not c["covered"] and not c["blocked"]]
    clicks = [c for c in player.clicks if not c["blocked"] and c not in off_at_click]
    # The reading is checked on the hits: nearly every click that scored had red under it.
    covered_hits = sum(c["covered"] for c in player.clicks if c["scored"])
    scored = [c for c in clicks if c["scored"]]
    distances = [c["distance"] for c in scored if c["distance"] is not None]

    def share(rows):
        return f"{sum(c['scored'] for c in rows)}/{len(rows)}" if rows else "0/0"

    print(f"{part}: {len(scored)}/{len(clicks)} clicks scored "
          f"({100.0 * len(scored) / max(len(clicks), 1):.1f}%); "
          f"standing {share([c for c in clicks if not c['walking']])}, "
          f"walking {share([c for c in clicks if c['walking']])}, "
          f"right shoulder {share([c for c in clicks if c['shoulder'] == 'right'])}, "
          f"left {share([c for c in clicks if c['shoulder'] == 'left'])}, "
          f"moving on screen {share([c for c in clicks if c['moving']])}; "
          f"{player.blocked} passed over with the gun's line blocked, "
          f"{len(blocked_at_click)} clicked as it closed, {len(off_at_click)} missed with the "
          f"crosshair off the target when clicked ({covered_hits} of the "
          f"{sum(c['scored'] for c in player.clicks)} hits read as on it); "
          + (f"hits from {min(distances):.1f} m to {max(distances):.1f} m" if distances
             else "no hits"))
    for c in clicks:
        if not c["scored"]:
            print(f"  missed: at {c['at']} area {c['area']} walking={c['walking']} "
                  f"shoulder={c['shoulder']} moving={c['moving']}")
    hits = sum(c["scored"] for c in player.clicks)
    lib.check(covered_hits >= 0.9 * hits,
              f"{part}: the screen reads the crosshair on the target for nearly every hit "
              f"({covered_hits} of {hits}), so the misses read as off it were off it")
    lib.check(len(clicks) >= MIN_CLICKS,
              f"{part}: {len(clicks)} clicks made (at least {MIN_CLICKS})")
    bar = 0.95 if part == "clean" else 0.90
    lib.check(len(scored) >= bar * len(clicks),
              f"{part}: {len(scored)}/{len(clicks)} clicks scored (at least {bar:.0%})")
    print(f"play as a person ({part}): ok")


if __name__ == "__main__":
    a = lib.parse_args()
    play(a.part or "clean")
