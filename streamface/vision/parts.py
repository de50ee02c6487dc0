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
#: From a nostril's dark centre to the named nostril point (the alar base), model units:
#: (outward, down). Measured as the median offset on the shared clips' reference tracks.
NOSTRIL_TO_ALA = (0.08, 0.05)
BROW_ABOVE = 0.11                         # how far above its expected row a brow is looked for
LIP_ON_LINE = 0.10                        # how far the colour's corners may lie off the lips' line
GAP_NEAR = 0.08                           # how near the lips' opening its darkest row must lie
LINE_KEEP = 0.3                           # the lips' line is walked while this share of its darkness holds
LINE_END_SHARE = 0.6                      # and its corners are where it is still this share of its darkest
MOUTH_TILT = 0.10                         # how much higher one corner may be than the other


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


def walk_dark_band(gray, col0, col1, centre_col, v0, v1, keep=0.3, max_gap=3, max_step=0.05,
                   end_share=0.0):
    """Ends of a dark band running across columns col0..col1 (rows v0..v1): from its
    darkest column near `centre_col`, walked outward while each column's darkest row
    stays dark (contrast above `keep` times the start's) and continuous (within
    `max_step` * S rows), allowing gaps of up to `max_gap` columns; with `end_share`,
    each end then comes back to the outermost column at that share of its side's
    darkest contrast.
    Returns ((u, v) left end, (u, v) right end) or None."""
    cols = np.arange(int(col0), int(col1) + 1)
    if cols.size < 3:
        return None
    rows = np.empty(len(cols))
    contrast = np.empty(len(cols))
    K.column_band_minima(gray, int(cols[0]), int(cols[-1]) + 1, 1, int(v0), int(v1), rows, contrast)
    central = np.flatnonzero(np.abs(cols - centre_col) < 0.1 * S)
    if central.size == 0:
        return None
    ic = central[np.argmax(contrast[central])]
    if contrast[ic] < 6:
        return None
    strong = contrast > keep * contrast[ic]
    ends = []
    for step in (-1, 1):
        i, last, gap = ic, ic, 0
        while 0 <= i + step < len(cols):
            i += step
            if strong[i] and abs(rows[i] - rows[last]) < max_step * S * (1 + gap):
                last, gap = i, 0
            else:
                gap += 1
                if gap > max_gap:
                    break
        ends.append(last)
    a, b = ends
    if end_share > 0:
        # each end back to the outermost column still at end_share of that side's
        # darkest: the band fades out past its ends (a mouth's line into the cheeks)
        left, right = contrast[a:ic + 1], contrast[ic:b + 1]
        a += int(np.flatnonzero(strong[a:ic + 1] & (left >= end_share * left.max()))[0])
        b = ic + int(np.flatnonzero(strong[ic:b + 1] & (right >= end_share * right.max()))[-1])
    return (cols[a] + 0.5, rows[a] + 0.5), (cols[b] + 0.5, rows[b] + 0.5)


def _dark_line(gray, mean, v0, v1):
    """The line between the lips (see `walk_dark_band`)."""
    return walk_dark_band(gray, mean[0, 0] - 0.18 * S, mean[1, 0] + 0.18 * S,
                          0.5 * (mean[0, 0] + mean[1, 0]), v0, v1, keep=LINE_KEEP, end_share=LINE_END_SHARE)


def mouth_window(expect: np.ndarray = MEAN_UV):
    """(row0, row1, col0, col1) of the mouth's colour window in the patch."""
    mean = expect[_idx("mouth_r_corner", "mouth_l_corner", "lip_upper_outer", "lip_lower_outer")]
    return _window(mean[0, 0] - 0.2 * S, mean[1, 0] + 0.2 * S, mean[2, 1] - 0.12 * S, mean[3, 1] + 0.12 * S)


def _lip_blob(redness, expect):
    """Mask of the lips (the reddest p-tile of the mouth window, labelled) and its offset.

    `redness` is the Lab a* of the mouth window only (see `mouth_window`)."""
    mean = expect[_idx("mouth_r_corner", "mouth_l_corner", "lip_upper_outer", "lip_lower_outer",
                       "lip_upper_inner", "lip_lower_inner")]
    r0, r1, c0, c1 = mouth_window(expect)
    sub = np.ascontiguousarray(255 - redness)
    if sub.size < 100:
        return None, r0, c0
    thr = K.ptile_threshold(sub, 0.17)
    labels = np.empty(sub.shape, np.int32)
    n, stats, cent = K.label_components((sub <= thr).astype(np.uint8) * 255, labels)
    if n == 0:
        return None, r0, c0
    centre = mean.mean(axis=0) - (c0, r0)
    d = np.hypot((cent[1:, 0] - centre[0]) / 2.0, cent[1:, 1] - centre[1])
    k = int(np.argmax(stats[1:, 4] * np.exp(-(d / (0.12 * S)) ** 2))) + 1
    keep = [j for j in range(1, n + 1) if j == k or (
        stats[j, 4] >= 0.15 * stats[k, 4] and abs(cent[j, 0] - cent[k, 0]) < 0.2 * S
        and abs(cent[j, 1] - cent[k, 1]) < 0.2 * S)]
    kept = np.zeros(n + 1, bool)
    kept[keep] = True
    return kept[labels], r0, c0


