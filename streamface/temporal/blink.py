"""Blink tracking through the eye aspect ratio, one eye at a time (winks stay winks).

The open-eye baseline adapts to the person: it follows the EAR slowly while the eye
is open and freezes while it is closed. Closure = how far the EAR has fallen from
the baseline toward a closed eye's EAR (CLOSED_FRACTION of it), in [0, 1]; with
hysteresis, an eye counts as blinking below CLOSE_AT of the baseline and as open
again above OPEN_AT. The closure drives `orbicularis_oculi_*` directly, so blinks
stay crisp whatever smoothing the other channels get.
"""
from __future__ import annotations

import math

import numpy as np

CLOSE_AT, OPEN_AT = 0.6, 0.75          # fractions of the open-eye baseline
CLOSED_FRACTION = 0.35                 # a closed eye's EAR, as a fraction of the baseline
BASELINE_TAU_S = 3.0                   # time constant of the baseline while the eye is open


class EyeBlink:
    def __init__(self) -> None:
        self.baseline: float | None = None
        self.closed = False
        self._t: float | None = None

    def update(self, ear: float, t: float) -> float:
        """Closure in [0, 1] for this frame's EAR (NaN: the last state is kept)."""
        if not math.isfinite(ear):
            return 1.0 if self.closed else 0.0
        if self.baseline is None:
            self.baseline, self._t = ear, t
            return 0.0
        dt = max(t - self._t, 1e-3) if self._t is not None else 0.04
        self._t = t
        ratio = ear / max(self.baseline, 1e-6)
        if self.closed and ratio > OPEN_AT:
            self.closed = False
        elif not self.closed and ratio < CLOSE_AT:
            self.closed = True
        if not self.closed and ratio > CLOSE_AT:
            a = 1.0 - math.exp(-dt / BASELINE_TAU_S)
            self.baseline += a * (ear - self.baseline)
        closure = min(max((1.0 - ratio) / (1.0 - CLOSED_FRACTION), 0.0), 1.0)
        return closure if self.closed else min(closure, 0.5)     # an open eye's lid lowers at most half-way


class BlinkTracker:
    """Both eyes: update(ear (2,), t) -> (closure (2,), blinking (2,) bool)."""

    def __init__(self) -> None:
        self.eyes = (EyeBlink(), EyeBlink())

    def update(self, ear: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray]:
        c = np.array([e.update(float(x), t) for e, x in zip(self.eyes, ear)])
        return c, np.array([e.closed for e in self.eyes])
