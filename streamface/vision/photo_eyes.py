"""A photo target's eye corners, their heights looked for again at the photo's own resolution.

The extractor's corners are the ends of the eye's dark blob in the finders' patch
(`eyes.find_eye`: the blob's end column, at the mean row of its pixels there). On a
smiling face the blob's end takes in the lower lid's shadow and the creases past the
canthus: obama.jpg's corners lay 2.5-5.0 px (0.017-0.033 eye distances) below
MediaPipe's, the right inner one on the skin below the canthus (docs/extraction.md,
"The photo target's eye corners"). Here each corner that lies at its lower lid's
height or below (`LOW_CORNER`) keeps its x, and its height is where the lids meet just
inward of it: in each photo column from `CORNER_COLUMNS[0]`
to `CORNER_COLUMNS[1]` eye distances inward, the dark valley (`valleys`: a local
minimum of the smoothed column between its two nearest maxima, at least
`MIN_DEPTH` deep) nearest the lids' midline at that end of the eye (the mean height of
that end's upper and lower lid points), its middle at half its depth; the corner's
height is the median over the columns. Photo path only (`streamface.target`); a
clip's frames keep the extractor's corners.
"""
from __future__ import annotations

import cv2
import numpy as np

from streamface.points import POINT_INDEX

#: The columns measured: from this far to this far inward of the found corner (eye
#: distances); at the corner itself the valley thins out into the skin's creases.
CORNER_COLUMNS = (0.01, 0.03)
#: The rows searched, this far above and below the found corner (eye distances).
CORNER_REACH = 0.06
#: The photo is smoothed by a Gaussian of this sigma (eye distances, at least 0.3 px) first.
CORNER_BLUR = 0.008
#: Only a corner that has slid down to its lower lid is looked for again: one less than
#: this (eye distances) above its end's lower lid point (a canthus lies above the lower
#: lid, which sags from it). On the seven shared photos the 11 corners that pass lay
#: 0.008-0.050 below MediaPipe's; the other 17 lay 0.011-0.146 above their lower lid
#: point, and where those were looked for again the valley was often the upper lashes'
#: line (the astronaut's made-up lids: 0.02-0.03 above MediaPipe's corners, where the
#: extractor's lay within 0.01).
LOW_CORNER = 0.01
#: A valley shallower than this (gray levels, below the lower of its two bounding
#: maxima) is the skin's noise.
MIN_DEPTH = 5.0

#: The corners: name, the direction (image x) toward its eye's middle, its end's lid points.
_CORNERS = (("eye_r_outer", 1.0, "r", "outer"), ("eye_r_inner", -1.0, "r", "inner"),
            ("eye_l_inner", 1.0, "l", "inner"), ("eye_l_outer", -1.0, "l", "outer"))


def valleys(column: np.ndarray, min_depth: float = MIN_DEPTH) -> list[tuple[float, float]]:
    """The dark valleys of `column` (R,) gray levels: for each local minimum (strictly
    darker than the next row, no lighter than the one before) between its nearest
    local maxima (or the column's ends), (middle, depth): the middle (a row index,
    fraction) between the rows where the column crosses half the valley's depth
    above its minimum, linearly interpolated, and the depth (the lower of the two
    bounding levels less the minimum); those at least min_depth deep, top to bottom."""
    c = np.asarray(column, float)
    n, out = len(c), []
    for k in range(1, n - 1):
        if not (c[k] <= c[k - 1] and c[k] < c[k + 1]):
            continue
        a, b = k, k
        while a > 0 and c[a - 1] >= c[a]:
            a -= 1
        while b < n - 1 and c[b + 1] >= c[b]:
            b += 1
        depth = min(c[a], c[b]) - c[k]
        if depth < min_depth or depth <= 0:
            continue
        thr = c[k] + 0.5 * depth
        u = k
        while c[u - 1] < thr:           # stops by `a` at the latest: c[a] >= thr
            u -= 1
        lo = k
        while c[lo + 1] < thr:          # stops by `b`
            lo += 1
        upper = u - (thr - c[u]) / (c[u - 1] - c[u])
        lower = lo + (thr - c[lo]) / (c[lo + 1] - c[lo])
        out.append((0.5 * (upper + lower), depth))
    return out


def photo_eye_corners(bgr: np.ndarray, points: np.ndarray) -> np.ndarray:
    """points (26, 2), photo pixels (MediaPipe's convention: pixel k spans [k, k+1)),
    with each eye corner that lies less than `LOW_CORNER` above its end's lower lid point
    moved (y only) to where the photo's lids meet just inward of it (the module's
    docstring); any other corner, a corner whose columns or rows leave the photo, or with no valley in
    any of its columns, keeps its place. bgr: the photo (H, W, 3) uint8. A copy."""
    out = np.array(points, float, copy=True)
    eye = float(np.hypot(*(out[POINT_INDEX["eye_l_outer"]] - out[POINT_INDEX["eye_r_outer"]])))
    if not np.isfinite(eye) or eye < 10.0:
        return out
    gray = cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY) if bgr.ndim == 3 else bgr
    h, w = gray.shape
    reach, sigma = CORNER_REACH * eye, max(CORNER_BLUR * eye, 0.3)
    pad = int(np.ceil(4 * sigma)) + 2           # cv2 sizes the kernel to 4 sigma a side
    for name, inward, side, end in _CORNERS:
        x, y = out[POINT_INDEX[name]]
        mid = 0.5 * (out[POINT_INDEX[f"eye_{side}_upper_{end}"], 1] + out[POINT_INDEX[f"eye_{side}_lower_{end}"], 1])
        below = out[POINT_INDEX[f"eye_{side}_lower_{end}"], 1]
        if not (np.isfinite(x) and np.isfinite(y) and np.isfinite(mid)) or y < below - LOW_CORNER * eye:
            continue
        c0, c1 = (int(np.floor(x + inward * s * eye)) for s in CORNER_COLUMNS)
        y0, y1 = int(np.floor(y - reach)), int(np.ceil(y + reach)) + 1
        left, right = min(c0, c1), max(c0, c1)
        if left - pad < 0 or right + pad >= w or y0 - pad < 0 or y1 + pad > h:
            continue
        patch = gray[y0 - pad:y1 + pad, left - pad:right + pad + 1].astype(np.float32)
        smooth = cv2.GaussianBlur(patch, (0, 0), sigma)[pad:-pad, pad:-pad]      # rows y0..y1-1, columns left..right
        found = []
        for col in range(smooth.shape[1]):
            vs = valleys(smooth[:, col])
            if vs:
                found.append(min(vs, key=lambda v: abs(y0 + v[0] + 0.5 - mid))[0])
        if found:
            out[POINT_INDEX[name], 1] = y0 + float(np.median(found)) + 0.5      # row index -> pixel centre
    return out
