"""The inner lips of a still photo along the whole mouth, not only at its middle.

The extractor finds the inner lips at the mouth's midline and its corners; a target
photo's model took the rest of its inner lip rows from the generic face's closed
mouth, bent through those points. On a smile with teeth (the astronaut) the fitted
opening was a narrow diamond (7 px apart at the middle, 1-2 px at a third of the way
out) where the photo's teeth show nearly from corner to corner: the teeth lay on the
lips' skin and stretched with it, and the opening that the mouth's motion revealed
was not the photo's. Here each column of the rows is measured the way the mouth
finder measures the midline (`mouth._inner_lips`: the lips' colour and the dark
inside), in the canonical patch warped from the photo.
"""
from __future__ import annotations

import cv2
import numpy as np

from streamface.points import POINT_INDEX
from streamface.vision import mouth, parts
from streamface.vision.mouth_opening import OPENING_HALF_W
from streamface.vision.photo_patch import canonical_patch, patch_to_image  # noqa: F401 (re-exported)
from streamface.vision.shape import Similarity


def inner_lip_rows(bgr: np.ndarray, sim: Similarity, points: np.ndarray, xs: np.ndarray,
                   lines: np.ndarray) -> np.ndarray:
    """Upper and lower inner lip heights of a photo at given columns.

    Parameters
    ----------
    bgr : ndarray, shape (H, W, 3)
        The photo.
    sim : Similarity
        Model units (eye distance 1, y up) -> photo pixels.
    points : ndarray, shape (26, 2)
        The photo's normalised points (where the mouth's windows lie).
    xs, lines : ndarray, shape (C,)
        Each column's x and the height where its opening is looked for (the lips'
        line there), model units.

    Returns
    -------
    ndarray, shape (C, 2)
        (upper, lower) inner lip y per column, model units (equal where the lips
        meet); NaN where the column lies outside the mouth's window.
    """
    patch = canonical_patch(bgr, sim)
    gray = cv2.cvtColor(patch, cv2.COLOR_BGR2GRAY)
    expect = parts.to_patch(points)
    r0, r1, c0, c1 = mouth.mouth_window(expect, 0.12)
    redness = np.ascontiguousarray(cv2.cvtColor(patch[r0:r1, c0:c1], cv2.COLOR_BGR2LAB)[:, :, 1])
    out = np.full((len(xs), 2), np.nan)
    uv = parts.to_patch(np.c_[xs, lines])
    for j, (u, v) in enumerate(uv):
        col = int(round(u))
        if not (c0 + OPENING_HALF_W <= col < c1 - OPENING_HALF_W):
            continue
        upper, lower = mouth._inner_lips(gray, redness, col, v, r0, c0)
        out[j] = (parts.V0 - upper) / parts.S, (parts.V0 - lower) / parts.S
    return out


def photo_inner_lips(bgr: np.ndarray, sim: Similarity, points: np.ndarray, upper: np.ndarray,
                     lower: np.ndarray) -> np.ndarray:
    """Where a fitted model's inner lip rows lie in its photo: (C, 2) heights
    (upper, lower), model units, for the rows' rest positions `upper`, `lower` (C, 2);
    the end columns (the corners) and the middle one (the named inner lip points) keep
    theirs, and no column opens wider than 1.2 times the middle, nor strays more than
    the middle's opening from the lips' line; the rows then smoothed (`smooth_rows`)."""
    xs = 0.5 * (upper[:, 0] + lower[:, 0])
    found = inner_lip_rows(bgr, sim, points, xs, 0.5 * (upper[:, 1] + lower[:, 1]))
    keep = np.c_[upper[:, 1], lower[:, 1]]
    mid = int(np.argmin(np.abs(xs - points[POINT_INDEX["lip_upper_inner"], 0])))
    fixed = np.zeros(len(xs), bool)
    fixed[[0, len(xs) - 1, mid]] = True
    line = 0.5 * (upper[:, 1] + lower[:, 1])
    gap = max(keep[mid, 0] - keep[mid, 1], 0.0)
    ok = np.isfinite(found).all(axis=1) & ~fixed & (found[:, 0] - found[:, 1] <= 1.2 * gap + 1e-9) \
        & (found[:, 0] - line <= gap + 0.02) & (line - found[:, 1] <= gap + 0.02)
    keep[ok] = found[ok]
    return smooth_rows(xs, keep, mid)


#: How much more the middle column (the extractor's named inner lip points) counts
#: than each other column in `smooth_rows`.
MIDDLE_WEIGHT = 4.0


def smooth_rows(xs: np.ndarray, heights: np.ndarray, mid: int) -> np.ndarray:
    """The inner lip rows as smooth curves from corner to corner.

    Column by column the measured rows jump (a column where the finder saw the lips
    meet beside one where it saw the teeth): drawn, the opening's edge was a jagged
    line, and as the mouth opened the dark inside showed as a jagged band under the
    teeth. Each row is fitted, by least squares over its inner columns (the middle
    one `MIDDLE_WEIGHT` times), as the line between its ends (the corners, kept) plus
    (1 - s^2)(c0 + c1 s + c2 s^2), s from -1 at one corner to 1 at the other: a
    quartic through the corners that can bow, tilt and flatten like a smile's
    opening. The lower row is kept on or below the upper.

    Parameters
    ----------
    xs : ndarray, shape (C,)
        The columns' x, model units, corner to corner (C >= 3).
    heights : ndarray, shape (C, 2)
        (upper, lower) inner lip y per column, model units.
    mid : int
        The middle column.

    Returns
    -------
    ndarray, shape (C, 2)
    """
    s = 2.0 * (xs - xs[0]) / (xs[-1] - xs[0]) - 1.0
    w = np.ones(len(xs))
    w[mid] = MIDDLE_WEIGHT
    basis = (1.0 - s[:, None] ** 2) * s[:, None] ** np.arange(3)
    out = np.array(heights, float)
    inner = slice(1, -1)
    for k in range(2):
        base = out[0, k] + (out[-1, k] - out[0, k]) * 0.5 * (s + 1.0)
        c = np.linalg.lstsq(basis[inner] * w[inner, None], (out[inner, k] - base[inner]) * w[inner], rcond=None)[0]
        out[inner, k] = base[inner] + basis[inner] @ c
    out[:, 1] = np.minimum(out[:, 1], out[:, 0])
    return out
