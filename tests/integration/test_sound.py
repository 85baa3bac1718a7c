"""Sound from the real client: `howl-check` in Xvfb with OpenAL Soft's wave-file backend (a
config file named by ALSOFT_CONF: `drivers = wave`, the output file) and `--audio-log`, which
prints each sound as it starts with the output device's clock, i.e. the second of the recording
where it begins (within one mixer update after it). No bots, a 320x180 window (software GL is
slow): the player stands for 40 counted frames, walks forward for 40, stands, and shoots at the
target nearest the view 6 frames before the last of 160, so the footsteps and the shot are well
apart.

1. Only shot.wav and footstep.wav in the `--sounds` folder (one broken hit.wav, the rest
   missing: one warning each, those sounds silent). The recording must hold signal (RMS above
   SIGNAL_RMS) over each logged shot and over each footstep clear of the shot, and be silent
   (every sample below SILENCE_PEAK) everywhere outside the logged sounds' spans, so a sound
   that plays in the wrong place, never, or unlogged fails.
2. `--mute` with every sound: the shot and the footsteps are logged, and the recording is
   silent.
3. No backend (`drivers` naming none that exists): the client says once that it plays silently
   and exits 0.
4. `volume` out of range in config.json: one warning naming the key and the range.
The game binary `howl` runs without any of this (no ALSOFT_CONF needed)."""

import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import howl_testlib as lib  # noqa: E402

SIGNAL_RMS = 0.01  # full scale 1: the quietest sound here (a footstep ~6 m off) is ~0.04
SILENCE_PEAK = 0.002  # full scale 1: about 65 in 16 bits; the mixer's silence is exactly 0
LEAD_S = 0.005  # seconds before a logged start a span begins (the clock is read before it starts)
TAIL_S = 0.08  # seconds after a sound's end a span lasts: the mixer's update (~23 ms) and more
FRAMES = 160
WALK = ("40", "80")
LOG_LINE = re.compile(r"^howl: audio: (\d+\.\d+) s (\w+) (\d+\.\d+) s gain")


def expect(condition, failure):
    if not condition:
        print("FAIL:", failure)
        sys.exit(1)


def read_wav(path):
    """(rate, frames): frames as lists of floats in [-1, 1], one per channel. Reads PCM 16/32-bit
    and IEEE float, plain or extensible; a data size left unfinished (0 or past the end) is
    taken as the rest of the file."""
    with open(path, "rb") as f:
        data = f.read()
    expect(data[:4] == b"RIFF" and data[8:12] == b"WAVE", f"{path}: not a WAV file")
    pos, fmt, pcm = 12, None, None
    while pos + 8 <= len(data):
        cid = data[pos:pos + 4]
        size = struct.unpack("<I", data[pos + 4:pos + 8])[0]
        body = data[pos + 8:pos + 8 + size]
        if cid == b"fmt ":
            fmt = body
        elif cid == b"data":
            pcm = data[pos + 8:] if size == 0 or pos + 8 + size > len(data) else body
            break
        pos += 8 + size + (size & 1)
    expect(fmt is not None and pcm is not None, f"{path}: no fmt or data chunk")
    tag, channels, rate, _, align, bits = struct.unpack("<HHIIHH", fmt[:16])
    if tag == 0xFFFE:
        tag = struct.unpack("<H", fmt[24:26])[0]
    n = len(pcm) // align
    if tag == 3 and bits == 32:
        values = struct.unpack(f"<{n * channels}f", pcm[:n * align])
    elif tag == 1 and bits == 16:
        values = [v / 32768.0 for v in struct.unpack(f"<{n * channels}h", pcm[:n * align])]
    elif tag == 1 and bits == 32:
        values = [v / 2147483648.0 for v in struct.unpack(f"<{n * channels}i", pcm[:n * align])]
    else:
        expect(False, f"{path}: unexpected WAV format {tag}, {bits} bits")
    frames = [values[i * channels:(i + 1) * channels] for i in range(n)]
    return rate, frames


