"""A private Xvfb display that a test drives as a person does: it reads the screen (XGetImage on
the root window, through libX11 with ctypes) and sends real input events with xdotool, which
go through the X server to the window like a mouse's and a keyboard's."""

import ctypes
import ctypes.util
import os
import select
import shutil
import signal
import subprocess
import time

from xvfb_exec import die_with_parent

_ZPIXMAP = 2
_ALL_PLANES = 0xFFFFFFFF


class _XImage(ctypes.Structure):
    # The leading fields of Xlib's XImage, as far as the pixel layout.
    _fields_ = [("width", ctypes.c_int), ("height", ctypes.c_int), ("xoffset", ctypes.c_int),
                ("format", ctypes.c_int), ("data", ctypes.c_void_p),
                ("byte_order", ctypes.c_int), ("bitmap_unit", ctypes.c_int),
                ("bitmap_bit_order", ctypes.c_int), ("bitmap_pad", ctypes.c_int),
                ("depth", ctypes.c_int), ("bytes_per_line", ctypes.c_int),
                ("bits_per_pixel", ctypes.c_int)]


def available():
    """Why this machine cannot run a driven display, or None when it can."""
    if shutil.which("Xvfb") is None:
        return "Xvfb is not installed"
    if shutil.which("xdotool") is None:
        return "xdotool is not installed"
    if ctypes.util.find_library("X11") is None:
        return "libX11 is not installed"
    return None


class Screen:
    """One captured frame of the display: rows of (r, g, b) bytes, read by pixel()."""

    def __init__(self, width, height, stride, data, taken_at):
        self.width = width
        self.height = height
        self.stride = stride
        self.data = data
        self.taken_at = taken_at  # time.monotonic() when it was read

    def pixel(self, x, y):
        # 24-bit TrueColor in 32-bit pixels, least significant byte first: B, G, R, pad.
        i = y * self.stride + x * 4
        return self.data[i + 2], self.data[i + 1], self.data[i]

    def write_png(self, path):
        import struct
        import zlib
        raw = bytearray()
        for y in range(self.height):
            raw.append(0)
            for x in range(self.width):
                raw.extend(self.pixel(x, y))

        def chunk(kind, body):
            return (struct.pack(">I", len(body)) + kind + body +
                    struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))

        with open(path, "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\n")
            f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", self.width, self.height, 8, 2, 0, 0, 0)))
            f.write(chunk(b"IDAT", zlib.compress(bytes(raw), 6)))
            f.write(chunk(b"IEND", b""))


class Display:
    """Xvfb on a display it picks itself; ends with close() or with this process."""

    def __init__(self, width, height):
        read_fd, write_fd = os.pipe()
        self.xvfb = subprocess.Popen(
            ["Xvfb", "-displayfd", str(write_fd), "-nolisten", "tcp", "-screen", "0",
             f"{width}x{height}x24"], pass_fds=(write_fd,), stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, preexec_fn=die_with_parent)
        os.close(write_fd)
        number = b""
        while not number.endswith(b"\n"):
            ready, _, _ = select.select([read_fd], [], [], 20)
            chunk = os.read(read_fd, 16) if ready else b""
            if not chunk:
                self.xvfb.kill()
                raise RuntimeError("Xvfb did not start")
            number += chunk
        os.close(read_fd)
        self.name = ":" + number.decode().strip()
        self.env = dict(os.environ, DISPLAY=self.name)
        self.width = width
        self.height = height
        self._x11 = ctypes.CDLL(ctypes.util.find_library("X11"))
        self._x11.XOpenDisplay.restype = ctypes.c_void_p
        self._x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
        self._x11.XDefaultRootWindow.restype = ctypes.c_ulong
        self._x11.XDefaultRootWindow.argtypes = [ctypes.c_void_p]
        self._x11.XGetImage.restype = ctypes.POINTER(_XImage)
        self._x11.XGetImage.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int,
                                        ctypes.c_int, ctypes.c_uint, ctypes.c_uint,
                                        ctypes.c_ulong, ctypes.c_int]
        self._x11.XFree.argtypes = [ctypes.c_void_p]
        self._x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
        self._dpy = self._x11.XOpenDisplay(self.name.encode())
        if not self._dpy:
            self.close()
            raise RuntimeError(f"cannot open display {self.name}")
        self._root = self._x11.XDefaultRootWindow(self._dpy)

    def capture(self):
        """The whole screen as it is now."""
        img = self._x11.XGetImage(self._dpy, self._root, 0, 0, self.width, self.height,
                                  _ALL_PLANES, _ZPIXMAP)
        taken_at = time.monotonic()
        if not img:
            raise RuntimeError("XGetImage failed")
        image = img.contents
        if image.bits_per_pixel != 32:
            raise RuntimeError(f"unexpected {image.bits_per_pixel} bits per pixel")
        data = ctypes.string_at(image.data, image.bytes_per_line * image.height)
        screen = Screen(image.width, image.height, image.bytes_per_line, data, taken_at)
        # XDestroyImage is a macro; for an image from XGetImage it frees these two.
        self._x11.XFree(image.data)
        self._x11.XFree(img)
        return screen

    def xdotool(self, *args):
        subprocess.run(["xdotool", *[str(a) for a in args]], env=self.env, check=True,
                       timeout=10, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def move_pointer(self, x, y):
        x = min(max(int(round(x)), 0), self.width - 1)
        y = min(max(int(round(y)), 0), self.height - 1)
        self.xdotool("mousemove", x, y)

    def click(self, button=1):
        self.xdotool("click", button)

    def key_down(self, key):
        self.xdotool("keydown", key)

    def key_up(self, key):
        self.xdotool("keyup", key)

    def key(self, key):
        self.xdotool("key", key)

    def close(self):
        if getattr(self, "_dpy", None):
            self._x11.XCloseDisplay(self._dpy)
            self._dpy = None
        if self.xvfb.poll() is None:
            self.xvfb.send_signal(signal.SIGTERM)
            try:
                self.xvfb.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.xvfb.kill()
