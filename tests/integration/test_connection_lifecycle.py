"""The player's connection lifecycle and the screens, in the real client under Xvfb, driven by real
X input (xdotool moves the pointer, clicks and presses keys in the client's window).

connect-fail: `howl --connect` to a port nothing listens on, to an address with a bad port, to a
host that does not resolve, and to a host without a port (the default port 7777, when nothing
listens there) each exits 1 within 5 s with exactly one line on stderr that says why.
lost: a real howl-server is SIGKILLed under a client in its match; within 3 s the client shows
the "Connection lost" screen (its red title in the screen's window, the game dimmed behind it,
no HUD panel claiming a match goes on) and Quit on it ends the client with exit 0.
shutdown: the same with SIGTERM: the amber "Server shut down" screen with the same buttons.
disconnect: Esc opens the menu; Disconnect opens Find games (the client keeps running); Esc
there goes back to the connection screen that says the player left.
menus: at 640x360, Esc opens the menu, Settings opens over it, Esc closes Settings back to the
menu, Esc closes the menu, and the next Esc opens the menu again (not Settings); every screen's
window lies inside the 640x360 window with nothing to scroll to, and every button on screen.
intermission: once three skilled bots have cleared a round, with the scoreboard up, Esc opens
the menu drawn over the scoreboard and Settings opens with no window drawn over it; each
picture's window list (in the order drawn) says so and its pixels show the screen's window.

howl-check --screen-shots writes each screen's picture once it settles, with a line naming its
window, buttons and every window drawn (last on top); the test clicks those buttons and checks
those pictures' pixels.
HOWL_KEEP_SCREENSHOT=DIR keeps the pictures."""

import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import howl_testlib as lib  # noqa: E402
from test_client_screenshot import read_png  # noqa: E402

WIDTH, HEIGHT = 640, 360
SHOT = re.compile(r"howl: wrote (\S+) \((\d+)x(\d+)\), screen (\S+) at (-?\d+) (-?\d+) (\d+) (\d+)"
                  r"(, overflows)?$")
BUTTON = re.compile(r"howl:   button (.+) at (-?\d+) (-?\d+) (\d+) (\d+)$")
WINDOW = re.compile(r"howl:   window (.+) at (-?\d+) (-?\d+) (\d+) (\d+)$")


def expect(condition, message):
    lib.check(condition, message)


def client_env(tmp):
    env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1", XDG_CONFIG_HOME=tmp)
    if "ASAN_OPTIONS" in env:
        env["ASAN_OPTIONS"] += ":detect_leaks=0"  # Mesa's unattributable allocations
    return env


