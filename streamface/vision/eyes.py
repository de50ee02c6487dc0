"""The eyes: corners and lids of each eye, and how open it is.

Two finders. `find_eye` (`eye_blob`) works in the finders' canonical patch (thesis §3.4): the
corners from the extent of the eye's dark region (p-tile threshold and labelling),
the lids from the lash line and the dark run through the iris (`lids="blob"` in the
Extractor). That opening is the difference of two dark runs of 3-7 px, and the one
measured near the corners (taken for the lash line's thickness) grows as the corners
fall into shadow over a clip (on franck.mp4 from 3.3 px in the first 800 frames to
4.3-4.9 px later), so the opening it gives drifts toward zero while the eyes are open.

`EyeOpenness` (the default lids) measures each eye in its own window, resampled
upright from the frame at `WINDOW_SCALE` pixels per eye distance, by the kernel
`_eye_kernels.eye_opening`: the lid edges (the strongest brightness steps above and
below the iris) while the eye is open, the height of the dark band through the iris
as it closes (a closing eye's lid edges give way to its creases, the band does not),
each against this subject's own open-eye level. The lids are placed that far apart
about the band's middle.
"""
from __future__ import annotations

import cv2
import numpy as np

from streamface.points import POINT_INDEX
from streamface.vision._eye_kernels import eye_opening
# the blob finder's names stay importable from here
from streamface.vision.eye_blob import EAR_SLOTS, blob_lids, eye_names, find_eye  # noqa: F401
from streamface.vision.eye_hold import EdgeHold, edges_inside_band
from streamface.vision.parts import _idx
from streamface.vision.shape import MEAN_SHAPE, Similarity


# ----------------------------------------------------------------- the eye windows
WINDOW_SCALE = 100.0          # pixels per model unit (outer-eye-corner distance) in an eye window
WINDOW_HALF = (0.22, 0.20)    # half width, half height of a window, model units
EYE_CENTRES = {"r": -0.346, "l": 0.346}   # window centres on the eye line, model x
#: A closed eye's dark band (its lash line and shadow) against the open eye's: the band's
#: height is mapped to openness 0 at BAND_FLOOR times the open level and 1 at the open level.
BAND_FLOOR = 0.5
#: The lid edges give the openness while the band says at least BLEND[1] open, the band
#: below BLEND[0], a mix in between.
BLEND = (0.3, 0.7)
#: Lid margin gap of an open eye per unit of its edge distance (the edges lie outside the
#: margins): 0.72-0.75 on franck.mp4, cap12 and cap13 by the reference's EAR, raised to
#: 0.80 as the reference's gaps exceeded ours by a median 10% over the 14 shared clips.
GAP_PER_EDGE = 0.80
LEVEL_FRAMES = 25             # the first open-eye levels are the median of this many frames
LEVEL_STEP = 0.005            # then each frame moves a level by this share toward the frame's value
MAX_OPENNESS = 1.8
#: The band's height over the dark width caps the openness only once it falls below this
#: share of its open level: the dark width flips between the iris alone and the whole
#: eye (25 and 31 px on the shaded model, 13 and 30 on cap13) while the eye stays open.
SHAPE_MARGIN = 0.9
#: The lids' columns lie between the found corners and the mean eye's (equal shares):
#: a corner found in a shadow drags them less (brbk7n's right outer corner).
LID_X_FROM_CORNERS = 0.5
#: The named lid margins' midline lies below the dark band's middle (the band holds the
#: upper lashes), model units at the (inner, outer) lid columns: the median over the 14
#: shared clips of the reference's midline less ours, mirrored eyes averaged.
LID_MIDLINE_DROP = (0.0134, 0.0205)


#: A frame whose lid edges lie more than EDGE_SPREAD times its band's height apart (an
#: open eye's: 0.9-1.1 on the shared clips; a closed eye's crease taken for its lower
#: lid: 1.4-1.9) does not teach the eye's open levels while the other eye reads under
#: OTHER_OPEN (`EyeOpenness(both_open=True)`).
EDGE_SPREAD = 1.25
OTHER_OPEN = 0.5


