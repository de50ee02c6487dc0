"""Brow heights tracked against the face's own brows (issue 11).

The patch finder (`parts.find_brow`) places each brow point on the centre of the
darkest band of its column in every frame afresh. Over a whole clip that band's
centre drifts away from the brow: its edges are half-darkness crossings between the
band's minimum and the window's median, and the window takes in the lid crease, the
eye socket's shadow and the forehead's creases, whose darkness changes with the
light and the expression (franck: our brow heights against the reference's, r
0.66 / 0.68, against the observer 0.52 / 0.17 in 2-D; the inner brows' errors
anti-correlated with the brows' own motion, r -0.5 to -0.8 on three clips).

`BrowTracker` measures instead how far each brow's vertical brightness profile has
moved against a template of that same face's profile: the median profile of the first
`TEMPLATE_FRAMES` frames, then fixed, so nothing accumulates (no drift); matched on
row-to-row differences by normalised cross-correlation (`_brow_kernels.profile_shift`),
so brightness and contrast changes do not count. A point's height is the median of
the finder's rows over the template frames plus that shift. The outer brow's profile
is taken half-way toward the middle one (at the mean shape's outer brow column the
brow's faint tail, the temple's edge or the hair is what moves), and placed at the
outer column. A point the finder missed in most template frames takes its level
from its brow's other points by the mean shape (`template_levels`). Measured offline on the extractor's own patches (the same constants on
all three clips with reference points; r of the brow height against the reference's
in the patch frame, right / left inner, middle, outer): franck 0.80 / 0.58 / 0.64,
0.39 / 0.84 / 0.73 -> 0.97 / 0.95 / 0.85, 0.93 / 0.86 / 0.67; cap13 0.59 / 0.27 /
0.32, 0.65 / 0.92 / 0.74 -> 0.95 / 0.99 / 0.87, 0.93 / 0.98 / 0.81.

A single image (a target photo) gives its own template: the finder's rows unchanged.
"""
from __future__ import annotations

import numpy as np

from streamface.points import POINT_INDEX
from streamface.vision import _kernels as K
from streamface.vision import parts
from streamface.vision._brow_kernels import profile_shift
from streamface.vision._track_kernels import tracked_brow_rows
from streamface.vision.median import median_of

#: the six brow points, right then left, inner / mid / outer
BROWS = [POINT_INDEX[f"brow_{s}_{k}"] for s in "rl" for k in ("inner", "mid", "outer")]
_NAN_ROWS = np.full(len(BROWS), np.nan)      # copied per frame: a fraction of np.full's cost
TEMPLATE_FRAMES = 50          # frames whose median profile is the template (2 s at 25 fps)
#: the template's profile rows around the mean brow point, model units: (above, below).
#: WIDE_WINDOW (session 13) takes in more of the forehead and of the lid's crease; replayed
#: against the observer it tracked the brows better on franck, cap12 and cap13 (docs/fidelity.md)
NARROW_WINDOW, WIDE_WINDOW = (0.16, 0.08), (0.22, 0.12)
ABOVE, BELOW = NARROW_WINDOW
MAX_SHIFT = 0.10              # how far a brow may move from its template, model units
HALF_WIDTH = 0.09             # columns averaged either side of the brow's column, model units
OUTER_AT = 0.5                # the outer profile's column: this far from the middle to the outer


def profile_columns() -> np.ndarray:
    """(6,) patch columns of the six brow profiles (the outer two moved inward)."""
    u = parts.MEAN_UV[BROWS, 0].copy()
    for outer, mid in ((2, 1), (5, 4)):
        u[outer] = u[mid] + OUTER_AT * (u[outer] - u[mid])
    return u


def template_levels(finder_rows: np.ndarray) -> np.ndarray:
    """Each brow point's level over the template frames.

    Parameters
    ----------
    finder_rows : (F, 6) float
        The finder's patch rows of the six brow points in F frames (NaN: not found).

    Returns
    -------
    (6,) float
        Patch rows: a point's median where the finder found it in most frames; else
        placed from its brow's other such points by the mean shape (a level from a
        few hits is no level); NaN if its brow has none.
    """
    finder_rows = np.asarray(finder_rows, float)
    mean_v = parts.MEAN_UV[BROWS, 1]
    found = 2 * np.isfinite(finder_rows).sum(axis=0) > len(finder_rows)
    level = np.full(len(BROWS), np.nan)
    for j in np.flatnonzero(found):
        level[j] = median_of(finder_rows[np.isfinite(finder_rows[:, j]), j])
    for side in (slice(0, 3), slice(3, 6)):
        idx = np.arange(len(BROWS))[side]
        ok = idx[found[idx]]
        for j in idx[~found[idx]]:
            if ok.size:
                level[j] = np.mean(level[ok] + mean_v[j] - mean_v[ok])
    return level


