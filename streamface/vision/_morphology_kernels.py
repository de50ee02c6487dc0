"""Grey openings by small boxes in numba: the eye windows' speck clearing.

An opening (erosion, then dilation, by the same box) takes minima and maxima only,
which are exact, so this gives cv2.morphologyEx(MORPH_OPEN, box,
borderType=BORDER_REPLICATE)'s numbers to the bit (a replicated border pixel equals
the edge pixel already inside the clamped box); the cv2 call is its test oracle
(`max_of_openings_cv2`, tests/test_morphology_kernels.py). Both openings of
`eyes.without_specks` and their maximum in one call instead of four cv2 calls.
"""
from __future__ import annotations

import cv2
import numpy as np
from numba import njit


def max_of_openings_cv2(src: np.ndarray, kh: int, kw: int) -> np.ndarray:
    """`max_of_openings` by cv2.morphologyEx: its test oracle (the eyes' way before it)."""
    a, b = (cv2.morphologyEx(src, cv2.MORPH_OPEN, np.ones(k, np.uint8), borderType=cv2.BORDER_REPLICATE)
            for k in ((kh, kw), (kw, kh)))
    return np.maximum(a, b)


@njit(cache=True)
def _box_extreme(src, ry, rx, take_max, out):
    """out (H, W) = the minimum (or maximum) of `src` (H, W) over the box of half
    sizes ry rows, rx columns about each pixel, clamped to the image; separable, each
    pass a running extreme over shifted rows (contiguous inner loops, vectorised)."""
    h, w = src.shape
    tmp = src.copy()
    for i in range(h):
        for d in range(1, rx + 1):
            if take_max:
                for j in range(w - d):
                    tmp[i, j] = max(tmp[i, j], src[i, j + d])
                for j in range(w - 1, d - 1, -1):
                    tmp[i, j] = max(tmp[i, j], src[i, j - d])
            else:
                for j in range(w - d):
                    tmp[i, j] = min(tmp[i, j], src[i, j + d])
                for j in range(w - 1, d - 1, -1):
                    tmp[i, j] = min(tmp[i, j], src[i, j - d])
    for i in range(h):
        for j in range(w):
            out[i, j] = tmp[i, j]
        for d in range(1, ry + 1):
            for k in (i - d, i + d):
                if 0 <= k < h:
                    if take_max:
                        for j in range(w):
                            out[i, j] = max(out[i, j], tmp[k, j])
                    else:
                        for j in range(w):
                            out[i, j] = min(out[i, j], tmp[k, j])
    return out


@njit(cache=True)
def max_of_openings(src, kh, kw):
    """The larger of the grey openings of `src` (H, W) by a kh x kw box and by its
    transpose (kh, kw odd), borders replicated: a new (H, W) array of src's dtype."""
    h, w = src.shape
    eroded = np.empty((h, w), src.dtype)
    a = np.empty((h, w), src.dtype)
    b = np.empty((h, w), src.dtype)
    _box_extreme(src, kh // 2, kw // 2, False, eroded)
    _box_extreme(eroded, kh // 2, kw // 2, True, a)
    _box_extreme(src, kw // 2, kh // 2, False, eroded)
    _box_extreme(eroded, kw // 2, kh // 2, True, b)
    for i in range(h):
        for j in range(w):
            if b[i, j] > a[i, j]:
                a[i, j] = b[i, j]
    return a