#: Where the band's middle is kept in a window (share of its height from the top): the
#: window follows each eye's own height (`EyeOpenness`), since the tracked face's eye
#: line sits 0.05-0.09 eye distances above the eyes on the webcam clips (cap12, cap13).
BAND_ROW = 0.45
#: Grey openings (erosion then dilation) by this box, (rows, columns), and by its
#: transpose clear the window of bright specks that fit neither: the catchlight in the
#: iris split the dark band at its row (cap13's right eye read 0.4 open, wide open,
#: frames 36-48). The larger of the two keeps bright strips of either direction, as the
#: skin between a shut eye's lash line and crease (the tall box alone filled it in:
#: franck's shut right eye at frames 165-166 read 0.8 open).
SPECK_BOX = (5, 3)
_SPECK_KERNELS = (np.ones(SPECK_BOX, np.uint8), np.ones(SPECK_BOX[::-1], np.uint8))
#: Per frame the window's centre moves this share of the way to where the open eye's
#: band middle would sit at BAND_ROW (a time constant of about 10 frames).
CENTRE_RATE = 0.1
#: The window's centre stays within this of the eye line (model units).
MAX_CENTRE_SHIFT = 0.15


def _window_to_model(side: str, dy: float) -> np.ndarray:
    """Eye-window pixels -> model units (x, y up), (3, 3), the window centred dy above the eye line."""
    return np.array([[1 / WINDOW_SCALE, 0, EYE_CENTRES[side] - WINDOW_HALF[0]],
                     [0, -1 / WINDOW_SCALE, WINDOW_HALF[1] + dy], [0, 0, 1]])


def window_matrix(sim: Similarity, side: str, dy: float = 0.0) -> np.ndarray:
    """2x3 affine map from eye-window pixels of eye `side` (centred dy model units above
    the eye line) to image pixels."""
    return (sim.matrix() @ _window_to_model(side, dy))[:2]


def eye_window(bgr: np.ndarray, sim: Similarity, side: str, dy: float = 0.0) -> np.ndarray:
    """The eye window of `side`, centred dy model units above the eye line: (H, W)
    float32 gray levels, the eye upright, temple left for 'r'."""
    size = (int(2 * WINDOW_HALF[0] * WINDOW_SCALE), int(2 * WINDOW_HALF[1] * WINDOW_SCALE))
    patch = cv2.warpAffine(bgr, window_matrix(sim, side, dy), size, flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                           borderMode=cv2.BORDER_REPLICATE)
    return cv2.cvtColor(patch, cv2.COLOR_BGR2GRAY).astype(np.float32)


def without_specks(win: np.ndarray) -> np.ndarray:
    """The window (H, W) float32 with bright specks that fit neither SPECK_BOX nor its
    transpose cleared (the larger of two grey openings); a new array."""
    a, b = (cv2.morphologyEx(win, cv2.MORPH_OPEN, k, borderType=cv2.BORDER_REPLICATE) for k in _SPECK_KERNELS)
    return np.maximum(a, b)


class _OpenLevel:
    """A running open-eye level: the median of the first LEVEL_FRAMES values, then a
    sign step toward each new value (a streaming median), frozen while the eye closes."""

    def __init__(self) -> None:
        self.first: list[float] = []
        self.level: float | None = None

    def update(self, x: float, is_open: bool) -> None:
        if self.level is None:
            self.first.append(x)
            if len(self.first) >= LEVEL_FRAMES:
                self.level = float(np.median(self.first))
        elif is_open:
            self.level *= 1.0 + LEVEL_STEP * (1.0 if x > self.level else -1.0)

    def value(self) -> float:
        return self.level if self.level is not None else float(np.median(self.first))


def openness(rows: np.ndarray, levels: np.ndarray) -> float:
    """How open an eye is (1: this subject's open eye, 0: closed).

    Parameters
    ----------
    rows : (5,) array
        The kernel's measures of one eye window (`_eye_kernels.eye_opening`).
    levels : (3,) array
        This subject's open-eye band height, edge distance and band height over dark
        width (`shape`).

    Returns
    -------
    The lesser of two readings: the lid edges' distance while the band says the eye
    is open, the band's height as it closes (a mix in between); and the dark region's
    height over its width, once under SHAPE_MARGIN of its open level (a downcast or
    closed lid's crescent is long and low).
    """
    band, edges, shape = measures(rows)
    band_open, edges_open, shape_open = levels
    b = (band - BAND_FLOOR * band_open) / max((1.0 - BAND_FLOOR) * band_open, 1e-6)
    w = min(max((b - BLEND[0]) / (BLEND[1] - BLEND[0]), 0.0), 1.0)
    v = w * edges / max(edges_open, 1e-6) + (1.0 - w) * b
    v = min(v, shape / max(SHAPE_MARGIN * shape_open, 1e-6))
    return min(max(v, 0.0), MAX_OPENNESS)


