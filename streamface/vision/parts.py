"""Finding the parts of a face in the canonical patch (thesis §3.4, adapted to video).

The patch is the face warped upright at a fixed scale: `S` pixels per model unit
(outer-eye-corner distance), model point (x, y up) at patch pixel
(U0 + S x, V0 - S y). Each finder returns patch coordinates (K, 2) with NaN where
the part was not found, and a confidence per point in [0, 1].
"""
from __future__ import annotations

import numpy as np

from streamface.points import POINT_INDEX
from streamface.vision import _kernels as K
from streamface.vision.shape import MEAN_SHAPE

S = 80.0
U0, V0 = 1.05 * S, 0.62 * S
PATCH_W, PATCH_H = int(2.1 * S), int(1.84 * S)


def to_patch(xy: np.ndarray) -> np.ndarray:
    """Model units (y up) -> patch pixels."""
    xy = np.asarray(xy, float)
    return np.stack([U0 + S * xy[..., 0], V0 - S * xy[..., 1]], axis=-1)


def to_model(uv: np.ndarray) -> np.ndarray:
    """Patch pixels -> model units (y up)."""
    uv = np.asarray(uv, float)
    return np.stack([(uv[..., 0] - U0) / S, (V0 - uv[..., 1]) / S], axis=-1)


MEAN_UV = to_patch(MEAN_SHAPE)


def _idx(*names):
    return [POINT_INDEX[n] for n in names]


def _window(u0, u1, v0, v1):
    """Integer window clipped to the patch: (row0, row1, col0, col1)."""
    c0, c1 = int(max(np.floor(u0), 0)), int(min(np.ceil(u1), PATCH_W))
    r0, r1 = int(max(np.floor(v0), 0)), int(min(np.ceil(v1), PATCH_H))
    return r0, r1, c0, c1


def find_eye(gray: np.ndarray, side: str):
    """The six EAR points of one eye: corners from the extent of the dark eye region
    (p-tile threshold and labelling), lids from its upper and lower boundary.

    Returns (points (6, 2) in EAR order, confidence (6,), openness) where openness
    is the dark region's largest height over its width (NaN if not found).
    """
    names = [f"eye_{side}_{s}" for s in ("outer", "upper_outer", "upper_inner", "inner",
                                          "lower_inner", "lower_outer")]
    mean = MEAN_UV[_idx(*names)]
    out = np.full((6, 2), np.nan)
    conf = np.zeros(6)
    lo_u, hi_u = min(mean[0, 0], mean[3, 0]), max(mean[0, 0], mean[3, 0])
    r0, r1, c0, c1 = _window(lo_u - 0.12 * S, hi_u + 0.12 * S, mean[:, 1].mean() - 0.12 * S,
                             mean[:, 1].mean() + 0.11 * S)
    sub = np.ascontiguousarray(gray[r0:r1, c0:c1])
    if sub.size < 50:
        return out, conf, np.nan
    thr = K.ptile_threshold(sub, 0.20)
    mask = (sub <= thr).astype(np.uint8) * 255
    labels = np.empty(sub.shape, np.int32)
    n, stats, cent = K.label_components(mask, labels)
    if n == 0:
        return out, conf, np.nan
    centre = mean.mean(axis=0) - (c0, r0)
    d = np.hypot(cent[1:, 0] - centre[0], cent[1:, 1] - centre[1])
    score = stats[1:, 4] * np.exp(-(d / (0.1 * S)) ** 2)
    # components touching the window's top edge are brows or hair
    score[stats[1:, 1] == 0] *= 0.2
    k = int(np.argmax(score)) + 1
    left, top, width, height, area = stats[k]
    if width < 0.15 * S or width > 0.45 * S or area < 0.004 * S * S:
        return out, conf, np.nan
    blob = (labels == k).astype(np.uint8)
    cols = np.flatnonzero(blob.any(axis=0))
    ul, ur = cols[0], cols[-1]

    def corner(col):
        rows = np.flatnonzero(blob[:, col])
        return col + c0 + 0.5 * (1 if col == ul else -1), rows.mean() + r0

    pl, pr = corner(ul), corner(ur)
    outer, inner = (pl, pr) if side == "r" else (pr, pl)
    out[0], out[3] = outer, inner
    # lid columns at the mean shape's fractions between the corners
    frac = (mean[[1, 2, 4, 5], 0] - mean[0, 0]) / (mean[3, 0] - mean[0, 0])
    heights = []
    for slot, f in zip((1, 2, 4, 5), frac):
        u = outer[0] + f * (inner[0] - outer[0])
        col = int(round(u - c0))
        first, last = K.column_extent(blob, col, 0, blob.shape[0])
        if first < 0:
            continue
        out[slot] = (u, (first if slot in (1, 2) else last + 1) + r0)
    for col in range(ul, ur + 1):
        first, last = K.column_extent(blob, col, 0, blob.shape[0])
        if first >= 0:
            heights.append(last + 1 - first)
    conf[:] = np.where(np.isfinite(out).all(1), 0.8, 0.0)
    openness = max(heights) / max(ur - ul + 1, 1) if heights else np.nan
    return out, conf, openness