def sounds_logged(stdout):
    """[(start_s, name, length_s)] from the --audio-log lines."""
    out = []
    for line in stdout.splitlines():
        m = LOG_LINE.match(line)
        if m:
            out.append((float(m.group(1)), m.group(2), float(m.group(3))))
    return out


def span(sound):
    start, _, length = sound
    return start - LEAD_S, start + length + TAIL_S


def rms(rate, frames, t0, t1):
    a, b = max(0, int(t0 * rate)), min(len(frames), int(t1 * rate))
    if b <= a:
        return 0.0
    total = sum(v * v for frame in frames[a:b] for v in frame)
    return (total / ((b - a) * len(frames[0]))) ** 0.5


def run_check(check, xvfb, tmp, name, wav_path, extra, drivers="wave", more_conf="", bots=0):
    conf = os.path.join(tmp, f"{name}.alsoft.conf")
    with open(conf, "w") as f:
        f.write(f"[general]\ndrivers = {drivers}\nchannels = stereo\nsample-type = int16\n"
                f"frequency = 44100\n[wave]\nfile = {wav_path}\n{more_conf}")
    env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1", XDG_CONFIG_HOME=os.path.join(tmp, name),
               ALSOFT_CONF=conf)
    env.pop("ALSOFT_DRIVERS", None)
    if "ASAN_OPTIONS" in env:
        env["ASAN_OPTIONS"] += ":detect_leaks=0"
    cmd = [xvfb, "-a", "-s", "-screen 0 1280x720x24", check, "--bots", str(bots), "--audio-log",
           "--width", "320", "--height", "180"] + extra
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=180)
    if proc.returncode != 0:
        print(proc.stdout[-3000:], proc.stderr[-3000:])
    expect(proc.returncode == 0, f"{name}: howl-check exited with {proc.returncode}")
    return proc


def scripted(frames=FRAMES):
    return ["--frames", str(frames), "--script-walk", WALK[0], WALK[1], "--script-fire"]