def measures(rows: np.ndarray) -> tuple[float, float, float]:
    """(band height, edge distance, band height / dark width) from the kernel's rows."""
    top, bottom, up, down, width = rows
    return bottom - top, down - up, (bottom - top) / max(width, 1.0)


class EyeOpenness:
    """Both eyes' openness from their eye windows, adapted to the subject: each eye's
    open levels are running medians of its measures while it is open."""

    def __init__(self, follow: bool = True, clear_specks: bool = True, both_open: bool = True) -> None:
        """follow: each window follows its eye's height (False: centred on the eye line,
        as before); clear_specks: the window's catchlights are cleared (`SPECK_BOX`);
        both_open: an eye's open levels learn only from frames in which the other eye
        reads open too (`place_lids`; False: from its own reading alone, as before)."""
        self.clear_specks = clear_specks
        self.levels = {side: [_OpenLevel() for _ in range(3)] for side in "rl"}
        self.widths = {side: _OpenLevel() for side in "rl"}    # each eye's corner distance, model units
        self.centre = {side: 0.0 for side in "rl"}      # each window's centre above the eye line
        self.follow = follow
        self.hold = EdgeHold()          # an eye whose edges lie inside its band (`eye_hold`)
        self.both_open = both_open
        self.pending: dict = {side: None for side in "rl"}   # each eye's last measures and openness
        self._rows = np.zeros(5)

    def learn_levels(self, side: str, other_open: bool) -> None:
        """Update eye `side`'s open levels from its last measured frame (`pending`),
        if it read open (and, with `both_open`, `other_open`: the other eye did too)."""
        if self.pending[side] is None:
            return
        m, v = self.pending[side]
        spread = m[1] > EDGE_SPREAD * m[0]          # the edges lie well outside the band
        is_open = v > BLEND[1] and (other_open or not spread or not self.both_open)
        for x, mi in zip(self.levels[side], m):
            x.update(mi, is_open)

    def measure_eye(self, bgr: np.ndarray, sim: Similarity, side: str,
                    learn: bool = True) -> tuple[float, float, float]:
        """(openness, eye-line height of the band's middle, open lid gap) of one eye;
        heights in model units (y up); NaN where the window could not be measured.
        learn: this frame's measures update the eye's open levels at once (False: they
        wait in `pending` for `learn_levels`)."""
        dy = self.centre[side]
        win = eye_window(bgr, sim, side, dy)
        eye_opening(without_specks(win) if self.clear_specks else win, self._rows)
        m = measures(self._rows)
        self.pending[side] = None
        if not (np.isfinite(self._rows).all() and min(m) > 0):
            return np.nan, np.nan, np.nan
        lv = self.levels[side]
        levels = np.array([x.value() if x.level is not None or x.first else mi for x, mi in zip(lv, m)])
        v = openness(self._rows, levels)
        self.pending[side] = (m, v)
        if learn:
            self.learn_levels(side, True)
        centre = dy + WINDOW_HALF[1] - 0.5 * (self._rows[0] + self._rows[1]) / WINDOW_SCALE
        if self.follow and v > BLEND[1]:
            aim = centre - WINDOW_HALF[1] + 2 * WINDOW_HALF[1] * BAND_ROW
            self.centre[side] = min(max(dy + CENTRE_RATE * (aim - dy), -MAX_CENTRE_SHIFT), MAX_CENTRE_SHIFT)
        return v, centre, self.open_gap(side)

    def open_gap(self, side: str) -> float:
        """Eye `side`'s open lid gap, model units: GAP_PER_EDGE times its open edge level."""
        return GAP_PER_EDGE * self.levels[side][1].value() / WINDOW_SCALE

    def place_lids(self, bgr: np.ndarray, sim: Similarity, model: np.ndarray) -> np.ndarray:
        """The named points (26, 2) model units with both eyes' four lid points placed from
        their measured openness, between the eye's corners; returns a new array."""
        out = model.copy()
        read = {}
        for side in "rl":
            read[side] = (self.measure_eye(bgr, sim, side, learn=False), edges_inside_band(self._rows))
        # a closed eye's crease can read as an open lid (franck's long closure at frames
        # 220-268: the right eye read open, its edge level rising 27% meanwhile): the
        # levels learn only while both eyes read open
        for side, other in (("r", "l"), ("l", "r")):
            self.learn_levels(side, read[other][0][0] > OTHER_OPEN)
        for side in "rl":
            (v, centre, gap), inside = read[side]
            read[side] = ((v, centre, self.open_gap(side) if np.isfinite(v) else gap), inside)
        for side, other in (("r", "l"), ("l", "r")):
            (m, inside), (m_other, other_inside) = read[side], read[other]
            v, centre, gap = self.hold.reading(side, m, inside, m_other[0], other_inside)
            idx = _EYE_IDX[side]
            width = float(np.hypot(*(model[idx[0]] - model[idx[3]])))
            if np.isfinite(width) and width > 0:
                self.widths[side].update(width, v > BLEND[1])
            place_lids(out, side, v * gap, centre)
        return out

    def open_widths(self) -> np.ndarray:
        """Each eye's steady corner distance (2,) [right, left], model units: the running
        median of the found ones while the eye is open; NaN before the first frame."""
        return np.array([w.value() if w.level is not None or w.first else np.nan
                         for w in (self.widths["r"], self.widths["l"])])


