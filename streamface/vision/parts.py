"""Finding the parts of a face in the canonical patch (thesis §3.4, adapted to video).

The patch is the face warped upright at a fixed scale: `S` pixels per model unit
(outer-eye-corner distance), model point (x, y up) at patch pixel
(U0 + S x, V0 - S y). Each finder searches windows around `expect`, the expected patch positions of
the 26 points (the previous frame's points when tracking, else the mean shape),
and returns patch coordinates (K, 2) with NaN where the part was not found, and a
confidence per point in [0, 1].
"""
from __future__ import annotations

import numpy as np

from streamface.points import POINT_INDEX
from streamface.vision import _kernels as K
from streamface.vision.shape import MEAN_SHAPE

S = 80.0
U0, V0 = 1.05 * S, 0.62 * S
PATCH_W, PATCH_H = int(2.1 * S), int(1.84 * S)
# The finders' constants (fractions and model units). Each was chosen by its effect on
# benchmarks/accuracy_extract.py over the shared clips, whose faces are all we have to
# measure on; a new kind of face (lighting, make-up, resolution) may want them revisited.
EYE_PTILES = (0.20, 0.14, 0.10, 0.07, 0.27)  # p-tile fractions tried for the eye, in order
EYE_MAX_WIDTH = 0.40                      # wider dark blobs have spilled into the lids' skin
#: From a nostril's dark centre to the named nostril point (the alar base), model units:
#: (outward, down). Measured as the median offset on the shared clips' reference tracks.
NOSTRIL_TO_ALA = (0.08, 0.05)
EYE_NOSE_SIDE = 0.06                      # the eye window reaches less far toward the nose
BROW_ABOVE = 0.11                         # how far above its expected row a brow is looked for
EYE_BELOW = 0.20                          # how far below its expected line an eye is looked for


def to_patch(xy: np.ndarray) -> np.ndarray:
    """Model units (y up) -> patch pixels."""
    xy = np.asarray(xy, float)
    return np.stack([U0 + S * xy[..., 0], V0 - S * xy[..., 1]], axis=-1)


MEAN_UV = to_patch(MEAN_SHAPE)

#: From the finders' points to where the points are defined. The finders see the dark
#: blob of iris and lashes, the lips' colour, a nostril's centre; the named points are
#: the lid margins, the lip corners, the alar base. POINT_OFFSETS (26, 2), model units
#: (x toward the subject's left, y up): the median over the shared clips of each clip's
#: median offset from our point to the reference landmark, mirrored pairs averaged.
#: The lower lid is the exception: the blob's lower edge lies above the lid margin by a
#: part of the eye's opening, so it moves down by LOWER_LID_GAIN times the finders'
#: opening (a constant would keep a closed eye open). Printed by
#: `benchmarks/accuracy_extract.py --measure-offsets`; `--cross-validate` scores each
#: clip with values measured on the other subjects only.
POINT_OFFSETS = np.array([
    (+0.0039, +0.0064),  # brow_r_inner
    (+0.0092, +0.0054),  # brow_r_mid
    (+0.0186, +0.0050),  # brow_r_outer
    (-0.0039, +0.0064),  # brow_l_inner
    (-0.0092, +0.0054),  # brow_l_mid
    (-0.0186, +0.0050),  # brow_l_outer
    (+0.0172, -0.0024),  # eye_r_outer
    (+0.0060, +0.0038),  # eye_r_upper_outer
    (+0.0014, +0.0034),  # eye_r_upper_inner
    (-0.0140, -0.0552),  # eye_r_inner
    (+0.0002, +0.0000),  # eye_r_lower_inner
    (+0.0085, +0.0000),  # eye_r_lower_outer
    (-0.0172, -0.0024),  # eye_l_outer
    (-0.0060, +0.0038),  # eye_l_upper_outer
    (-0.0014, +0.0034),  # eye_l_upper_inner
    (+0.0140, -0.0552),  # eye_l_inner
    (-0.0002, +0.0000),  # eye_l_lower_inner
    (-0.0085, +0.0000),  # eye_l_lower_outer
    (-0.0002, -0.0018),  # nostril_r
    (+0.0002, -0.0018),  # nostril_l
    (-0.0267, +0.0211),  # mouth_r_corner
    (+0.0267, +0.0211),  # mouth_l_corner
    (+0.0000, -0.0113),  # lip_upper_outer
    (+0.0000, +0.0226),  # lip_lower_outer
    (+0.0000, +0.0042),  # lip_upper_inner
    (+0.0000, -0.0052),  # lip_lower_inner
])
LOWER_LID_GAIN = 1.400