def check_shot_and_footsteps(check, xvfb, tmp, source_dir):
    sounds = os.path.join(tmp, "two_sounds")
    os.makedirs(sounds)
    for name in ("shot", "footstep"):
        shutil.copy(os.path.join(source_dir, "assets", "sounds", f"{name}.wav"), sounds)
    with open(os.path.join(sounds, "hit.wav"), "wb") as f:
        f.write(b"not a wave file at all")
    wav = os.path.join(tmp, "played.wav")
    proc = run_check(check, xvfb, tmp, "played", wav, ["--sounds", sounds] + scripted())
    expect(proc.stderr.count("hit.wav: not a WAV file (no RIFF/WAVE header) (that sound is "
                             "silent)") == 1, f"one warning for the broken hit.wav: {proc.stderr}")
    for name in ("activate", "round_start", "round_end"):
        expect(proc.stderr.count(f"{name}.wav: no such file (that sound is silent)") == 1,
               f"one warning for the missing {name}.wav: {proc.stderr}")
    expect("2 of 6 sounds" in proc.stdout, f"two sounds loaded: {proc.stdout}")
    logged = sounds_logged(proc.stdout)
    shots = [s for s in logged if s[1] == "shot"]
    steps = [s for s in logged if s[1] == "footstep"]
    expect({s[1] for s in logged} <= {"shot", "footstep"},
           f"only the loaded sounds play: {logged}")
    expect(len(shots) == 1, f"one shot logged: {logged}")
    expect(len(steps) >= 2, f"the walk's footsteps logged: {logged}")

    rate, frames = read_wav(wav)
    duration = len(frames) / rate
    expect(all(s[0] + s[2] <= duration + 0.001 for s in logged),
           f"the recording ({duration:.2f} s) holds every logged sound: {logged}")
    shot_rms = rms(rate, frames, shots[0][0], shots[0][0] + shots[0][2])
    expect(shot_rms > SIGNAL_RMS, f"the shot at {shots[0][0]:.3f} s has RMS {shot_rms:.4f} "
           f"(> {SIGNAL_RMS})")
    shot_span = span(shots[0])
    clear = [s for s in steps if span(s)[1] < shot_span[0] or span(s)[0] > shot_span[1]]
    expect(clear, f"a footstep clear of the shot: {logged}")
    quietest = 1.0
    for s in clear:
        level = rms(rate, frames, s[0], s[0] + s[2])
        expect(level > SIGNAL_RMS,
               f"the footstep at {s[0]:.3f} s has RMS {level:.4f} (> {SIGNAL_RMS})")
        quietest = min(quietest, level)
    merged = []  # the logged sounds' spans as disjoint intervals, in order
    for a, b in sorted(span(s) for s in logged):
        if merged and a <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], b)
        else:
            merged.append([a, b])
    loud, outside, k = 0.0, 0, 0
    for i, frame in enumerate(frames):
        t = i / rate
        while k < len(merged) and merged[k][1] < t:
            k += 1
        if k < len(merged) and merged[k][0] <= t:
            continue
        outside += 1
        loud = max(loud, max(abs(v) for v in frame))
    expect(outside > rate // 4, f"more than 0.25 s outside the sounds ({outside} samples)")
    expect(loud < SILENCE_PEAK, f"peak {loud:.4f} outside every logged sound (< {SILENCE_PEAK})")
    print(f"played: shot RMS {shot_rms:.3f}, {len(clear)} footsteps clear of it with RMS "
          f"{quietest:.3f} or more, "
          f"{outside / rate:.2f} s outside them with peak {loud:.5f}")


def check_muted(check, xvfb, tmp):
    wav = os.path.join(tmp, "muted.wav")
    proc = run_check(check, xvfb, tmp, "muted", wav, ["--mute"] + scripted())
    expect("6 of 6 sounds" in proc.stdout, f"every sound loaded: {proc.stdout}")
    kinds = {s[1] for s in sounds_logged(proc.stdout)}
    for name in ("shot", "footstep"):
        expect(name in kinds, f"muted: {name} still logged: {proc.stdout}")
    rate, frames = read_wav(wav)
    expect(len(frames) > rate, f"muted: a recording of more than 1 s ({len(frames)} frames)")
    peak = max(abs(v) for frame in frames for v in frame)
    expect(peak < SILENCE_PEAK / 10, f"muted: the recording is silent (peak {peak})")
    print(f"muted: {sorted(kinds)} logged, {len(frames) / rate:.2f} s recorded, peak {peak}")


def check_no_device(check, xvfb, tmp):
    """Without an output device the game says so once, plays on, and --audio-log still prints
    each sound it would play (on the steady clock, lengths from the files)."""
    proc = run_check(check, xvfb, tmp, "nodevice", os.path.join(tmp, "none.wav"), scripted(),
                     drivers="no-such-backend")
    line = "howl: audio: no output device, playing silently"
    expect(proc.stdout.count(line) == 1, f"no device: '{line}' once: {proc.stdout}")
    rest = [l for l in proc.stdout.splitlines() if l.startswith("howl: audio: ") and l != line]
    logged = [LOG_LINE.match(l) for l in rest]
    expect(all(logged), f"no device: nothing from audio but the log: {rest[:5]}")
    kinds = {m.group(2) for m in logged if m}
    expect({"shot", "footstep"} <= kinds, f"no device: --audio-log still names the shot and "
                                          f"the footsteps ({sorted(kinds)})")
    lengths = {m.group(2): float(m.group(3)) for m in logged if m}
    expect(all(v > 0.0 for v in lengths.values()), f"no device: lengths from the files {lengths}")
    clocks = [float(m.group(1)) for m in logged if m]
    expect(clocks == sorted(clocks), "no device: the log's clock runs forward")
    print(f"no device: said once, ran silently, logged {len(rest)} sounds {sorted(kinds)}")
    # ALSA with no card to open, as on a machine without sound: alsa-lib's own complaints stay
    # out of the player's terminal, and howl's one line says what happened.
    proc = run_check(check, xvfb, tmp, "nocard", os.path.join(tmp, "none.wav"),
                     ["--frames", "5"], drivers="alsa",
                     more_conf="[alsa]\ndevice = howl_no_such_card\n")
    expect(proc.stdout.count(line) == 1, f"no card: '{line}' once: {proc.stdout}")
    expect("ALSA lib" not in proc.stderr and "ALSA lib" not in proc.stdout,
           f"no card: no lines from the sound library: {proc.stderr[-500:]}")


def check_chimes_follow_shots(check, xvfb, tmp):
    """Bots shooting targets, heard through --audio-log without a device: every target's chime
    (activate) comes after the hit sound of the shot that lit it, at that target, never before:
    another player's shot sounds when the view reaches its tick, and so does its point."""
    proc = run_check(check, xvfb, tmp, "chimes", os.path.join(tmp, "none.wav"),
                     ["--frames", "1500"], drivers="no-such-backend", bots=4)
    events = []
    for line in proc.stdout.splitlines():
        m = re.match(r"^howl: audio: (\d+\.\d+) s (\w+) .* at (\S+) (\S+) (\S+)$", line)
        if m and m.group(2) in ("hit", "activate"):
            events.append((float(m.group(1)), m.group(2),
                           tuple(float(m.group(k)) for k in (3, 4, 5))))
    chimes = [e for e in events if e[1] == "activate"]
    expect(len(chimes) >= 3, f"chimes: the bots lit {len(chimes)} targets (at least 3)")
    used = set()
    for t, _, at in chimes:
        # The hit before it at that target (within a rail target's travel in the delay between
        # the shooter's view and ours), not yet matched to an earlier chime.
        before = [i for i, (th, kind, ph) in enumerate(events)
                  if kind == "hit" and th <= t and i not in used and
                  sum((a - b) ** 2 for a, b in zip(at, ph)) <= 1.5 ** 2]
        expect(before, f"chimes: the chime at {t:.3f} s at {at} follows a hit there")
        used.add(before[-1])
    print(f"chimes: {len(chimes)} chimes, each after its shot's hit sound")


def check_volume_clamped(howl, tmp):
    conf = os.path.join(tmp, "volume")
    os.makedirs(os.path.join(conf, "howl"))
    with open(os.path.join(conf, "howl", "config.json"), "w") as f:
        f.write('{"volume": 3.5, "mute": true}')
    env = dict(os.environ, XDG_CONFIG_HOME=conf)
    env.pop("DISPLAY", None)
    proc = subprocess.run([howl], env=env, capture_output=True, text=True, timeout=30)
    line = "volume 3.5 is outside 0..1; using 1"
    expect(proc.stderr.count(line) == 1, f"settings: one warning '{line}': {proc.stderr}")
    print("settings: volume out of range clamped with one warning")


def main():
    args = lib.parse_args()
    howl = os.path.join(args.bin_dir, "howl")
    check = os.path.join(args.bin_dir, "howl-check")
    expect(os.path.exists(howl), f"{howl} not built")
    expect(os.path.exists(check), f"{check} not built")
    xvfb = lib.xvfb_run()
    expect(xvfb is not None, "xvfb-run not installed (scripts/install-deps.sh installs xvfb)")
    with tempfile.TemporaryDirectory() as tmp:
        check_volume_clamped(howl, tmp)
        check_no_device(check, xvfb, tmp)
        check_chimes_follow_shots(check, xvfb, tmp)
        check_shot_and_footsteps(check, xvfb, tmp, args.source_dir)
        check_muted(check, xvfb, tmp)
    print("PASS")


if __name__ == "__main__":
    main()