_EYE_IDX = {side: _idx(*eye_names(side)) for side in "rl"}      # each eye's six point indices
_MEAN_EYE = {side: MEAN_SHAPE[_EYE_IDX[side]] for side in "rl"}


def lids_over_steady_width(points: np.ndarray, open_widths: np.ndarray, scale: float) -> np.ndarray:
    """`points` (26, 2) image pixels with each eye's lid pairs scaled about their middles
    by that eye's corner distance over its steady one (`open_widths` (2,) model units,
    times `scale` pixels per unit), so the eye aspect ratio reads the lids' gap over
    the eye's steady width: the found corners' frame-to-frame noise (which ran against
    the openness on the webcam clips) stays out of it. A new array."""
    out = np.array(points, float)
    for k, side in enumerate("rl"):
        idx = _EYE_IDX[side]
        width = float(np.hypot(*(out[idx[0]] - out[idx[3]])))
        steady = open_widths[k] * scale
        if not (np.isfinite(width) and np.isfinite(steady) and steady > 0):
            continue
        for up, low in ((idx[1], idx[5]), (idx[2], idx[4])):
            mid, half = 0.5 * (out[up] + out[low]), 0.5 * (out[up] - out[low]) * (width / steady)
            out[up], out[low] = mid + half, mid - half
    return out


def place_lids(model: np.ndarray, side: str, gap: float, centre: float) -> None:
    """Put the four lid points of eye `side` into `model` (26, 2) in place: at the mean
    eye's column fractions between the corners, `gap` apart (model units, scaled per
    column like the mean eye's lids) about the eye line at height `centre`."""
    idx = _EYE_IDX[side]
    mean = _MEAN_EYE[side]
    w = LID_X_FROM_CORNERS
    outer, inner = w * model[idx[0]] + (1 - w) * mean[0], w * model[idx[3]] + (1 - w) * mean[3]
    span = mean[3, 0] - mean[0, 0]
    mean_gap = 0.5 * ((mean[1, 1] - mean[5, 1]) + (mean[2, 1] - mean[4, 1]))
    for up, low, drop in ((1, 5, LID_MIDLINE_DROP[1]), (2, 4, LID_MIDLINE_DROP[0])):
        f = (mean[up, 0] - mean[0, 0]) / span
        x = outer[0] + f * (inner[0] - outer[0])
        half = 0.5 * gap * (mean[up, 1] - mean[low, 1]) / mean_gap
        model[idx[up]] = (x, centre - drop + half)
        model[idx[low]] = (x, centre - drop - half)
