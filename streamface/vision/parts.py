"""Finding the parts of a face in the canonical patch (thesis §3.4, adapted to video).

The patch is the face warped upright at a fixed scale: `S` pixels per model unit
(outer-eye-corner distance), model point (x, y up) at patch pixel
(U0 + S x, V0 - S y). Each finder searches windows around `expect`, the expected patch positions of
the 26 points (the previous frame's points when tracking, else the mean shape),
and returns patch coordinates (K, 2) with NaN where the part was not found, and a
confidence per point in [0, 1].
"""
from __future__ import annotations

import math

import numpy as np

from streamface.points import POINT_INDEX
from streamface.vision import _finder_kernels as FK
from streamface.vision import _kernels as K
from streamface.vision._brow_kernels import strip_means
from streamface.vision.shape import MEAN_SHAPE

S = 80.0
U0, V0 = 1.05 * S, 0.62 * S
PATCH_W, PATCH_H = int(2.1 * S), int(1.84 * S)
# The finders' constants (fractions and model units). Each was chosen by its effect on
# benchmarks/accuracy_extract.py over the shared clips, whose faces are all we have to
# measure on; a new kind of face (lighting, make-up, resolution) may want them revisited.
#: From a nostril's dark centre to the named nostril point (the alar base), model units:
#: (outward, down). Measured as the median offset on the shared clips' reference tracks.
NOSTRIL_TO_ALA = (0.08, 0.05)
#: The share of the nostrils' window taken as dark (p-tile), both nostrils together (a
#: nostril missed there is looked for in its own half at half of it, `find_nostrils`).
NOSTRIL_PTILE = 0.06
#: ... there, only a share this many grey levels darker than the half's median is a
#: nostril (smooth skin's darkest share is shading; franck's faint far nostrils are
#: 12-22 levels below the skin around them).
NOSTRIL_HALF_CONTRAST = 8
BROW_ABOVE = 0.11                         # how far above its expected row a brow is looked for
#: How much darker (grey levels) the strip above a brow point may be than the strip below
#: before the point is taken for the edge of a fringe (`on_a_fringe_edge`), and the
#: strips compared, from this far to this far above and below the point (model units).
FRINGE_CONTRAST, FRINGE_STRIP = 25.0, (0.05, 0.14)
#: The search below a fringe's edge starts this far under it and ends this far above the
#: upper lid (model units); a band whose centre lies within FRINGE_EDGE of the upper end
#: or below the lower end is refused (`below_a_fringe`).
BELOW_FRINGE, ABOVE_LID, FRINGE_EDGE = 0.05, 0.08, 0.02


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
    (+0.0032, +0.0127),  # mouth_r_corner (the dark line's ends first, see mouth.CORNER_CUES)
    (-0.0032, +0.0127),  # mouth_l_corner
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
    if math.isfinite(u0) and math.isfinite(u1) and math.isfinite(v0) and math.isfinite(v1):
        # math.floor / ceil: np.floor's and np.ceil's values for finite bounds, without their overhead
        return max(math.floor(v0), 0), min(math.ceil(v1), PATCH_H), max(math.floor(u0), 0), min(math.ceil(u1), PATCH_W)
    c0, c1 = int(max(np.floor(u0), 0)), int(min(np.ceil(u1), PATCH_W))
    r0, r1 = int(max(np.floor(v0), 0)), int(min(np.ceil(v1), PATCH_H))
    return r0, r1, c0, c1


BROW_IDX = {s: _idx(*[f"brow_{s}_{k}" for k in ("inner", "mid", "outer")]) for s in "rl"}
_NOSTRILS = _idx("nostril_r", "nostril_l")
UPPER_LID_IDX = {s: _idx(f"eye_{s}_upper_outer", f"eye_{s}_upper_inner") for s in "rl"}
#: each brow's mean shape in the patch, as plain floats ((u, v) of inner, mid, outer)
_BROW_SHAPE = {s: [(float(u), float(v)) for u, v in MEAN_UV[BROW_IDX[s]]] for s in "rl"}


def _placed_by(found, shape, i):
    """Point i (u, v) where the brow's other two `found` points place it by the mean
    `shape`: from the first, plus half the second's departure from the shape."""
    j, k = _OTHER_TWO[i]
    fj, fk, si, sj, sk = found[j], found[k], shape[i], shape[j], shape[k]
    return (fj[0] + (si[0] - sj[0]) + 0.5 * ((fk[0] - fj[0]) - (sk[0] - sj[0])),
            fj[1] + (si[1] - sj[1]) + 0.5 * ((fk[1] - fj[1]) - (sk[1] - sj[1])))