class BrowTracker:
    """The six brow heights of one face, tracked against its own first frames.

        tracker = BrowTracker()
        rows, score = tracker.rows(gray_patch, finder_rows)   # (6,) patch rows, (6,) NCC
    """

    def __init__(self, template_frames: int = TEMPLATE_FRAMES, window: tuple[float, float] = (ABOVE, BELOW)):
        """template_frames: how many frames' median profiles make the template (>= 1).
        window: the profile's rows (above, below) the mean brow point, model units
        (default `ABOVE`, `BELOW`)."""
        above, below = (float(w) for w in window)
        self.template_frames = max(1, int(template_frames))
        self._cols = np.round(profile_columns()).astype(int)
        self._half_w = int(round(HALF_WIDTH * parts.S))
        self._max = int(round(MAX_SHIFT * parts.S))
        v = parts.MEAN_UV[BROWS, 1]
        self._r0 = np.round(v - above * parts.S).astype(int)
        self._n = int(round((above + below) * parts.S))
        self.reset()

    def reset(self) -> None:
        """Forget the template (a new face)."""
        self._profiles: list[np.ndarray] = []
        self._finder_rows: list[np.ndarray] = []
        self._template: np.ndarray | None = None
        self._base = np.full(len(BROWS), np.nan)

    @property
    def ready(self) -> bool:
        """True once the template is fixed."""
        return len(self._profiles) >= self.template_frames

    def _profile(self, gray: np.ndarray, j: int) -> np.ndarray | None:
        r0, r1 = self._r0[j] - self._max, self._r0[j] + self._n + self._max
        c0, c1 = self._cols[j] - self._half_w, self._cols[j] + self._half_w + 1
        if r0 < 0 or c0 < 0 or r1 > gray.shape[0] or c1 > gray.shape[1]:
            return None
        return K._column_profile(gray, r0, r1, c0, c1)

    def rows(self, gray: np.ndarray, finder_rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each brow point's patch row in this frame.

        Parameters
        ----------
        gray : (PATCH_H, PATCH_W) uint8
            The canonical patch (`parts`).
        finder_rows : (6,) float
            `parts.find_brow`'s rows of the six brow points (NaN where not found).

        Returns
        -------
        rows : (6,) float
            Patch rows (pixels, down); the finder's where a profile lies outside the patch.
        score : (6,) float
            Each match's NCC in [-1, 1]; NaN where the finder's row was returned.
        """
        if self.ready and len(self._profiles) > 1:      # the template fixed: one kernel call
            rows = np.asarray(finder_rows, float).copy()
            score = _NAN_ROWS.copy()
            if tracked_brow_rows(gray, self._r0, self._cols, self._half_w, self._max, self._n, self._template,
                                 self._base, rows, score):
                return rows, score
        return self.rows_reference(gray, finder_rows)

    def rows_reference(self, gray: np.ndarray, finder_rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """`rows` in NumPy and the kernels called one by one (its way while the template
        grows, and the oracle of `_track_kernels.tracked_brow_rows`)."""
        profs = [self._profile(gray, j) for j in range(len(BROWS))]
        if any(p is None for p in profs):
            return np.asarray(finder_rows, float).copy(), np.full(len(BROWS), np.nan)
        if not self.ready:                       # the template grows until it is fixed
            self._profiles.append(np.array(profs)[:, self._max:self._max + self._n])   # the rows matched
            self._finder_rows.append(np.asarray(finder_rows, float))
            self._template = np.median(np.array(self._profiles), axis=0)
            self._base = template_levels(np.array(self._finder_rows))
        rows = np.asarray(finder_rows, float).copy()
        score = np.full(len(BROWS), np.nan)
        if len(self._profiles) == 1:             # this frame is the template: nothing has moved
            return rows, score
        for j, p in enumerate(profs):
            if not np.isfinite(self._base[j]):
                continue
            shift, score[j] = profile_shift(p, self._template[j], self._max)
            rows[j] = self._base[j] + shift
        return rows, score
