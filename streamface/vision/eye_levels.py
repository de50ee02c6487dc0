"""Each eye's open levels: running medians of its window measures while it reads open.

`OpenLevel` is one such level (the band's height, the lid edges' distance, the band's
height over its dark width, or the eye's corner distance). `teaches` says whether a
frame may move an eye's levels: it must read open, and a frame whose lid edges lie
more than EDGE_SPREAD band heights apart (an open eye's lie 0.9-1.1 apart on the
shared clips; a closed eye's crease taken for its lower lid 1.4-1.9) teaches nothing
while the other eye reads under OTHER_OPEN: franck's long closure at frames 220-268,
both eyes shut looking down, read the right eye open and moved its edge level 9.6 ->
12.2 px, so it read wide after it too.
"""
from __future__ import annotations

import numpy as np

LEVEL_FRAMES = 25             # the first open-eye levels are the median of this many frames
LEVEL_STEP = 0.005            # then each frame moves a level by this share toward the frame's value
EDGE_SPREAD = 1.25
OTHER_OPEN = 0.5


class OpenLevel:
    """A running open-eye level: the median of the first LEVEL_FRAMES values, then a
    sign step toward each new value (a streaming median), frozen while the eye closes."""

    def __init__(self) -> None:
        self.first: list[float] = []
        self.level: float | None = None

    def update(self, x: float, is_open: bool) -> None:
        """Take this frame's value x; is_open: whether it may move the level once set."""
        if self.level is None:
            self.first.append(x)
            if len(self.first) >= LEVEL_FRAMES:
                self.level = float(np.median(self.first))
        elif is_open:
            self.level *= 1.0 + LEVEL_STEP * (1.0 if x > self.level else -1.0)

    def value(self) -> float:
        """The level (the median so far before LEVEL_FRAMES values; NaN before the first)."""
        if self.level is not None:
            return self.level
        return float(np.median(self.first)) if self.first else float("nan")


def teaches(measures: tuple, openness: float, open_at: float, other_open: bool, both_open: bool = True) -> bool:
    """Whether a frame's `measures` (band height, edge distance, shape) of an eye that
    reads `openness` may move its open levels: it reads over `open_at`, and unless
    `both_open` is False, its edges lie within EDGE_SPREAD band heights or the other eye
    reads open (`other_open`: over OTHER_OPEN)."""
    spread = measures[1] > EDGE_SPREAD * measures[0]
    return openness > open_at and (other_open or not spread or not both_open)