_OTHER_TWO = ((1, 2), (0, 2), (0, 1))      # a brow point's other two, in order


def find_brow(gray: np.ndarray, side: str, expect: np.ndarray = MEAN_UV, fringe: bool = True):
    """The three brow points on the brow's centre line: midway between the upper and
    lower edge of the darkest band of each point's column.

    fringe: a band found on the lower edge of something dark above it (a fringe of
    hair: `on_a_fringe_edge`) is looked for again below it, down to above the upper
    lid (`below_a_fringe`); where none is found there the point is placed by its
    brow's other two. False: the darkest band, wherever it is. Shape checks: of
    three points, one far from where the other two place it takes that place; of
    two, far apart by the mean brow's shape, the fainter is dropped.
    Returns (points (3, 2) patch pixels, NaN where not found; confidence (3,))."""
    idx = BROW_IDX[side]
    conf = np.zeros(3)
    lid = float(min(expect[UPPER_LID_IDX[side], 1])) if fringe else np.nan
    found: list = [None, None, None]     # (u, row) floats
    dropped = [False, False, False]      # on a fringe, with no brow below it
    for i in range(3):
        u, v = float(expect[idx[i], 0]), float(expect[idx[i], 1])
        row, contrast = K.dark_band_centre(gray, int(round(u)), int(0.035 * S),
                                           int(v - BROW_ABOVE * S), int(v + 0.09 * S))
        if row >= 0 and fringe and on_a_fringe_edge(gray, u, row):
            row, contrast = below_a_fringe(gray, u, row, lid)
            dropped[i] = row < 0
        if row >= 0 and contrast > 4:
            found[i] = (u, row)
            conf[i] = min(1.0, contrast / 25.0)
    # shape check: a point far from where the other two place it (by the mean brow's
    # shape) has found hair or a lid crease; it takes the predicted place instead
    shape = _BROW_SHAPE[side]
    n_found = 3 - found.count(None)
    if n_found == 3:
        pred = [_placed_by(found, shape, i) for i in range(3)]
        dev = [abs(found[i][1] - pred[i][1]) for i in range(3)]
        worst = max(range(3), key=dev.__getitem__)
        if dev[worst] > 0.07 * S:
            found[worst] = pred[worst]
            conf[worst] = 0.2
    elif n_found == 2 and not any(dropped):
        # two points whose heights differ from the mean brow's by as much: one has found
        # hair or a crease, and the fainter band is dropped (the tracker's template then
        # places it from its brow's other point: on lwbsza the left brow's middle and outer
        # points, found 0.08-0.17 eye distances above it in some of the first frames and
        # missed in the rest, had their template level jump by that much when the share
        # found fell under a half; its brow_l r against the reference -0.84 -> -0.12)
        j, k = [x for x in range(3) if found[x] is not None]
        if abs((found[k][1] - found[j][1]) - (shape[k][1] - shape[j][1])) > 0.07 * S:
            weak = j if conf[j] < conf[k] else k
            found[weak] = None
            conf[weak] = 0.0
    elif n_found == 2:
        i = dropped.index(True)
        found[i] = (float(expect[idx[i], 0]), _placed_by(found, shape, i)[1])
        conf[i] = 0.2
    out = np.array([_NAN2 if f is None else f for f in found], float)
    return out, conf


_NAN2 = (np.nan, np.nan)


def on_a_fringe_edge(gray: np.ndarray, u: float, v: float) -> bool:
    """Whether the patch (H, W) uint8 is darker above patch point (u, v) than below it
    by `FRINGE_CONTRAST` (mean of 5 columns, over the `FRINGE_STRIP` rows each side): a
    brow lies on the forehead's skin, at least about as bright above as over the eye's
    socket below; a band with hair above it is the fringe's edge."""
    c, r = int(round(u)), int(round(v))
    near, far = int(FRINGE_STRIP[0] * S), int(FRINGE_STRIP[1] * S)
    above, below = strip_means(gray, c - 2, c + 3, r - far, max(r - near, 0), r + near, r + far)
    return bool(above < below - FRINGE_CONTRAST)        # False where a strip is empty (NaN)


