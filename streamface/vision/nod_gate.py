"""When each eye's window starts below its brow (`Extractor(eye_below_brow=)`, docs/extraction.md).

The eye finder's window may start `eyes.BROW_GAP` below the brow found first in the same patch
(`eyes.find_eye(brow_v=)`): a brow nodded down onto the eye joins the eye's blob. Some faces' brows sit
that close to the eyes all the time (franck's 0.10 eye distances above the eye's line, cap12's 0.15 face
on and 0.09 at its nod), so the gate reads each brow's height above its eye against the face's own first
frames: scaled so that `ratio` times that calibration is where the window starts to move.
"""
from __future__ import annotations

import math

import numpy as np

from streamface.vision.eyes import BROW_GAP, EYE_ABOVE
from streamface.vision.parts import S

NOD_RATIO = 0.8          # the window moves once a brow is this much nearer its eye than at the start
NOD_FRAMES = 50          # frames whose median brow height is the calibration (2 s at 25 fps)


def brow_row(uv: np.ndarray, conf: np.ndarray, idx: np.ndarray) -> float | None:
    """The lowest patch row (largest v) of one brow's found points (uv (N, 2), conf (N,)); None: none found."""
    bv = [v for v, c in zip(uv[idx, 1].tolist(), conf[idx].tolist()) if c > 0]
    return max(bv) if bv else None


class NodGate:
    """way: False (never, the earlier way), True (every frame, the brow's own row) or a ratio (float > 0): each
    brow's height above its eye's expected line (eye distances) is scaled so that `ratio` times its median
    over the first `frames` frames that had one reads `eyes.EYE_ABOVE + eyes.BROW_GAP` (the height where the
    window's top starts to move): a face whose brows sit near its eyes keeps the earlier window until they
    come nearer still, and the window's top moves continuously with them (none during the first frames)."""

    def __init__(self, way: bool | float = False, frames: int = NOD_FRAMES):
        self.way = way if isinstance(way, bool) else float(way)
        self.frames = int(frames)
        self.reset()

    def reset(self) -> None:
        """Forget the calibration (a new face, after the tracker lost the last)."""
        self._heights: dict[str, list[float]] = {"r": [], "l": []}
        self._base: dict[str, float] = {}

    def rows(self, uv: np.ndarray, conf: np.ndarray, expect: np.ndarray, brows: dict, eyes: dict) -> dict:
        """Each side's brow row to pass to `find_eye(brow_v=)` (or None) this frame. brows, eyes: each
        side's point indices; expect (N, 2): the expected patch points."""
        if self.way is False:
            return {"r": None, "l": None}
        out = {s: brow_row(uv, conf, brows[s]) for s in "rl"}
        if self.way is True:
            return out
        for s in "rl":
            mv = float(expect[eyes[s], 1].mean())
            h = None if out[s] is None else (mv - out[s]) / S
            out[s] = None
            if h is None or not math.isfinite(h):
                continue
            if s not in self._base:
                self._heights[s].append(h)
                if len(self._heights[s]) >= self.frames:
                    self._base[s] = float(np.median(self._heights[s]))
                continue
            out[s] = mv - h * (EYE_ABOVE + BROW_GAP) / (self.way * self._base[s]) * S
        return out