def find_mouth(gray: np.ndarray, redness: np.ndarray, expect: np.ndarray = MEAN_UV):
    """Mouth corners and the four midline lip points.

    Two cues: the dark line between the lips (the darkest band of each column) and
    the lips' colour (`redness`, the Lab a* channel of `mouth_window`: its reddest
    p-tile, labelled). The corners are the ends of the dark line, or of the lips'
    colour where the line is not found; the outer lip points are the top and bottom
    of the lips' colour at the midline; the inner lip points bound the gap between
    the lips (or sit on the line for a closed mouth).
    """
    names = ("mouth_r_corner", "mouth_l_corner", "lip_upper_outer", "lip_lower_outer",
             "lip_upper_inner", "lip_lower_inner")
    mean = expect[_idx(*names)]
    out = np.full((6, 2), np.nan)
    conf = np.zeros(6)
    lips, r0, c0 = _lip_blob(redness, expect)
    v_line = 0.5 * (mean[4, 1] + mean[5, 1])
    line = _dark_line(gray, mean, int(v_line - 0.12 * S), int(v_line + 0.12 * S))
    def corners_ok(a, b):          # a mouth's width, and its corners level in the upright patch
        return 0.3 * S < b[0] - a[0] < 0.85 * S and abs(b[1] - a[1]) < MOUTH_TILT * S
    blob_ends = None
    if lips is not None and lips.any():
        cols = np.flatnonzero(lips.any(axis=0))
        ends = []
        for col in (cols[0], cols[-1]):
            rows = np.flatnonzero(lips[:, col])
            ends.append((col + c0 + 0.5, rows.mean() + r0 + 0.5))
        if corners_ok(*ends):
            blob_ends = ends
    # the colour gives the corners when it holds both lips: lip colour above and below
    # the line at the midline; otherwise (lips hardly redder than the skin) the line does
    both_lips = False
    if blob_ends is not None:
        uc = int(round(0.5 * (blob_ends[0][0] + blob_ends[1][0]))) - c0
        rows = np.flatnonzero(lips[:, max(uc - 1, 0):uc + 2].any(axis=1)) + r0
        v_gap = line[0][1] * 0.5 + line[1][1] * 0.5 if line is not None else v_line
        both_lips = rows.size > 0 and rows[0] < v_gap - 0.03 * S and rows[-1] > v_gap + 0.03 * S
    if blob_ends is not None and both_lips and line is not None and corners_ok(*line):
        # and the colour's corners must lie near the line between the lips: with weak
        # colour the reddest pixels can be one lip and the chin
        both_lips = abs(0.5 * (blob_ends[0][1] + blob_ends[1][1]) - 0.5 * (line[0][1] + line[1][1])) < LIP_ON_LINE * S
    if blob_ends is not None and (both_lips or line is None or not corners_ok(*line)):
        out[0], out[1] = blob_ends
        conf[0:2] = 0.7
    elif line is not None and corners_ok(*line):
        out[0], out[1] = line
        conf[0:2] = 0.6
    else:
        return out, conf
    uc = 0.5 * (out[0, 0] + out[1, 0])
    vc = 0.5 * (out[0, 1] + out[1, 1])
    col = int(round(uc))
    # the gap between the lips at the midline: darker (or, with teeth, not red) rows
    row, contrast = K.column_profile_min(gray, col, 2, int(vc - 0.1 * S), int(vc + 0.12 * S))
    if row < 0:
        row = vc
    upper_in = lower_in = row + 0.5
    top = bot = None
    if lips is not None:
        mid = lips[:, max(col - c0 - 1, 0):col - c0 + 2].any(axis=1)
        rows = np.flatnonzero(mid)
        if rows.size >= 3:
            top, bot = rows[0] + r0, rows[-1] + 1 + r0
            inside = np.flatnonzero(~mid[rows[0]:rows[-1] + 1])
            # a gap in the colour is the opening only if the darkest row lies in it
            # (else it parts a lip from the chin's or the cheeks' redness)
            near = GAP_NEAR * S
            if inside.size >= 2 and rows[0] + inside[0] + r0 - near <= row <= rows[0] + inside[-1] + 1 + r0 + near:
                upper_in, lower_in = rows[0] + inside[0] + r0, rows[0] + inside[-1] + 1 + r0
    # outer lips: the colour's top and bottom, if they lie on the right side of the gap;
    # else the mean lip thickness
    thick_up = (mean[4, 1] - mean[2, 1])
    thick_lo = (mean[3, 1] - mean[5, 1])
    out[2] = (uc, top if top is not None and top < upper_in - 0.02 * S else upper_in - thick_up)
    out[3] = (uc, bot if bot is not None and bot > lower_in + 0.02 * S else lower_in + thick_lo)
    out[4], out[5] = (uc, upper_in), (uc, lower_in)
    conf[2:6] = 0.6
    return out, conf
