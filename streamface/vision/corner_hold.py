"""The outer eye corners held in the face's frame while the eyes close.

    hold = CornerHold()
    named = hold(named)      # (26, 2) model units (the tracked similarity's frame), in place

The corner finder follows the lids' seam: when the lids shut, the seam's end it
takes for the outer corner slides down (GRID's bbaf2n, frames 43-62: 0.02-0.06 eye
distances against MediaPipe's, and it stays there through the half-open frames between
two blinks). Every point is normalised by the outer corners (`solve.normalize`), so
the brows above them read raised: the sample's frontalis went 0.1 -> 1.0 at each
blink. The corners do not move when the lids shut, so while both eyes read closed
(each eye's aspect ratio under `CLOSED_FRACTION` of its open one) each outer corner
stays where it was in the last open frame, in the tracked face's frame, for at most
`HOLD_FRAMES` frames; one eye closing alone (a wink, a misread) holds nothing. The
next frame's similarity is fitted with the held corners in place of the found ones
(`REFIT`): fitted to the slid corners it carries them, and the held ones with it
(the sample's frontalis at frames 50-58 0.6-0.76 with the found corners in the fit,
0.14-0.21 with the held ones); without the corners at all its scale and turn come
from the inner corners and nostrils alone (franck's brows against the observer lost
0.07-0.09 r).
"""
from __future__ import annotations

import numpy as np

from streamface.points import POINT_INDEX, eye_aspect_ratio

#: Both eyes under this fraction of their open aspect ratio hold the outer corners.
CLOSED_FRACTION = 0.7
#: The open aspect ratio's follow rate per open frame (an exponential mean of open frames).
OPEN_RATE = 0.05
#: At most this many frames in a row are held (a long look down lets the corners go).
HOLD_FRAMES = 50
#: The frame after a held one fits the face's similarity to the rigid points with the outer corners
#: "held" (mapped through the predicted fit), "without" them, or as "found".
REFIT = "held"
#: Where a held corner is kept: in the tracked "face"'s frame, or at its open offset from its eye's
#: "inner" corner (then the fit takes the corners as found).
ANCHOR = "face"
#: Off by default (`Extractor(closure_corners=True)`, `benchmarks/fidelity.py --closure-corners`: on).
#: On, the sample's blinks no longer raise the brows, but against MediaPipe (whose corners slide
#: with its lids) franck's brows lose 0.04-0.07 r and cap13's 0.04-0.18 (a 45-frame look down,
#: frames 93-138, held): docs/fidelity.md, "The brows through a blink".
CLOSURE_CORNERS = False

_OUTER = np.array([POINT_INDEX["eye_r_outer"], POINT_INDEX["eye_l_outer"]])
_INNER = np.array([POINT_INDEX["eye_r_inner"], POINT_INDEX["eye_l_inner"]])


class CornerHold:
    """Per face: the open aspect ratios, the last open frame's outer corners, frames held."""

    def __init__(self, enabled: bool = True) -> None:
        """enabled: False passes every frame's corners through (the way before)."""
        self.enabled = bool(enabled)
        self.reset()

    def reset(self) -> None:
        """Forget the face (a face lost and found again starts afresh)."""
        self._open = None                 # (2,) the open aspect ratios
        self.corners = None               # (2, 2) model units, the last open frame's
        self._held = 0
        self.closed = False               # this frame held its corners

    def __call__(self, named: np.ndarray) -> np.ndarray:
        """The named points (26, 2) model units with the outer corners held while both
        eyes read closed; modified in place and returned."""
        self.closed = False
        if not self.enabled:
            return named
        ear = eye_aspect_ratio(named)
        if not np.isfinite(ear).all():
            return named
        if self._open is None:
            self._open = ear.copy()
        closed = bool((ear < CLOSED_FRACTION * self._open).all())
        if closed and self.corners is not None and self._held < HOLD_FRAMES:
            named[_OUTER] = self.corners if ANCHOR == "face" else named[_INNER] + self._offset
            self._held += 1
            self.closed = True
            return named
        if not closed:
            self._held = 0
            self.corners = named[_OUTER].copy()
            self._offset = self.corners - named[_INNER]
            opening = ear > CLOSED_FRACTION * self._open
            self._open[opening] += OPEN_RATE * (ear[opening] - self._open[opening])
        return named

    def refit_points(self, pts: np.ndarray, conf: np.ndarray, predicted, offsets: np.ndarray) -> tuple:
        """The finders' points (26, 2) image px and confidences (26,) the similarity is fitted to
        after a held frame (`REFIT`): the outer corners at the held ones through the `predicted`
        `Similarity` (less the named points' `offsets` (26, 2) model units), or of no confidence;
        otherwise (and with REFIT "found") the inputs themselves."""
        if not self.closed or REFIT == "found" or ANCHOR == "inner":
            return pts, conf
        if REFIT == "held":
            pts = pts.copy()
            pts[_OUTER] = predicted.to_image(self.corners - offsets[_OUTER])
        else:
            conf = conf.copy()
            conf[_OUTER] = 0.0
        return pts, conf