def find_brow(gray: np.ndarray, side: str):
    """The three brow points on the brow's centre line: the darkest band of each column."""
    names = [f"brow_{side}_{s}" for s in ("inner", "mid", "outer")]
    mean = MEAN_UV[_idx(*names)]
    out = np.full((3, 2), np.nan)
    conf = np.zeros(3)
    for i, (u, v) in enumerate(mean):
        row, contrast = K.column_profile_min(gray, int(round(u)), int(0.035 * S),
                                             int(v - 0.11 * S), int(v + 0.09 * S))
        if row >= 0 and contrast > 4:
            out[i] = (u, row + 0.5)
            conf[i] = min(1.0, contrast / 25.0)
    return out, conf


def find_nostrils(gray: np.ndarray):
    """Both nostril points from the two darkest blobs under the nose."""
    mean = MEAN_UV[_idx("nostril_r", "nostril_l")]
    out = np.full((2, 2), np.nan)
    conf = np.zeros(2)
    r0, r1, c0, c1 = _window(mean[0, 0] - 0.12 * S, mean[1, 0] + 0.12 * S,
                             mean[:, 1].mean() - 0.13 * S, mean[:, 1].mean() + 0.09 * S)
    sub = np.ascontiguousarray(gray[r0:r1, c0:c1])
    if sub.size < 50:
        return out, conf
    thr = K.ptile_threshold(sub, 0.06)
    mask = (sub <= thr).astype(np.uint8) * 255
    labels = np.empty(sub.shape, np.int32)
    n, stats, cent = K.label_components(mask, labels)
    mid = (mean[0, 0] + mean[1, 0]) / 2 - c0
    for slot, sign in ((0, -1), (1, 1)):
        best, best_area = -1, 0
        for k in range(1, n + 1):
            if sign * (cent[k, 0] - mid) > 0.02 * S and stats[k, 4] > best_area:
                best, best_area = k, stats[k, 4]
        if best > 0 and best_area >= 3:
            # the reference point lies at the outer edge of the nostril, on the ala
            out[slot] = (cent[best, 0] + c0 + sign * 0.06 * S, cent[best, 1] + r0 + 0.01 * S)
            conf[slot] = 0.7
    return out, conf