def _idx(*names):
    return [POINT_INDEX[n] for n in names]


def _window(u0, u1, v0, v1):
    """Integer window clipped to the patch: (row0, row1, col0, col1)."""
    c0, c1 = int(max(np.floor(u0), 0)), int(min(np.ceil(u1), PATCH_W))
    r0, r1 = int(max(np.floor(v0), 0)), int(min(np.ceil(v1), PATCH_H))
    return r0, r1, c0, c1


def _eye_blob(sub, p, cx, cy, labels):
    """The eye's dark component at p-tile fraction p near (cx, cy) window pixels:
    (label, stats) or (-1, None)."""
    thr = K.ptile_threshold(sub, p)
    mask = (sub <= thr).astype(np.uint8) * 255
    n, stats, cent = K.label_components(mask, labels)
    if n == 0:
        return -1, None
    return K.pick_eye_component(stats, cent, cx, cy, 0.12 * S, 0.08 * S, 0.12 * S), stats


def find_eye(gray: np.ndarray, side: str, expect: np.ndarray = MEAN_UV):
    """The six EAR points of one eye: corners from the extent of the dark eye region
    (p-tile threshold and labelling), lids from the lash line and the dark run
    through the iris, less the lash line's thickness.

    Returns (points (6, 2) in EAR order, confidence (6,)).
    """
    names = [f"eye_{side}_{s}" for s in ("outer", "upper_outer", "upper_inner", "inner",
                                          "lower_inner", "lower_outer")]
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
    blob = (labels == k).astype(np.uint8)
    cols = np.flatnonzero(blob.any(axis=0))
    ul, ur = cols[0], cols[-1]

    def corner(col):
        rows = np.flatnonzero(blob[:, col])
        return col + c0 + 0.5 * (1 if col == ul else -1), rows.mean() + r0

    pl, pr = corner(ul), corner(ur)
    # a blob cut by the window's temple-side edge (hair or the socket's shadow joined
    # it) has no outer corner there: place it from the inner one
    span = mean[3] - mean[0]                           # expected outer -> inner corner
    left_span = span if side == "r" else -span         # expected left -> right corner
    if side == "r" and ul == 0 and ur < blob.shape[1] - 1:          # right eye's outer corner
        pl = (pr[0] - left_span[0], pr[1] - left_span[1])
    elif side == "l" and ur == blob.shape[1] - 1 and ul > 0:       # left eye's outer corner
        pr = (pl[0] + left_span[0], pl[1] + left_span[1])
    outer, inner = (pl, pr) if side == "r" else (pr, pl)
    out[0], out[3] = outer, inner
    # the upper lid: where each lid column first turns dark (the lash line)
    frac = (mean[[1, 2, 4, 5], 0] - mean[0, 0]) / (mean[3, 0] - mean[0, 0])
    line = 0.5 * (outer[1] + inner[1])
    top, bottom = int(line - 0.10 * S), int(line + 0.10 * S)
    for slot, f in ((1, frac[0]), (2, frac[1])):
        u = outer[0] + f * (inner[0] - outer[0])
        a, _ = K.dark_run(gray, int(round(u)), top, bottom)
        if a >= 0:
            out[slot] = (u, a)
    # the opening: the dark run from the lash line through the iris at the pupil's column
    # (the darkest of the eye's middle); a closed eye leaves only the lash line
    cols = np.arange(int(outer[0] + 0.25 * (inner[0] - outer[0])), int(outer[0] + 0.75 * (inner[0] - outer[0])) + 1,
                     1 if inner[0] > outer[0] else -1)
    if cols.size == 0 or not np.isfinite(out[[1, 2]]).all():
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
        u = int(round(outer[0] + f * (inner[0] - outer[0])))
        a, b = K.dark_run(gray, u, top, bottom, 0)
        if a >= 0:
            lashes.append(b - a)
    lash = min(lashes) if lashes else 0.0
    # lids on the lash line's middle: a closed eye's lids meet, an open eye's are the
    # dark run's length less one lash line apart
    opening = max(float(np.median(runs)) - lash, 0.0)
    out[[1, 2], 1] += 0.5 * lash
    # lower lid = upper lid + the opening, shaped like the mean eye's lid gaps
    fr = dict(zip((1, 2, 4, 5), frac))
    ref_uv = MEAN_UV[_idx(*names)]
    gaps = {5: ref_uv[5, 1] - ref_uv[1, 1], 4: ref_uv[4, 1] - ref_uv[2, 1]}
    scale = opening / max(0.5 * (gaps[4] + gaps[5]), 1e-6)
    for slot in (4, 5):
        u = outer[0] + fr[slot] * (inner[0] - outer[0])
        out[slot] = (u, np.interp(u, *sorted_xy(out[1], out[2])) + gaps[slot] * scale)
    conf[:] = np.where(np.isfinite(out).all(1), 0.8, 0.0)
    return out, conf


