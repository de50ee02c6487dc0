"""Numba kernel of the eye-openness measure (its NumPy oracle: `_eye_reference.py`).

`eye_opening` reads one eye window (the eye resampled upright at a fixed scale, see
`streamface.vision.eyes`) and returns four rows: the top and bottom of the dark band
through the iris (half-way crossings of its darkness) and the upper and lower lid
edges (the strongest brightness steps above and below the iris); and the width of
the dark region along the band's middle row (an open eye's iris is about as wide as
the band is tall; a closed or downcast lid's lashes make a long, low crescent).
"""
from __future__ import annotations

import numpy as np
from numba import njit

BLUR = 2                     # the iris is the darkest (2 BLUR + 1)^2 mean of the search region
HALF_COLS = 3                # the vertical profile averages the iris column +- HALF_COLS
REACH = 12                   # rows searched above and below the iris for the band and the edges
SMOOTH = (0.06, 0.24, 0.4, 0.24, 0.06)   # row smoothing of the profile
SEARCH = (0.3, 0.75, 0.2, 0.8)           # iris search region: row and column fractions of the window
SURROUND = 6                 # rows above and below the band where the skin's level is taken


@njit(cache=True)
def _darkest(win, r0, r1, c0, c1):
    """(row, col) of the darkest box mean centred in rows r0..r1-1, cols c0..c1-1."""
    best, br, bc = np.inf, r0, c0
    for r in range(r0, r1):
        for c in range(c0, c1):
            s = 0.0
            for i in range(r - BLUR, r + BLUR + 1):
                for j in range(c - BLUR, c + BLUR + 1):
                    s += win[i, j]
            if s < best:
                best, br, bc = s, r, c
    return br, bc


@njit(cache=True)
def _peak(g, i):
    """Sub-row position of the extremum of g at i (parabola through i-1, i, i+1)."""
    if 0 < i < g.shape[0] - 1:
        d = g[i - 1] - 2.0 * g[i] + g[i + 1]
        if d != 0.0:
            return i + 0.5 * (g[i - 1] - g[i + 1]) / d
    return float(i)


@njit(cache=True)
def _profile(win, c):
    """The window's rows averaged over columns c +- HALF_COLS, smoothed along the rows."""
    h, w = win.shape
    lo, hi = max(c - HALF_COLS, 0), min(c + HALF_COLS + 1, w)
    p = np.zeros(h)
    for v in range(h):
        s = 0.0
        for j in range(lo, hi):
            s += win[v, j]
        p[v] = s / (hi - lo)
    ps = np.zeros(h)
    for v in range(h):
        s = 0.0
        for k in range(5):
            s += SMOOTH[k] * p[min(max(v + k - 2, 0), h - 1)]
        ps[v] = s
    return ps


@njit(cache=True)
def eye_opening(win, out):
    """Measure one eye window.

    Parameters
    ----------
    win : (H, W) float32 array
        The eye window, gray levels; H and W at least 2 (BLUR + REACH) + 1.
    out : (5,) float64 array
        Receives, in window pixels: the band's top and bottom rows, the upper and lower
        edges' rows, and the dark width (columns) along the band's middle row.
    """
    h, w = win.shape
    r, c = _darkest(win, max(int(h * SEARCH[0]), BLUR), min(int(h * SEARCH[1]), h - BLUR),
                    max(int(w * SEARCH[2]), BLUR), min(int(w * SEARCH[3]), w - BLUR))
    p = _profile(win, c)
    lo, hi = max(r - REACH, 1), min(r + REACH, h - 2)
    top, bot = p[lo], p[r]
    for v in range(lo, r + 1):
        top = max(top, p[v])
    for v in range(r, hi + 1):
        bot = max(bot, p[v])
    lvl = p[r] + 0.5 * (min(top, bot) - p[r])
    i = r
    while i > lo and p[i - 1] < lvl:
        i -= 1
    j = r
    while j < hi and p[j + 1] < lvl:
        j += 1
    out[0] = i - ((lvl - p[i]) / (p[i - 1] - p[i]) if p[i - 1] != p[i] else 0.0)
    out[1] = j + ((lvl - p[j]) / (p[j + 1] - p[j]) if p[j + 1] != p[j] else 0.0)
    g = np.zeros(h)
    g[0], g[h - 1] = p[1] - p[0], p[h - 1] - p[h - 2]
    for v in range(1, h - 1):
        g[v] = 0.5 * (p[v + 1] - p[v - 1])
    a, b = lo, r
    for v in range(lo, r + 1):
        if g[v] < g[a]:
            a = v
    for v in range(r, hi + 1):
        if g[v] > g[b]:
            b = v
    out[2], out[3] = _peak(g, a), _peak(g, b)
    out[4] = _dark_width(win, out[0], out[1])


@njit(cache=True)
def _blur3(win, r, c):
    """Mean of the 3x3 neighbourhood of (r, c), clipped to the window."""
    h, w = win.shape
    s, n = 0.0, 0
    for i in range(max(r - 1, 0), min(r + 2, h)):
        for j in range(max(c - 1, 0), min(c + 2, w)):
            s += win[i, j]
            n += 1
    return s / n


@njit(cache=True)
def _dark_width(win, top, bottom):
    """Columns of the dark run through the darkest point of the band's middle row, at
    half-way between that point and the skin above and below it (3x3 means)."""
    h, w = win.shape
    mid = min(max(int(round(0.5 * (top + bottom))), 0), h - 1)
    row = np.zeros(w)
    for j in range(w):
        row[j] = _blur3(win, mid, j)
    c = int(w * SEARCH[2])
    for j in range(int(w * SEARCH[2]), int(w * SEARCH[3])):
        if row[j] < row[c]:
            c = j
    above, below = row[c], row[c]
    for i in range(max(int(top) - SURROUND, 0), min(int(top) + 1, h)):
        above = max(above, _blur3(win, i, c))
    for i in range(min(max(int(bottom), 0), h - 1), min(int(bottom) + SURROUND + 1, h)):
        below = max(below, _blur3(win, i, c))
    lvl = row[c] + 0.5 * (min(above, below) - row[c])
    i = c
    while i > 0 and row[i - 1] < lvl:
        i -= 1
    j = c
    while j < w - 1 and row[j + 1] < lvl:
        j += 1
    return float(j - i + 1)
