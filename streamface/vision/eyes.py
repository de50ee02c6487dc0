"""The eyes: corners and lids of each eye, and how open it is.

Two finders. `find_eye` works in the finders' canonical patch (thesis §3.4): the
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

import math

import cv2
import numpy as np

from streamface.points import POINT_INDEX
from streamface.vision import _finder_kernels as FK
from streamface.vision import _kernels as K
from streamface.vision._eye_kernels import eye_opening
from streamface.vision._morphology_kernels import max_of_openings
from streamface.vision._track_kernels import place_eye_lids
from streamface.vision.eye_hair import HAIR_STRANDS, hair_end
from streamface.vision.eye_hold import EdgeHold, edges_inside_band
from streamface.vision.eye_trace import LASH_TRACE, eye_blob_ends
from streamface.vision.eye_levels import OTHER_OPEN, OpenLevel, teaches
from streamface.vision.eye_openness import BAND_FLOOR, BLEND, MAX_OPENNESS, SHAPE_MARGIN, measures, openness  # noqa: F401
from streamface.vision.lid_gate import OFFSET_HOLD, REGISTER_BELOW, REGISTER_EVERY, LidGate
from streamface.vision.lid_register import LidRegister
from streamface.vision.median import median_of
from streamface.vision.numpy_exact import interp2
from streamface.vision.parts import MEAN_UV, S, _idx, _window
from streamface.vision.shape import MEAN_SHAPE, Similarity

# The blob finder's constants (fractions and model units), chosen on
# benchmarks/accuracy_extract.py over the shared clips.
EYE_NOSE_SIDE = 0.06                      # the eye window reaches less far toward the nose
EYE_BELOW = 0.20                          # how far below its expected line an eye is looked for
EYE_ABOVE = 0.15                          # how far above its expected line an eye is looked for
#: With `find_eye(brow_v=)`: the eye window starts this far below the brow found in the same
#: patch (its points' lowest row), but no lower than EYE_MIN_ABOVE above the eye's line: a
#: brow nodded down onto the eye joined its blob (`Extractor(eye_below_brow=)`, docs/extraction.md).
BROW_GAP, EYE_MIN_ABOVE = 0.04, 0.07
EAR_SLOTS = ("outer", "upper_outer", "upper_inner", "inner", "lower_inner", "lower_outer")
_NAN6 = np.full((6, 2), np.nan)            # copied: a fraction of np.full's cost


def eye_names(side: str) -> list[str]:
    """The six EAR point names of one eye ('r' or 'l'), in EAR order."""
    return [f"eye_{side}_{s}" for s in EAR_SLOTS]


def find_eye(gray: np.ndarray, side: str, expect: np.ndarray = MEAN_UV, hair: bool = HAIR_STRANDS,
             trace: bool = LASH_TRACE, brow_v: float | None = None):
    """The six EAR points of one eye: corners from the extent of the dark eye region
    (p-tile threshold and labelling), lids from the lash line and the dark run
    through the iris, less the lash line's thickness. hair: a strand of hair joined to
    the blob at the temple ends it at the lids' loop (`hair_end`); False: at the strand.
    trace: a blob taken after a wider one was refused has its outer end traced on along
    the wider one's thin line (`eye_trace`; False: its own end, the earlier way). brow_v:
    the brow's lowest patch row, the window's top BROW_GAP below it (None: EYE_ABOVE, before).

    Returns (points (6, 2) in EAR order, confidence (6,)).
    """
    names = _EYE_NAMES[side]
    mean = expect[_EYE_IDX[side]]
    out = _NAN6.copy()
    conf = np.zeros(6)
    lo_u, hi_u = min(mean[0, 0], mean[3, 0]), max(mean[0, 0], mean[3, 0])
    mu, mv = float(mean[:, 0].sum()) / 6.0, float(mean[:, 1].sum()) / 6.0
    # the window reaches less far toward the nose, whose shadow would join the eye
    left, right = (0.12, EYE_NOSE_SIDE) if side == "r" else (EYE_NOSE_SIDE, 0.12)
    top = mv - EYE_ABOVE * S
    if brow_v is not None and math.isfinite(brow_v):        # not into the brow
        top = min(max(top, brow_v + BROW_GAP * S), mv - EYE_MIN_ABOVE * S)
    r0, r1, c0, c1 = _window(lo_u - left * S, hi_u + right * S, top, mv + EYE_BELOW * S)
    sub = np.ascontiguousarray(gray[r0:r1, c0:c1])
    if sub.size < 50:
        return out, conf
    found = eye_blob_ends(sub, mu - c0, mv - r0, side, trace)
    if found is None:
        return out, conf
    labels, k, (ul, ur, row_l, row_r) = found
    pl, pr = (ul + c0 + 0.5, row_l + r0), (ur + c0 + (0.5 if ur == ul else -0.5), row_r + r0)
    # a blob cut by the window's temple-side edge (hair or the socket's shadow) has no outer corner there
    span = mean[3] - mean[0]                           # expected outer -> inner corner
    left_span = span if side == "r" else -span         # expected left -> right corner
    inside = ur < sub.shape[1] - 1 if side == "r" else ul > 0          # the nose-side end inside the window
    cut = inside and (ul == 0 if side == "r" else ur == sub.shape[1] - 1)
    end = hair_end(labels, k, ul, ur, side) if hair and inside and not cut else None
    if end is not None:                # a strand of hair joined it: the corner at the lids' loop
        pl, pr = ((end[0] + c0 + 0.5, end[1] + r0), pr) if side == "r" else (pl, (end[0] + c0 + 0.5, end[1] + r0))
    if cut and side == "r":          # right eye's outer corner
        pl = (pr[0] - left_span[0], pr[1] - left_span[1])
    elif cut:                        # left eye's outer corner
        pr = (pl[0] + left_span[0], pl[1] + left_span[1])
    outer, inner = (pl, pr) if side == "r" else (pr, pl)
    out[0], out[3] = outer, inner
    return blob_lids(gray, out, conf, mean, names)


def blob_lids(gray: np.ndarray, out: np.ndarray, conf: np.ndarray, mean: np.ndarray, names: list[str]):
    """The patch finder's lids between the corners out[0], out[3] (patch pixels): the
    lash line, and the dark run through the iris less the lash line's thickness.
    Fills out (6, 2) and conf (6,) in place and returns them."""
    # plain floats: the same arithmetic as on NumPy scalars, without their overhead
    (ox, oy), (ix, iy) = out[0].tolist(), out[3].tolist()
    m0, span = float(mean[0, 0]), float(mean[3, 0] - mean[0, 0])
    # the upper lid: where each lid column first turns dark (the lash line)
    frac = {slot: (float(mean[slot, 0]) - m0) / span for slot in (1, 2, 4, 5)}
    line = 0.5 * (oy + iy)
    top, bottom = int(line - 0.10 * S), int(line + 0.10 * S)
    for slot in (1, 2):
        u = ox + frac[slot] * (ix - ox)
        a, _ = K.dark_run(gray, int(round(u)), top, bottom)
        if a >= 0:
            out[slot] = (u, a)
    # the opening: the dark run from the lash line through the iris at the pupil's column
    # (the darkest of the eye's middle); a closed eye leaves only the lash line
    cols = np.arange(int(ox + 0.25 * (ix - ox)), int(ox + 0.75 * (ix - ox)) + 1, 1 if ix > ox else -1)
    (u1, v1), (u2, v2) = out[1].tolist(), out[2].tolist()
    if cols.size == 0 or not (math.isfinite(u1) and math.isfinite(v1) and math.isfinite(u2) and math.isfinite(v2)):
        return out, conf
    # gray[rows, cols].mean(axis=0): each column's mean over the rows, by one kernel, at cols
    r_lo, r_hi, _ = slice(max(int(line - 0.05 * S), 0), int(line + 0.05 * S)).indices(gray.shape[0])
    darkness = FK.column_means(gray.T, r_lo, r_hi)[cols]
    runs = []
    for pc in cols[np.argsort(darkness)[:3]]:
        a, b = K.dark_run(gray, int(pc), top, bottom, 2)
        if a >= 0:
            runs.append(b - a)
    if not runs:
        return out, conf
    # the lash line's own thickness: the dark run over the sclera, near either corner,
    # where only the lash line is dark; a closed eye's opening is then about 0
    lashes = []
    for f in (0.15, 0.85):
        a, b = K.dark_run(gray, int(round(ox + f * (ix - ox))), top, bottom, 0)
        if a >= 0:
            lashes.append(b - a)
    lash = min(lashes) if lashes else 0.0
    # lids on the lash line's middle: a closed eye's lids meet, an open eye's are the
    # dark run's length less one lash line apart
    opening = max(median_of(runs) - lash, 0.0)
    out[1:3, 1] += 0.5 * lash
    # lower lid = upper lid + the opening, shaped like the mean eye's lid gaps
    gaps = _MEAN_LID_GAPS.get(tuple(names)) or _mean_lid_gaps(names)
    scale = opening / max(0.5 * (gaps[4] + gaps[5]), 1e-6)
    xs, ys = sorted_xy(out[1].tolist(), out[2].tolist())
    for slot in (4, 5):
        u = ox + frac[slot] * (ix - ox)
        out[slot] = (u, interp2(u, xs, ys) + gaps[slot] * scale)
    conf[:] = [0.8 if math.isfinite(x) and math.isfinite(y) else 0.0 for x, y in out.tolist()]
    return out, conf


def sorted_xy(p, q):
    """(xs, ys) of two points ordered by x, for np.interp."""
    return ([p[0], q[0]], [p[1], q[1]]) if p[0] <= q[0] else ([q[0], p[0]], [q[1], p[1]])


def _mean_lid_gaps(names) -> dict:
    """The mean eye's lower-minus-upper lid gaps (patch pixels) at slots 5 and 4 of
    the eye whose six EAR point names are `names`."""
    ref_uv = MEAN_UV[_idx(*names)]
    return {5: ref_uv[5, 1] - ref_uv[1, 1], 4: ref_uv[4, 1] - ref_uv[2, 1]}


#: `_mean_lid_gaps` of both eyes, by their names (computed once, not per frame)
_MEAN_LID_GAPS = {tuple(eye_names(side)): _mean_lid_gaps(eye_names(side)) for side in "rl"}


# ----------------------------------------------------------------- the eye windows
WINDOW_SCALE = 100.0          # pixels per model unit (outer-eye-corner distance) in an eye window
WINDOW_HALF = (0.22, 0.20)    # half width, half height of a window, model units
EYE_CENTRES = {"r": -0.346, "l": 0.346}   # window centres on the eye line, model x
#: Lid margin gap of an open eye per unit of its edge distance (the edges lie outside the
#: margins): 0.72-0.75 on franck.mp4, cap12 and cap13 by the reference's EAR, raised to
#: 0.80 as the reference's gaps exceeded ours by a median 10% over the 14 shared clips.
GAP_PER_EDGE = 0.80
#: The lids' columns lie between the found corners and the mean eye's (equal shares):
#: a corner found in a shadow drags them less (brbk7n's right outer corner).
LID_X_FROM_CORNERS = 0.5
#: The named lid margins' midline lies below the dark band's middle (the band holds the
#: upper lashes), model units at the (inner, outer) lid columns: the median over the 14
#: shared clips of the reference's midline less ours, mirrored eyes averaged.
LID_MIDLINE_DROP = (0.0134, 0.0205)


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
#: Whether an open eye's lid edges come from its window registered to its own template
#: (`lid_register`): on GRID's clips (still heads, a jittering tracked face) its EAR
#: follows the reference's better, on the webcam clips and franck worse (docs/extraction.md).
REGISTER_LIDS = False
#: The registered edges stand only within this share of the open edge level of the window
#: kernel's: a lowered lid's larger shift is under-read by the registration's linear step
#: (franck's glance down at frames 60-67 read open again three frames early, a blink).
AGREE = 0.25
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
    transpose cleared (the larger of two grey openings); a new array. In numba
    (`_morphology_kernels`), the same numbers as cv2's openings (`max_of_openings_cv2`)."""
    return max_of_openings(win, *SPECK_BOX)


