"""A private X screen for window tests: Xvfb on a free display, captured with xwd.

`xvfb` and `x11-apps` (for `xwd`) are Debian packages; `.ci/run` installs them.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import time

import numpy as np


def available() -> bool:
    return shutil.which("Xvfb") is not None and shutil.which("xwd") is not None


class XScreen:
    """An Xvfb server (width x height x 24) for the lifetime of a `with` block; `.env`
    is os.environ with DISPLAY pointing at it."""

    def __init__(self, width: int = 1024, height: int = 768):
        self.size = (width, height)

    def __enter__(self) -> "XScreen":
        r, w = os.pipe()
        self._proc = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", f"{self.size[0]}x{self.size[1]}x24",
                                       "-nolisten", "tcp"], pass_fds=(w,),
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(w)
        with os.fdopen(r) as f:
            number = f.readline().strip()
        if not number:
            self._proc.kill()
            raise RuntimeError("Xvfb did not start")
        self.display = f":{number}"
        self.env = {**os.environ, "DISPLAY": self.display}
        return self

    def __exit__(self, *exc) -> None:
        self._proc.terminate()
        self._proc.wait(10)

    def capture_window(self, name: str, timeout_s: float = 30.0) -> np.ndarray:
        """(H, W, 3) uint8 RGB of the window titled `name`, as the X server holds it."""
        deadline = time.monotonic() + timeout_s
        while True:
            res = subprocess.run(["xwd", "-display", self.display, "-name", name, "-silent"],
                                 capture_output=True, timeout=30)
            if res.returncode == 0 and res.stdout:
                return parse_xwd(res.stdout)
            if time.monotonic() > deadline:
                raise TimeoutError(f"no window named {name!r}: {res.stderr.decode(errors='replace').strip()}")
            time.sleep(0.2)


def parse_xwd(data: bytes) -> np.ndarray:
    """Decode a 24/32-bit TrueColor XWD dump (as `xwd` writes it) into (H, W, 3) RGB."""
    head = np.frombuffer(data[:100], ">u4")
    header_size, width, height = int(head[0]), int(head[4]), int(head[5])
    byte_order, bits_per_pixel, bytes_per_line = int(head[7]), int(head[11]), int(head[12])
    red_mask, ncolors = int(head[15]), int(head[19])
    if bits_per_pixel != 32:
        raise ValueError(f"xwd: {bits_per_pixel} bits per pixel not handled")
    start = header_size + 12 * ncolors
    rows = np.frombuffer(data[start:start + bytes_per_line * height], np.uint8).reshape(height, bytes_per_line)
    px = rows[:, :4 * width].reshape(height, width, 4)
    if byte_order == 0:                          # LSBFirst: B G R X for red_mask 0xff0000
        px = px[..., ::-1]
    rgb = px[..., 1:4] if red_mask == 0xFF0000 else px[..., :3]
    return np.ascontiguousarray(rgb)