def sorted_xy(p, q):
    """(xs, ys) of two points ordered by x, for np.interp."""
    return ([p[0], q[0]], [p[1], q[1]]) if p[0] <= q[0] else ([q[0], p[0]], [q[1], p[1]])


def find_brow(gray: np.ndarray, side: str, expect: np.ndarray = MEAN_UV):
    """The three brow points on the brow's centre line: midway between the upper and
    lower edge of the darkest band of each point's column."""
    names = [f"brow_{side}_{s}" for s in ("inner", "mid", "outer")]
    mean = expect[_idx(*names)]
    out = np.full((3, 2), np.nan)
    conf = np.zeros(3)
    for i, (u, v) in enumerate(mean):
        row, contrast = K.dark_band_centre(gray, int(round(u)), int(0.035 * S),
                                           int(v - BROW_ABOVE * S), int(v + 0.09 * S))
        if row >= 0 and contrast > 4:
            out[i] = (u, row)
            conf[i] = min(1.0, contrast / 25.0)
    # shape check: a point far from where the other two place it (by the mean brow's
    # shape) has found hair or a lid crease; it takes the predicted place instead
    shape = MEAN_UV[_idx(*names)]
    if np.isfinite(out).all():
        pred = np.empty_like(out)
        for i in range(3):
            j, k = [x for x in range(3) if x != i]
            pred[i] = out[j] + (shape[i] - shape[j]) + 0.5 * ((out[k] - out[j]) - (shape[k] - shape[j]))
        dev = np.abs(out[:, 1] - pred[:, 1])
        worst = int(np.argmax(dev))
        if dev[worst] > 0.07 * S:
            out[worst] = pred[worst]
            conf[worst] = 0.2
    return out, conf


def find_nostrils(gray: np.ndarray, expect: np.ndarray = MEAN_UV):
    """Both nostril points: the darkest blob near each nostril's expected dark centre
    (p-tile threshold and labelling), moved to the alar base (`NOSTRIL_TO_ALA`).

    The window spans the nostrils only, not the nasolabial folds beside the nose."""
    mean = expect[_idx("nostril_r", "nostril_l")]
    out = np.full((2, 2), np.nan)
    conf = np.zeros(2)
    dx, dy = NOSTRIL_TO_ALA[0] * S, NOSTRIL_TO_ALA[1] * S
    centres = mean + [[dx, -dy], [-dx, -dy]]             # expected dark centres
    r0, r1, c0, c1 = _window(centres[0, 0] - 0.09 * S, centres[1, 0] + 0.09 * S,
                             centres[:, 1].mean() - 0.09 * S, centres[:, 1].mean() + 0.07 * S)
    sub = np.ascontiguousarray(gray[r0:r1, c0:c1])
    if sub.size < 50:
        return out, conf
    thr = K.ptile_threshold(sub, 0.06)
    labels = np.empty(sub.shape, np.int32)
    n, stats, cent = K.label_components((sub <= thr).astype(np.uint8) * 255, labels)
    mid = centres[:, 0].mean() - c0
    for slot, sign in ((0, -1), (1, 1)):
        target = centres[slot] - (c0, r0)
        best, best_score = -1, 0.0
        for k in range(1, n + 1):
            if sign * (cent[k, 0] - mid) <= 0.02 * S or stats[k, 4] < 3:
                continue
            d = np.hypot(*(cent[k] - target))
            score = stats[k, 4] * np.exp(-(d / (0.06 * S)) ** 2)
            if score > best_score:
                best, best_score = k, score
        if best > 0:
            out[slot] = (cent[best, 0] + c0 + sign * dx, cent[best, 1] + r0 + dy)
            conf[slot] = 0.7
    return out, conf