class EyeOpenness:
    """Both eyes' openness from their eye windows, adapted to the subject: each eye's
    open levels are running medians of its measures while it is open."""

    def __init__(self, follow: bool = True, clear_specks: bool = True, both_open: bool = True,
                 register: bool | None = None, register_below: float = REGISTER_BELOW,
                 register_every: int = REGISTER_EVERY, offset_hold: int = OFFSET_HOLD) -> None:
        """follow: each window follows its eye's height (False: centred on the eye line,
        as before); clear_specks: the window's catchlights are cleared (`SPECK_BOX`);
        both_open: see `eye_levels.teaches` (False: each eye's own reading alone, as before);
        register: an open eye's lid edges from its window registered to its template
        (`lid_register`; False: the window kernel's edges alone, as before; None: REGISTER_LIDS);
        register_below (image px per outer-corner distance), register_every (frames) and
        offset_hold (frames): when it runs and how long an unsettled frame keeps its offset
        (`lid_gate`; their defaults: always, every frame, none: as before)."""
        self.clear_specks = clear_specks
        self.levels = {side: [OpenLevel() for _ in range(3)] for side in "rl"}
        self.widths = {side: OpenLevel() for side in "rl"}    # each eye's corner distance, model units
        self.centre = {side: 0.0 for side in "rl"}      # each window's centre above the eye line
        self.follow = follow
        self.hold = EdgeHold()          # an eye whose edges lie inside its band (`eye_hold`)
        self.both_open = both_open
        self.pending: dict = {side: None for side in "rl"}   # each eye's last measures and openness
        self._rows = np.zeros(5)
        self.shape_cap_registered = False     # the shape's cap on a registered reading (`openness`)
        on = REGISTER_LIDS if register is None else register
        self.register = LidRegister(without_specks if clear_specks else np.asarray) if on else None
        self.gate = LidGate(register_below, register_every, offset_hold)

    def measure_eye(self, bgr: np.ndarray, sim: Similarity, side: str,
                    learn: bool = True) -> tuple[float, float, float]:
        """(openness, eye-line height of the band's middle, open lid gap) of one eye;
        heights in model units (y up); NaN where the window could not be measured.
        learn: the levels learn from it now (False: it waits in `pending`, `learn_levels`)."""
        dy = self.centre[side]
        win = eye_window(bgr, sim, side, dy)
        eye_opening(without_specks(win) if self.clear_specks else win, self._rows)
        rows = self._rows.tolist()          # plain floats: the same arithmetic, without NumPy's overhead
        m = measures(rows)
        self.pending[side] = None
        if not (all(map(math.isfinite, rows)) and min(m) > 0):
            return np.nan, np.nan, np.nan
        lv = self.levels[side]
        levels = [x.value() if x.level is not None or x.first else mi for x, mi in zip(lv, m)]
        v = openness(rows, levels)
        if self.register is not None:
            band_open = openness(rows, levels, False) > BLEND[1]        # the dark shape's cap aside
            fine = np.nan
            if self.gate.runs(side, sim.scale):
                fine = self.register.edges(bgr, window_matrix(sim, side, dy), side, win, band_open,
                                           dy * WINDOW_SCALE)
            if band_open:
                fine = self.gate.held(side, fine, m[1], AGREE * levels[1])
            else:                       # a shut eye's frame: the offset lapses
                self.gate.shut(side)
                fine = np.nan
            if math.isfinite(fine):
                rows[3] = rows[2] + fine
                self._rows[3] = rows[3]
                m = measures(rows)
                levels = [x.value() if x.level is not None or x.first else mi for x, mi in zip(lv, m)]
                v = openness(rows, levels, self.shape_cap_registered)
        self.pending[side] = (m, v)
        if learn:
            self.learn_levels(side, True)
        centre = dy + WINDOW_HALF[1] - 0.5 * (rows[0] + rows[1]) / WINDOW_SCALE
        if self.follow and v > BLEND[1]:
            aim = centre - WINDOW_HALF[1] + 2 * WINDOW_HALF[1] * BAND_ROW
            self.centre[side] = min(max(dy + CENTRE_RATE * (aim - dy), -MAX_CENTRE_SHIFT), MAX_CENTRE_SHIFT)
        return v, centre, self.open_gap(side)

    def open_gap(self, side: str) -> float:
        """Eye `side`'s open lid gap, model units: GAP_PER_EDGE times its open edge level."""
        return GAP_PER_EDGE * self.levels[side][1].value() / WINDOW_SCALE

    def learn_levels(self, side: str, other_open: bool) -> None:
        """Eye `side`'s open levels from its last measured frame (`pending`), if it
        `eye_levels.teaches` (other_open: the other eye read over OTHER_OPEN)."""
        if self.pending[side] is not None:
            m, v = self.pending[side]
            taught = teaches(m, v, BLEND[1], other_open, self.both_open)
            for x, mi in zip(self.levels[side], m):
                x.update(mi, taught)

    def place_lids(self, bgr: np.ndarray, sim: Similarity, model: np.ndarray) -> np.ndarray:
        """The named points (26, 2) model units with both eyes' four lid points placed from
        their measured openness, between the eye's corners; returns a new array."""
        out = model.copy()
        read = {}
        for side in "rl":
            read[side] = (self.measure_eye(bgr, sim, side, learn=False), edges_inside_band(self._rows))
        for side, other in (("r", "l"), ("l", "r")):      # the levels learn once both are read
            self.learn_levels(side, read[other][0][0] > OTHER_OPEN)
        for side in "rl":
            (v, centre, gap), inside = read[side]
            read[side] = ((v, centre, self.open_gap(side) if math.isfinite(v) else gap), inside)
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
        return np.array([self.widths[side].value() for side in "rl"])


_EYE_NAMES = {side: eye_names(side) for side in "rl"}
_EYE_IDX = {side: np.array(_idx(*_EYE_NAMES[side])) for side in "rl"}      # each eye's six point indices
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
    # in one kernel (its oracle: `_track_reference.place_eye_lids`, the NumPy expressions)
    place_eye_lids(model, _EYE_IDX[side], _MEAN_EYE[side], LID_X_FROM_CORNERS, float(gap), float(centre),
                   LID_MIDLINE_DROP[1], LID_MIDLINE_DROP[0])
