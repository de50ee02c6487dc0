"""A small progress bar with the time left on stderr for file work (silent when stderr
is not a terminal).

    retarget [##########..................] 1720/4800  57.3 fps  ETA 0:54
"""
from __future__ import annotations

import sys
import time


class Progress:
    """`with Progress(total, "demo") as bar: ... bar.update()`; ends with one summary line."""

    def __init__(self, total: int | None, label: str, stream=None, enabled: bool | None = None):
        self.total, self.label = total, label
        self.stream = stream or sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.count = 0
        self._t0 = time.monotonic()
        self._last = 0.0

    def update(self, n: int = 1) -> None:
        """Count `n` more items; redraws the bar at most every 0.1 s and at the end."""
        self.count += n
        now = time.monotonic()
        if self.enabled and (now - self._last > 0.1 or self.count == self.total):
            self._last = now
            self.stream.write("\r" + self._line(now))
            self.stream.flush()

    def _line(self, now: float) -> str:
        rate = self.count / max(now - self._t0, 1e-9)
        if self.total:
            frac = min(self.count / self.total, 1.0)
            bar = "#" * int(28 * frac) + "." * (28 - int(28 * frac))
            return f"{self.label} [{bar}] {self.count}/{self.total} {rate:6.1f} fps  ETA {self._eta(rate)}"
        return f"{self.label} {self.count} frames {rate:6.1f} fps"

    def _eta(self, rate: float) -> str:
        """The time left at the rate so far, as m:ss (h:mm:ss past an hour); '-:--' before a rate."""
        if self.count == 0 or rate <= 0:
            return "-:--"
        left = round(max(self.total - self.count, 0) / rate)
        h, m, s = left // 3600, left // 60 % 60, left % 60
        return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"

    def __enter__(self) -> "Progress":
        return self

    def __exit__(self, *exc) -> None:
        if self.enabled:
            self.stream.write("\r" + self._line(time.monotonic()) + "\n")
            self.stream.flush()