def find_mouth(gray: np.ndarray, red: np.ndarray):
    """Mouth corners and the four midline lip points.

    The line between the lips is the darkest band of each column; the corners are
    where that band fades; the inner lips bound the dark gap at the midline and the
    outer lips are where the lips' redness gives way to skin.
    """
    names = ("mouth_r_corner", "mouth_l_corner", "lip_upper_outer", "lip_lower_outer",
             "lip_upper_inner", "lip_lower_inner")
    mean = MEAN_UV[_idx(*names)]
    out = np.full((6, 2), np.nan)
    conf = np.zeros(6)
    uc = 0.5 * (mean[0, 0] + mean[1, 0])
    v_line = 0.5 * (mean[4, 1] + mean[5, 1])
    v0, v1 = int(v_line - 0.14 * S), int(v_line + 0.16 * S)
    cols = np.arange(int(mean[0, 0] - 0.14 * S), int(mean[1, 0] + 0.14 * S) + 1)
    rows = np.full(len(cols), np.nan)
    contrast = np.zeros(len(cols))
    for i, c in enumerate(cols):
        r, ct = K.column_profile_min(gray, int(c), 1, v0, v1)
        rows[i], contrast[i] = r, ct
    centre = np.abs(cols - uc) < 0.08 * S
    if not centre.any() or contrast[centre].max() < 6:
        return out, conf
    cmax = np.median(contrast[centre])
    strong = contrast > 0.35 * cmax
    ic = int(np.argmin(np.abs(cols - uc)))
    # walk outward from the centre while the band stays dark and continuous
    ends = []
    for step in (-1, 1):
        i = ic
        while 0 <= i + step < len(cols) and strong[i + step] and abs(rows[i + step] - rows[i]) < 0.06 * S:
            i += step
        ends.append(i)
    for slot, i in ((0, ends[0]), (1, ends[1])):
        out[slot] = (cols[i] + 0.5, rows[i] + 0.5)
        conf[slot] = 0.7
    # the dark gap at the midline: rows darker than half-way between its minimum and the lips
    col = int(round(uc))
    prof = gray[max(v0 - 6, 0):v1 + 6, max(col - 2, 0):col + 3].mean(axis=1)
    base = max(v0 - 6, 0)
    rmin = int(np.argmin(prof))
    lipv = np.median(prof)
    level = prof[rmin] + 0.5 * (lipv - prof[rmin])
    top, bot = rmin, rmin
    while top > 0 and prof[top - 1] < level:
        top -= 1
    while bot < len(prof) - 1 and prof[bot + 1] < level:
        bot += 1
    out[4] = (uc, base + top + 0.5 - 0.5 if bot > top else base + rmin + 0.5)
    out[5] = (uc, base + bot + 0.5 + 0.5 if bot > top else base + rmin + 0.5)
    conf[4:6] = 0.7
    # outer lip edges: redness along the midline, up from the upper and down from the lower lip
    rprof = red[:, max(col - 3, 0):col + 4].mean(axis=1)
    skin = np.median(red[int(mean[2, 1] - 0.16 * S):int(mean[2, 1] - 0.08 * S), max(col - 10, 0):col + 11])
    up_top = int(mean[2, 1] - 0.12 * S)
    lip_up = np.median(rprof[int(out[4, 1]) - 6:int(out[4, 1]) - 1]) if out[4, 1] > 7 else np.nan
    if np.isfinite(lip_up) and lip_up - skin > 3:
        half = skin + 0.5 * (lip_up - skin)
        r = int(out[4, 1]) - 2
        while r > up_top and rprof[r] > half:
            r -= 1
        out[2] = (uc, r + 0.5)
        conf[2] = 0.6
    low_end = min(int(mean[3, 1] + 0.12 * S), len(rprof) - 1)
    r_lo = int(out[5, 1]) + 1
    lip_lo = np.median(rprof[r_lo:r_lo + 6]) if r_lo + 6 < len(rprof) else np.nan
    if np.isfinite(lip_lo) and lip_lo - skin > 3:
        half = skin + 0.5 * (lip_lo - skin)
        r = r_lo + 1
        while r < low_end and rprof[r] > half:
            r += 1
        out[3] = (uc, r + 0.5)
        conf[3] = 0.6
    return out, conf
