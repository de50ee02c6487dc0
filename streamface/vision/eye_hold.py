"""A frame whose lid edges lie inside the dark band cannot say the eye closes.

The window kernel (`_eye_kernels.eye_opening`) finds the lid edges as the strongest
brightness steps above and below the iris, and an open eye's edges lie outside its
dark band (the band holds the lashes). When the window jumps (a misplaced corner
swings the tracked face's roll: cap12's left eye, frames 103-107, the head still),
the step found is the iris's own, inside the band, and the eye read 0.44-0.6 open
while wide open. Such a frame of one eye, while the other eye's edges are where they
belong and it reads open, reads no less open than that eye's last reading, for at
most `HOLD_FRAMES` frames; a blink closes both eyes and is not held.
"""
from __future__ import annotations

import numpy as np

#: An edge more than this inside the band (window pixels) is not a lid's.
EDGE_INSIDE_TOL = 1.0
#: The other eye must read at least this open (1: the subject's open eye).
HOLD_OTHER_OPEN = 0.9
#: At most this many frames in a row are held.
HOLD_FRAMES = 8


def edges_inside_band(rows: np.ndarray) -> bool:
    """Whether a lid edge of the kernel's rows (5,) [band top, band bottom, upper edge,
    lower edge, dark width] (window pixels) lies inside the band by more than
    EDGE_INSIDE_TOL; False where the rows are not finite."""
    top, bottom, up, down, _ = rows
    return bool(up > top + EDGE_INSIDE_TOL or down < bottom - EDGE_INSIDE_TOL)


class EdgeHold:
    """Per eye, the last reading used, and how many frames in a row it has held."""

    def __init__(self, enabled: bool = True) -> None:
        """enabled: False passes every reading through (as before)."""
        self.enabled = enabled
        self._last: dict = {}

    def reset(self) -> None:
        """Forget the last readings (a face lost and found again is not held at the old one's)."""
        self._last.clear()

    def reading(self, side: str, this: tuple, this_inside: bool, other_open: float,
                other_inside: bool) -> tuple:
        """The reading (openness, centre, gap) to use for eye `side`.

        Parameters
        ----------
        this : tuple of 3 floats
            This frame's (openness, centre, gap) of the eye (`EyeOpenness.measure_eye`).
        this_inside, other_inside : bool
            `edges_inside_band` of this eye's and of the other eye's rows.
        other_open : float
            The other eye's openness this frame.
        """
        last, held = self._last.get(side, (None, 0))
        if (self.enabled and this_inside and not other_inside and other_open > HOLD_OTHER_OPEN
                and last is not None and held < HOLD_FRAMES):
            used = this if this[0] >= last[0] else last
            self._last[side] = (used, held + 1)
            return used
        self._last[side] = (this, 0) if np.isfinite(this[0]) else (None, 0)
        return this
