"""The thesis's eye finder in the finders' canonical patch (thesis §3.4).

`find_eye`: the corners from the extent of the eye's dark region (p-tile threshold and
labelling), the lids from the lash line and the dark run through the iris
(`lids="blob"` in the Extractor; see `streamface.vision.eyes` for why the default
lids are read in their own windows instead).
"""
from __future__ import annotations

import numpy as np

from streamface.vision import _finder_kernels as FK
from streamface.vision import _kernels as K
from streamface.vision.median import median_of
from streamface.vision.parts import MEAN_UV, S, _idx, _window

# The blob finder's constants (fractions and model units), chosen on
# benchmarks/accuracy_extract.py over the shared clips.
EYE_PTILES = (0.20, 0.14, 0.10, 0.07, 0.27)  # p-tile fractions tried for the eye, in order
EYE_MAX_WIDTH = 0.40                      # wider dark blobs have spilled into the lids' skin
EYE_NOSE_SIDE = 0.06                      # the eye window reaches less far toward the nose
EYE_BELOW = 0.20                          # how far below its expected line an eye is looked for
#: A blob whose end columns lie less than this share of the expected corner distance
#: apart has one corner inside the eye (cap12's right eye, frame 102: 11 of 27 px, its
#: outer corner on the iris; the tracked face then swung for 15 frames): the corner
#: nearer its expected place is kept and the other placed from it (`find_eye(short_eye=False)`
#: keeps both as found, as before).
SHORT_EYE = 0.6
EAR_SLOTS = ("outer", "upper_outer", "upper_inner", "inner", "lower_inner", "lower_outer")


def eye_names(side: str) -> list[str]:
    """The six EAR point names of one eye ('r' or 'l'), in EAR order."""
    return [f"eye_{side}_{s}" for s in EAR_SLOTS]


def _eye_blob(sub, p, cx, cy, labels):
    """The eye's dark component at p-tile fraction p near (cx, cy) window pixels:
    (label, stats) or (-1, None)."""
    n, stats, cent = FK.label_dark(sub, K.ptile_threshold(sub, p), labels)
    if n == 0:
        return -1, None
    return K.pick_eye_component(stats, cent, cx, cy, 0.12 * S, 0.08 * S, 0.12 * S), stats


def find_eye(gray: np.ndarray, side: str, expect: np.ndarray = MEAN_UV, short_eye: bool = True):
    """The six EAR points of one eye: corners from the extent of the dark eye region
    (p-tile threshold and labelling), lids from the lash line and the dark run
    through the iris, less the lash line's thickness.

    short_eye: a blob shorter than SHORT_EYE of the expected corner distance keeps
    only its corner nearer the expected one (False: both as found; the Extractor
    passes False when it acquires a face, whose expected corners are the mean face's).

    Returns (points (6, 2) in EAR order, confidence (6,)).
    """
    names = eye_names(side)
    mean = expect[_idx(*names)]
    out = np.full((6, 2), np.nan)
    conf = np.zeros(6)
    lo_u, hi_u = min(mean[0, 0], mean[3, 0]), max(mean[0, 0], mean[3, 0])
    mu, mv = float(mean[:, 0].sum()) / 6.0, float(mean[:, 1].sum()) / 6.0
    # the window reaches less far toward the nose, whose shadow would join the eye
    left, right = (0.12, EYE_NOSE_SIDE) if side == "r" else (EYE_NOSE_SIDE, 0.12)
    r0, r1, c0, c1 = _window(lo_u - left * S, hi_u + right * S, mv - 0.15 * S, mv + EYE_BELOW * S)
    sub = np.ascontiguousarray(gray[r0:r1, c0:c1])
    if sub.size < 50:
        return out, conf
    labels = np.empty(sub.shape, np.int32)
    for p in EYE_PTILES:
        k, stats = _eye_blob(sub, p, mu - c0, mv - r0, labels)
        if k < 0:
            continue
        left, top, width, height, area = stats[k]
        if width < 0.15 * S:
            continue                  # too little: try a larger fraction
        if width > EYE_MAX_WIDTH * S or area < 0.004 * S * S:
            continue                  # spilled into the skin: try a darker fraction
        break
    else:
        return out, conf
    ul, ur, row_l, row_r = FK.column_ends(labels, k)       # the blob's end columns, their mean rows
    pl, pr = (ul + c0 + 0.5, row_l + r0), (ur + c0 + (0.5 if ur == ul else -0.5), row_r + r0)
    # a blob cut by the window's temple-side edge (hair or the socket's shadow joined
    # it) has no outer corner there: place it from the inner one
    span = mean[3] - mean[0]                           # expected outer -> inner corner
    left_span = span if side == "r" else -span         # expected left -> right corner
    if side == "r" and ul == 0 and ur < sub.shape[1] - 1:          # right eye's outer corner
        pl = (pr[0] - left_span[0], pr[1] - left_span[1])
    elif side == "l" and ur == sub.shape[1] - 1 and ul > 0:       # left eye's outer corner
        pr = (pl[0] + left_span[0], pl[1] + left_span[1])
    elif short_eye and abs(pr[0] - pl[0]) < SHORT_EYE * abs(span[0]):
        pl, pr = _from_nearer_corner(pl, pr, mean, side)
    outer, inner = (pl, pr) if side == "r" else (pr, pl)
    out[0], out[3] = outer, inner
    return blob_lids(gray, out, conf, mean, names)


def _from_nearer_corner(pl, pr, mean: np.ndarray, side: str):
    """(left, right) corners (patch pixels) of a blob too short for an eye: the one nearer
    its expected place (`mean` rows 0 outer, 3 inner) kept, the other placed from it by
    the expected span."""
    exp_l, exp_r = (mean[0], mean[3]) if side == "r" else (mean[3], mean[0])
    span = exp_r - exp_l
    if np.hypot(pl[0] - exp_l[0], pl[1] - exp_l[1]) <= np.hypot(pr[0] - exp_r[0], pr[1] - exp_r[1]):
        return pl, (pl[0] + span[0], pl[1] + span[1])
    return (pr[0] - span[0], pr[1] - span[1]), pr


def blob_lids(gray: np.ndarray, out: np.ndarray, conf: np.ndarray, mean: np.ndarray, names: list[str]):
    """The patch finder's lids between the corners out[0], out[3] (patch pixels): the
    lash line, and the dark run through the iris less the lash line's thickness.
    Fills out (6, 2) and conf (6,) in place and returns them."""
    # plain floats: the same arithmetic as on NumPy scalars, without their overhead
    ox, oy, ix, iy = (float(x) for x in (out[0, 0], out[0, 1], out[3, 0], out[3, 1]))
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
    if cols.size == 0 or not np.isfinite(out[1:3]).all():
        return out, conf
    darkness = gray[max(int(line - 0.05 * S), 0):int(line + 0.05 * S), cols].mean(axis=0)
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
    xs, ys = sorted_xy(out[1], out[2])
    for slot in (4, 5):
        u = ox + frac[slot] * (ix - ox)
        out[slot] = (u, np.interp(u, xs, ys) + gaps[slot] * scale)
    conf[:] = np.where(np.isfinite(out).all(1), 0.8, 0.0)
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
