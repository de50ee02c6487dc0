"""A first-order low-pass of one (x, y) pair in plain floats: the One Euro filter with
beta 0 (`one_euro.OneEuro(cutoff, 0.0)`, its oracle) at a few percent of its cost per call.

    f = PairLowPass(4.0)       # cutoff, Hz
    x, y = f(x, y, t)          # t seconds; a NaN sample, or time that did not advance, restarts
"""
from __future__ import annotations

import math


class PairLowPass:
    """y += a (x - y) per coordinate, a = 1 / (1 + 1 / (2 pi cutoff dt)) (`one_euro.smoothing_factor`).

    Parameters
    ----------
    cutoff : float
        Hz; inf passes every sample unchanged.
    """

    def __init__(self, cutoff: float):
        self.cutoff = float(cutoff)
        self._state: tuple[float, float, float] | None = None      # (x, y, t)

    def reset(self) -> None:
        """Forget the state: the next sample passes unfiltered."""
        self._state = None

    def __call__(self, x: float, y: float, t: float) -> tuple[float, float]:
        """The filtered pair at time t (s): (x, y) floats."""
        s = self._state
        if s is None or t <= s[2] or not (math.isfinite(x) and math.isfinite(y) and math.isfinite(s[0])
                                          and math.isfinite(s[1])):
            self._state = (x, y, t)
            return x, y
        a = 1.0 if math.isinf(self.cutoff) else 1.0 / (1.0 + 1.0 / (2.0 * math.pi * self.cutoff * (t - s[2])))
        fx, fy = s[0] + a * (x - s[0]), s[1] + a * (y - s[1])
        self._state = (fx, fy, t)
        return fx, fy