class Client:
    """howl-check in its own Xvfb, flat out at fixed steps, writing a picture of each screen.
    The X display is printed first so xdotool can reach the window."""

    def __init__(self, args, tmp, extra):
        self.shots_dir = os.path.join(tmp, "shots")
        os.makedirs(self.shots_dir, exist_ok=True)
        check = os.path.join(args.bin_dir, "howl-check")
        command = ('echo "display $DISPLAY"; exec "$0" "$@"')
        self.proc = lib.Process(
            [lib.xvfb_run(), "-a", "-s", f"-screen 0 {WIDTH}x{HEIGHT}x24", "sh", "-c", command,
             check, "--frames", "100000000", "--width", str(WIDTH), "--height", str(HEIGHT),
             "--screen-shots", self.shots_dir, *extra], "client", env=client_env(tmp))
        line = self.proc.wait_for_line(r"^display :\d+", timeout=20)
        self.display = line.split()[1]
        self.seen = 0  # picture lines already taken
        self.windows = []  # the last picture's windows, bottom first: (name, (x, y, w, h))

    def next_shot(self, screen, timeout):
        """The next picture written after the last one taken: (path, rect, overflows,
        buttons), which must be of `screen`."""
        deadline = time.time() + timeout
        while time.time() < deadline:
            lines = list(self.proc.out_lines)
            for i in range(self.seen, len(lines)):
                m = SHOT.search(lines[i])
                if not m:
                    continue
                self.seen = i + 1
                expect(m.group(4) == screen,
                       f"the next screen shown is {screen} (got {m.group(4)})")
                buttons = {}
                self.windows = []
                for later in lines[i + 1:]:
                    b = BUTTON.search(later)
                    w = WINDOW.search(later)
                    if b:
                        buttons[b.group(1)] = tuple(int(v) for v in b.group(2, 3, 4, 5))
                    elif w:
                        self.windows.append((w.group(1), tuple(int(v) for v in w.group(2, 3, 4, 5))))
                    else:
                        break
                keep = os.environ.get("HOWL_KEEP_SCREENSHOT")
                if keep:
                    shutil.copyfile(m.group(1), os.path.join(keep, os.path.basename(m.group(1))))
                rect = tuple(int(v) for v in m.group(5, 6, 7, 8))
                return m.group(1), rect, m.group(9) is not None, buttons
            if self.proc.proc.poll() is not None:
                break
            time.sleep(0.02)
        raise AssertionError(f"no picture of screen {screen} within {timeout} s\nstdout:\n"
                             f"{self.proc.stdout()[-3000:]}\nstderr:\n{self.proc.stderr()[-2000:]}")

    def xdotool(self, *args, check=True):
        env = dict(os.environ, DISPLAY=self.display)
        subprocess.run(["xdotool", *args], env=env, check=check, timeout=10)

    def key(self, name):
        # The pointer inside the window gives it the keyboard (no window manager here).
        self.xdotool("mousemove", "5", str(HEIGHT - 5), "key", name)

    def click(self, buttons, label):
        expect(label in buttons, f"the screen has a {label} button ({sorted(buttons)})")
        x, y, w, h = buttons[label]
        self.xdotool("mousemove", str(x + w // 2), str(y + h // 2))
        time.sleep(0.1)  # a frame sees the pointer over the button before the press
        # A click that quits takes the X server with the client, maybe before xdotool is done.
        self.xdotool("click", "1", check=False)

    def kill(self):
        self.proc.kill()


def lum(p):
    return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]


def check_window(path, rect, what):
    """The screen's window is drawn where the client says: inside it ImGui's near-black window
    background and its blue buttons (the arena behind is grey, its targets red), and its title
    bar's blue along its top."""
    width, height, rows = read_png(path)
    expect((width, height) == (WIDTH, HEIGHT), f"{what}: a {WIDTH}x{HEIGHT} picture")
    x, y, w, h = rect
    dark = total = 0
    for yy in range(y + 22, y + h - 2, 2):
        for xx in range(x + 2, x + w - 2, 2):
            r, g, b = rows[yy][xx]
            total += 1
            dark += max(r, g, b) < 45 or (b > r + 40 and b >= g)
    title = sum(1 for xx in range(x + 2, x + w - 2)
                for yy in range(y + 2, y + 16)
                if 30 <= rows[yy][xx][0] <= 55 and 60 <= rows[yy][xx][1] <= 90
                and 105 <= rows[yy][xx][2] <= 140)
    print(f"{what}: window {rect}, {dark} of {total} sampled pixels window-coloured, title bar {title}")
    expect(total > 0 and dark > 0.85 * total, f"{what}: its window's background fills its rect")
    expect(title > 0.5 * (w - 4) * 14, f"{what}: with its title bar along the top")
    return rows


def check_fits(rect, overflows, buttons, what):
    x, y, w, h = rect
    expect(x >= 0 and y >= 0 and x + w <= WIDTH and y + h <= HEIGHT,
           f"{what}: its window {rect} lies inside {WIDTH}x{HEIGHT}")
    expect(not overflows, f"{what}: nothing in it needs scrolling")
    for label, (bx, by, bw, bh) in buttons.items():
        expect(bx >= x and by >= y and bx + bw <= x + w and by + bh <= y + h,
               f"{what}: button {label} is inside the window")


def check_connection_screen(path, rect, buttons, title_colour, what):
    rows = check_window(path, rect, what)
    x, y, w, h = rect
    # The title is the first line under the title bar, in the colour of the kind of end.
    titled = sum(1 for yy in range(y + 20, y + 50) for xx in range(x, x + w)
                 if title_colour(*rows[yy][xx]))
    # The HUD's status panel (score, targets, round) sits top left; with the game dimmed and
    # the panel gone nothing there is as bright as its text.
    bright = sum(1 for yy in range(0, 100) for xx in range(0, 180) if lum(rows[yy][xx]) > 200)
    print(f"{what}: title pixels {titled}, bright pixels top left {bright}")
    expect(titled > 60, f"{what}: its title in the expected colour")
    expect(bright == 0, f"{what}: no HUD panel top left claims a match goes on")
    for label in ("Reconnect", "Find games", "Quit"):
        expect(label in buttons, f"{what}: a {label} button")
    check_fits(rect, False, buttons, what)


def is_red_title(r, g, b):
    return r > 200 and 80 <= g <= 150 and 70 <= b <= 140


def is_amber_title(r, g, b):
    return r > 200 and 170 <= g <= 235 and 90 <= b <= 150


def quit_client(client, buttons, what):
    client.click(buttons, "Quit")
    rc = client.proc.wait(timeout=20)
    expect(rc == 0, f"{what}: Quit ends the client with exit 0 (got {rc})")


def part_connect_fail(args, tmp):
    howl = os.path.join(args.bin_dir, "howl")
    cases = [("nothing listening", f"127.0.0.1:{lib.free_udp_port()}", "did not answer"),
             ("bad port", "nonsense:port:x", "invalid port"),
             ("unresolvable host", "no-such-host.invalid:7777", "cannot resolve host")]
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        try:
            s.bind(("127.0.0.1", 7777))
            default_free = True
        except OSError:
            default_free = False
    if default_free:
        cases.append(("no port", "127.0.0.1", "127.0.0.1:7777 did not answer"))
    else:
        print("skip: the no-port case (something holds UDP port 7777 here)")
    for what, address, says in cases:
        # Timed from howl's own start, once its X server is up.
        started = os.path.join(tmp, "started")
        proc = subprocess.run(
            [lib.xvfb_run(), "-a", "-s", f"-screen 0 {WIDTH}x{HEIGHT}x24", "sh", "-c",
             'date +%s.%N > "$0"; exec "$@"', started, howl, "--connect", address, "--width",
             str(WIDTH), "--height", str(HEIGHT)],
            env=client_env(tmp), capture_output=True, text=True, timeout=60)
        with open(started) as f:
            elapsed = time.time() - float(f.read())
        lines = proc.stderr.strip().splitlines()
        print(f"{what}: exit {proc.returncode} after {elapsed:.2f} s: {lines}")
        expect(proc.returncode == 1, f"{what} ({address}): exit 1 (got {proc.returncode})")
        expect(elapsed < 5.0, f"{what}: within 5 s ({elapsed:.2f} s)")
        expect(len(lines) == 1 and lines[0].startswith("howl: cannot connect: ") and
               says in lines[0], f"{what}: one line on stderr saying '{says}': {lines}")


def in_match(args, tmp):
    """A server on a free port and a client in its match; returns (server, client)."""
    server = lib.start_server(args.bin_dir)
    client = Client(args, tmp, ["--connect", f"127.0.0.1:{server.port}"])
    client.next_shot("game", timeout=60)
    return server, client


def part_lost(args, tmp):
    server, client = in_match(args, tmp)
    try:
        server.proc.kill()  # SIGKILL: no word to the client, its packets just stop
        killed = time.time()
        path, rect, _, buttons = client.next_shot("connection-lost", timeout=10)
        elapsed = time.time() - killed
        print(f"lost: the screen was drawn {elapsed:.2f} s after the kill")
        expect(elapsed < 3.0, f"lost: the screen shows within 3 s of the kill ({elapsed:.2f} s)")
        expect(any(line.startswith("howl: connection lost: Nothing heard from 127.0.0.1:")
                   for line in client.proc.out_lines), "lost: the client logs the lost connection")
        check_connection_screen(path, rect, buttons, is_red_title, "lost")
        quit_client(client, buttons, "lost")
    finally:
        server.kill()
        client.kill()


def part_shutdown(args, tmp):
    server, client = in_match(args, tmp)
    try:
        server.proc.send_signal(signal.SIGTERM)
        expect(server.wait(timeout=5) == 0, "shutdown: the server exits 0 on SIGTERM")
        path, rect, _, buttons = client.next_shot("connection-shut-down", timeout=10)
        expect(client.proc.proc.poll() is None, "shutdown: the client's window stays open")
        expect(any(line.startswith("howl: server shut down: 127.0.0.1:")
                   for line in client.proc.out_lines), "shutdown: the client logs the shutdown")
        check_connection_screen(path, rect, buttons, is_amber_title, "shutdown")
        quit_client(client, buttons, "shutdown")
    finally:
        server.kill()
        client.kill()


def part_disconnect(args, tmp):
    server, client = in_match(args, tmp)
    try:
        client.key("Escape")
        path, rect, _, buttons = client.next_shot("menu", timeout=10)
        check_window(path, rect, "menu")
        client.click(buttons, "Disconnect")
        path, rect, overflows, buttons = client.next_shot("find-games", timeout=10)
        expect(client.proc.proc.poll() is None, "disconnect: the client keeps running")
        server.wait_for_line(r" leave id=\d+ .*reason=", timeout=5)
        check_window(path, rect, "find games after Disconnect")
        check_fits(rect, overflows, buttons, "find games")
        client.key("Escape")
        path, rect, _, buttons = client.next_shot("connection-left", timeout=10)
        check_window(path, rect, "left")
        quit_client(client, buttons, "disconnect")
    finally:
        server.kill()
        client.kill()


def part_menus(args, tmp):
    client = Client(args, tmp, ["--bots", "1", "--bot-fire-interval", "30"])
    try:
        client.next_shot("game", timeout=60)
        client.key("Escape")
        path, rect, overflows, buttons = client.next_shot("menu", timeout=10)
        check_window(path, rect, "menu")
        check_fits(rect, overflows, buttons, "menu")
        client.click(buttons, "Settings")
        path, rect, overflows, buttons = client.next_shot("settings", timeout=10)
        check_window(path, rect, "settings")
        check_fits(rect, overflows, buttons, "settings")
        expect("Back" in buttons and sum(b.startswith("key ") for b in buttons) == 9,
               f"settings: its Back button and nine key bindings are on screen ({sorted(buttons)})")
        client.key("Escape")
        client.next_shot("menu", timeout=10)
        client.key("Escape")
        client.next_shot("game", timeout=10)
        # The old trap: Settings opened once came back with the next Esc.
        client.key("Escape")
        path, rect, _, buttons = client.next_shot("menu", timeout=10)
        check_window(path, rect, "menu again")
        client.click(buttons, "Find games")
        path, rect, overflows, buttons = client.next_shot("find-games", timeout=10)
        check_window(path, rect, "find games from the menu")
        check_fits(rect, overflows, buttons, "find games")
        client.key("Escape")
        path, rect, _, buttons = client.next_shot("menu", timeout=10)
        quit_client(client, buttons, "menus")
    finally:
        client.kill()


def overlap(a, b):
    ax, ay, aw, ah = a
    bx, by, bw, bh = b
    return ax < bx + bw and bx < ax + aw and ay < by + bh and by < ay + ah


def check_on_top(windows, name, what):
    """`name` is drawn, and no window drawn after it covers any of it; returns its index in the
    order drawn."""
    names = [n for n, _ in windows]
    print(f"{what}: windows in the order drawn: {windows}")
    expect(name in names, f"{what}: its window {name} is drawn ({names})")
    i = names.index(name)
    over = [n for n, r in windows[i + 1:] if overlap(r, windows[i][1])]
    expect(not over, f"{what}: nothing is drawn over {name} (over it: {over})")
    return i


def part_intermission(args, tmp):
    client = Client(args, tmp, ["--bots", "3", "--bot-skill", "1", "--after-round-end"])
    try:
        client.next_shot("game", timeout=60)
        client.proc.wait_for_line(r"^howl: round over after", timeout=180)
        client.key("Escape")
        path, rect, overflows, buttons = client.next_shot("menu", timeout=10)
        windows = client.windows
        menu = check_on_top(windows, "howl", "intermission menu")
        names = [n for n, _ in windows]
        expect("Scoreboard" in names, f"intermission menu: the scoreboard is up ({names})")
        board = names.index("Scoreboard")
        expect(board < menu, "intermission menu: the menu is drawn after (over) the scoreboard")
        expect(overlap(windows[board][1], rect),
               f"intermission menu: the menu {rect} covers part of the scoreboard "
               f"{windows[board][1]}")
        check_window(path, rect, "intermission menu")
        check_fits(rect, overflows, buttons, "intermission menu")
        # The round banner and the scoreboard under the menu fit the window too.
        for name, (x, y, w, h) in windows:
            expect(x >= 0 and y >= 0 and x + w <= WIDTH and y + h <= HEIGHT,
                   f"intermission: window {name} {(x, y, w, h)} lies inside {WIDTH}x{HEIGHT}")
        client.click(buttons, "Settings")
        path, rect, overflows, buttons = client.next_shot("settings", timeout=10)
        check_on_top(client.windows, "Settings", "intermission settings")
        expect("howl" not in [n for n, _ in client.windows],
               "intermission settings: the menu is not drawn under Settings")
        check_window(path, rect, "intermission settings")
        check_fits(rect, overflows, buttons, "intermission settings")
        client.key("Escape")
        path, rect, _, buttons = client.next_shot("menu", timeout=10)
        quit_client(client, buttons, "intermission")
    finally:
        client.kill()


PARTS = {"connect-fail": part_connect_fail, "lost": part_lost, "shutdown": part_shutdown,
         "disconnect": part_disconnect, "menus": part_menus, "intermission": part_intermission}


def main():
    args = lib.parse_args()
    if lib.xvfb_run() is None or shutil.which("xdotool") is None:
        print("FAIL: needs Xvfb and xdotool (scripts/install-deps.sh installs both)")
        sys.exit(1)
    parts = [args.part] if args.part else list(PARTS)
    for name in parts:
        expect(name in PARTS, f"part {name} exists")
        with tempfile.TemporaryDirectory() as tmp:
            PARTS[name](args, tmp)
    print("connection lifecycle: ok")


if __name__ == "__main__":
    main()