def below_a_fringe(gray: np.ndarray, u: float, v: float, lid: float,
                   whole_below: bool = True) -> tuple[float, float]:
    """(row, contrast) of the darkest band of column `u` centred between `BELOW_FRINGE`
    under a fringe's edge at row `v` and `ABOVE_LID` over the upper lid's row `lid`
    (patch pixels; NaN: 0.2 eye distances below the edge), its profile read
    `FRINGE_EDGE` further down so that a band at the lower end is seen whole; (-1, 0)
    if there is none, or it lies within `FRINGE_EDGE` of the upper end (the fringe
    again) or below the lower one (the lid's crease). whole_below False (a photo's
    fit, `photo_brows`): the profile read to the lower end only, and a band within
    `FRINGE_EDGE` of it refused too."""
    r0 = int(v + BELOW_FRINGE * S)
    r1 = int(lid - ABOVE_LID * S) if np.isfinite(lid) else int(v + 0.2 * S)
    if r1 - r0 < 3:
        return -1.0, 0.0
    end, highest = (int(r1 + FRINGE_EDGE * S) + 1, r1) if whole_below else (r1, r1 - FRINGE_EDGE * S)
    row, contrast = K.dark_band_centre(gray, int(round(u)), int(0.035 * S), r0, end)
    if row >= 0 and r0 + FRINGE_EDGE * S <= row <= highest:
        return row, contrast
    return -1.0, 0.0


def find_nostrils(gray: np.ndarray, expect: np.ndarray = MEAN_UV, own_half: bool = True):
    """Both nostril points: the darkest blob near each nostril's expected dark centre
    (p-tile threshold and labelling), moved to the alar base (`NOSTRIL_TO_ALA`).

    The window spans the nostrils only, not the nasolabial folds beside the nose.
    own_half: a nostril not found in the window's darkest `NOSTRIL_PTILE` is looked for
    in its own half of the window at half that share (a turned head's far nostril is
    fainter than the near one, whose dark pixels fill the whole window's darkest
    share: on franck it was missed on 34% of the frames, the ones turned furthest);
    such a nostril has confidence 0, so the tracking's similarity (`Extractor`) is
    fitted as without it. False: the one threshold only."""
    mean = expect[_NOSTRILS]
    out = np.full((2, 2), np.nan)
    conf = np.zeros(2)
    dx, dy = NOSTRIL_TO_ALA[0] * S, NOSTRIL_TO_ALA[1] * S
    centres = mean + [[dx, -dy], [-dx, -dy]]             # expected dark centres
    r0, r1, c0, c1 = _window(centres[0, 0] - 0.09 * S, centres[1, 0] + 0.09 * S,
                             centres[:, 1].mean() - 0.09 * S, centres[:, 1].mean() + 0.07 * S)
    if (r1 - r0) * (c1 - c0) < 50:
        return out, conf
    mid = centres[:, 0].mean()
    split = int(round(mid))
    blobs = _dark_blobs(gray[r0:r1, c0:c1], NOSTRIL_PTILE)
    for slot, sign in ((0, -1), (1, 1)):
        found = _best_blob(blobs, centres[slot] - (c0, r0), mid - c0, sign)
        trust = 0.7
        if found is not None:
            found = found + (c0, r0)
        elif own_half and c0 < split < c1:
            h0, h1 = (c0, split) if sign < 0 else (split, c1)
            half = _dark_blobs(gray[r0:r1, h0:h1], NOSTRIL_PTILE / 2, NOSTRIL_HALF_CONTRAST)
            found = _best_blob(half, centres[slot] - (h0, r0), mid - h0, sign)
            found = None if found is None else found + (h0, r0)
            trust = 0.0           # a point, but not one to steer the tracking by
        if found is not None:
            out[slot] = (found[0] + sign * dx, found[1] + dy)
            conf[slot] = trust
    return out, conf


def _dark_blobs(window: np.ndarray, fraction: float, contrast: float = 0.0):
    """The labelled dark blobs (n, stats, centres) of a window: its darkest `fraction`;
    None when the window is too small or that share is not at least `contrast` grey
    levels below the window's median."""
    sub = np.ascontiguousarray(window)
    if sub.size < 25:
        return None
    thr = K.ptile_threshold(sub, fraction)
    if contrast > 0 and thr > K.ptile_threshold(sub, 0.5) - contrast:
        return None
    labels = np.empty(sub.shape, np.int32)
    return FK.label_dark(sub, thr, labels)


def _best_blob(blobs, target: np.ndarray, mid: float, sign: int):
    """The centre (2,) of the blob nearest `target` (window pixels) and largest, on the
    `sign` side of column `mid`; or None."""
    if blobs is None:
        return None
    n, stats, cent = blobs
    best, best_score = -1, 0.0
    for k in range(1, n + 1):
        if sign * (cent[k, 0] - mid) <= 0.02 * S or stats[k, 4] < 3:
            continue
        d = np.hypot(*(cent[k] - target))
        score = stats[k, 4] * np.exp(-(d / (0.06 * S)) ** 2)
        if score > best_score:
            best, best_score = k, score
    return cent[best] if best > 0 else None
