"""Plain NumPy version of `_eye_kernels.eye_opening` (its test oracle)."""
from __future__ import annotations

import numpy as np

from streamface.vision._eye_kernels import BLUR, HALF_COLS, REACH, SEARCH, SMOOTH, SURROUND


def _peak(g, i):
    if 0 < i < len(g) - 1:
        d = g[i - 1] - 2 * g[i] + g[i + 1]
        if d != 0:
            return i + 0.5 * (g[i - 1] - g[i + 1]) / d
    return float(i)


def _crossing(p, i, step, lvl):
    """Sub-row where p crosses lvl between row i and its neighbour i + step."""
    q = p[i + step]
    return i + step * ((lvl - p[i]) / (q - p[i]) if q != p[i] else 0.0)


def eye_opening(win: np.ndarray) -> np.ndarray:
    """(5,) band top, band bottom, upper edge, lower edge, dark width (see the kernel)."""
    win = np.asarray(win, np.float64)
    h, w = win.shape
    r0, r1 = max(int(h * SEARCH[0]), BLUR), min(int(h * SEARCH[1]), h - BLUR)
    c0, c1 = max(int(w * SEARCH[2]), BLUR), min(int(w * SEARCH[3]), w - BLUR)
    k = 2 * BLUR + 1
    boxes = np.lib.stride_tricks.sliding_window_view(win, (k, k)).sum(axis=(2, 3))  # centred at +BLUR
    sub = boxes[r0 - BLUR:r1 - BLUR, c0 - BLUR:c1 - BLUR]
    r, c = np.unravel_index(np.argmin(sub), sub.shape)
    r, c = int(r) + r0, int(c) + c0
    p = win[:, max(c - HALF_COLS, 0):min(c + HALF_COLS + 1, w)].mean(axis=1)
    p = np.convolve(np.pad(p, 2, mode="edge"), SMOOTH[::-1], "valid")
    lo, hi = max(r - REACH, 1), min(r + REACH, h - 2)
    lvl = p[r] + 0.5 * (min(p[lo:r + 1].max(), p[r:hi + 1].max()) - p[r])
    i, j = _run(p < lvl, r, lo, hi)
    g = np.gradient(p)
    a = lo + int(np.argmin(g[lo:r + 1]))
    b = r + int(np.argmax(g[r:hi + 1]))
    top, bottom = _crossing(p, i, -1, lvl), _crossing(p, j, 1, lvl)
    return np.array([top, bottom, _peak(g, a), _peak(g, b), dark_width(win, top, bottom)])


def blur3(win: np.ndarray) -> np.ndarray:
    """3x3 means, the neighbourhood clipped at the window's border."""
    pad = np.pad(win, 1)
    ones = np.pad(np.ones_like(win), 1)
    k = np.lib.stride_tricks.sliding_window_view
    return k(pad, (3, 3)).sum(axis=(2, 3)) / k(ones, (3, 3)).sum(axis=(2, 3))


def dark_width(win: np.ndarray, top: float, bottom: float) -> float:
    h, w = win.shape
    b = blur3(win)
    mid = min(max(int(round(0.5 * (top + bottom))), 0), h - 1)
    row = b[mid]
    c0, c1 = int(w * SEARCH[2]), int(w * SEARCH[3])
    c = c0 + int(np.argmin(row[c0:c1]))
    above = max(row[c], b[max(int(top) - SURROUND, 0):min(int(top) + 1, h), c].max(initial=-np.inf))
    low = min(max(int(bottom), 0), h - 1)
    below = max(row[c], b[low:min(int(bottom) + SURROUND + 1, h), c].max(initial=-np.inf))
    lvl = row[c] + 0.5 * (min(above, below) - row[c])
    i, j = _run(row < lvl, c, 0, w - 1)
    return float(j - i + 1)


def _run(dark: np.ndarray, k: int, lo: int, hi: int) -> tuple[int, int]:
    """First and last index of the run of `dark` through k, within lo..hi."""
    gaps_before = np.flatnonzero(~dark[lo:k])
    gaps_after = np.flatnonzero(~dark[k + 1:hi + 1])
    return (lo + gaps_before[-1] + 1 if gaps_before.size else lo,
            k + gaps_after[0] if gaps_after.size else hi)
