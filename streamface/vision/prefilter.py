"""The large-face prefilter: a face much larger than the canonical patch is first
area-averaged down to the patch's scale, so the patch warped from it does not alias.

    src, m_src = prefiltered(bgr, m)     # the image to warp the patch from, and the map onto it

(`streamface.vision.extract` warps its patch from it; the photo fits and the dense skin
sampler too.)
"""
from __future__ import annotations

import math

import cv2
import numpy as np

from streamface.vision import parts

#: a face this many times larger than the patch (image pixels per patch pixel) is first
#: shrunk by area averaging: sampled straight down, the patch aliases (obama.jpg, 150 px
#: between the eyes: the same frame gave brows 0.15 eye distances apart from one frame
#: to the next as the similarity moved by a pixel)
PREFILTER_ABOVE = 1.25


def area_average(img: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """`img` (H, W[, C]) uint8 shrunk to `size` (width, height) by area averaging.

    OpenCV's INTER_AREA is fast only at whole ratios (about 1.2 ms at 1.6 on a
    300x330 face region, 0.07 ms at 2): a ratio under 2 is taken as a bilinear
    enlargement to twice `size` and a whole halving; whole ratios directly."""
    w, h = size
    rx, ry = img.shape[1] / w, img.shape[0] / h
    if rx >= 2 or ry >= 2 or (rx.is_integer() and ry.is_integer()):
        return cv2.resize(img, (w, h), interpolation=cv2.INTER_AREA)
    twice = cv2.resize(img, (2 * w, 2 * h), interpolation=cv2.INTER_LINEAR)
    return cv2.resize(twice, (w, h), interpolation=cv2.INTER_AREA)


def prefiltered(bgr: np.ndarray, m: np.ndarray, size: tuple[int, int] = (0, 0),
                above: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The image to warp a patch from, and the patch-to-it map: where the 2x3 map `m`
    (patch pixels -> image pixels) shrinks the image by more than `above`, the region
    the patch covers, area-averaged down to the patch's scale, and `m` onto it; else
    `bgr` and `m` themselves. size: the patch's (width, height); default `parts`'."""
    scale = math.sqrt(abs(float(np.linalg.det(m[:, :2]))))     # image pixels per patch pixel
    above = PREFILTER_ABOVE if above is None else above
    if scale <= above:
        return bgr, m
    w, h = size if size[0] else (parts.PATCH_W, parts.PATCH_H)
    corners = np.array([[0, 0], [w, 0], [0, h], [w, h]], float) @ m[:, :2].T + m[:, 2]
    box = _region(corners, bgr.shape[1], bgr.shape[0])
    if box is None:
        return bgr, m
    x0, y0, x1, y1 = box
    sw, sh = max(int(round((x1 - x0) / scale)), 2), max(int(round((y1 - y0) / scale)), 2)
    small = area_average(bgr[y0:y1, x0:x1], (sw, sh))
    # small pixel centres: (x - x0 + 0.5) * k - 0.5; plain floats, NumPy's element-wise
    # arithmetic in the same order
    kx, ky = sw / (x1 - x0), sh / (y1 - y0)
    (a, b, c), (d, e, f) = m.tolist()
    m_small = np.array([[a * kx, b * kx, (c - x0 + 0.5) * kx - 0.5], [d * ky, e * ky, (f - y0 + 0.5) * ky - 0.5]])
    return small, m_small


def _region(corners: np.ndarray, width: int, height: int) -> tuple[int, int, int, int] | None:
    """The integer box (x0, y0, x1, y1) around `corners` (4, 2) image pixels, 2 pixels
    wider each side and clipped to the image (`width`, `height`); None under 4 pixels a
    side. np.floor / np.ceil's box, by math.floor / ceil on plain floats where finite."""
    xs, ys = corners[:, 0].tolist(), corners[:, 1].tolist()
    lo_x, lo_y, hi_x, hi_y = min(xs), min(ys), max(xs), max(ys)
    if (math.isfinite(lo_x) and abs(lo_x) < 1e9 and math.isfinite(lo_y) and abs(lo_y) < 1e9
            and math.isfinite(hi_x) and abs(hi_x) < 1e9 and math.isfinite(hi_y) and abs(hi_y) < 1e9):
        x0, y0 = max(math.floor(lo_x) - 2, 0), max(math.floor(lo_y) - 2, 0)
        x1, y1 = min(math.ceil(hi_x) + 2, width), min(math.ceil(hi_y) + 2, height)
    else:
        x0, y0 = np.maximum(np.floor(corners.min(axis=0)) - 2, 0).astype(int)
        x1, y1 = np.minimum(np.ceil(corners.max(axis=0)) + 2, (width, height)).astype(int)
    return None if x1 - x0 < 4 or y1 - y0 < 4 else (x0, y0, x1, y1)
