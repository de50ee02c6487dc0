"""Numba kernel of the brow tracker (its NumPy oracle: `_brow_reference.py`).

`profile_shift` finds how far a brow's vertical brightness profile has moved against
its template: the row shift, within +-max_shift rows, that best matches the two
profiles' row-to-row differences (normalised cross-correlation, so a change of
brightness or contrast does not count), refined to a fraction of a row.
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _ncc(prof, start, tmpl_d, tmpl_norm):
    """NCC of the differences of prof[start:start + len(tmpl_d) + 1] with tmpl_d
    (zero-mean differences of the template, their norm tmpl_norm)."""
    n = tmpl_d.shape[0]
    mean = (prof[start + n] - prof[start]) / n
    dot, ss = 0.0, 0.0
    for k in range(n):
        d = prof[start + k + 1] - prof[start + k] - mean
        dot += d * tmpl_d[k]
        ss += d * d
    if ss <= 1e-12 or tmpl_norm <= 1e-12:
        return 0.0
    return dot / (np.sqrt(ss) * tmpl_norm)


@njit(cache=True)
def profile_shift(prof, template, max_shift):
    """Shift (rows, + = down) of `template` (n,) that best matches `prof`
    (n + 2 max_shift,), whose row max_shift is the template's row 0.

    Returns (shift, score): the best shift, refined by a parabola through its
    neighbours' scores, and its NCC in [-1, 1]; (0, 0) if the template is flat."""
    n = template.shape[0]
    if n < 3 or prof.shape[0] != n + 2 * max_shift:
        return 0.0, 0.0
    tmpl_d = np.empty(n - 1)
    for k in range(n - 1):
        tmpl_d[k] = template[k + 1] - template[k]
    tmpl_d -= tmpl_d.mean()
    norm = np.sqrt(np.sum(tmpl_d * tmpl_d))
    if norm <= 1e-12:
        return 0.0, 0.0
    scores = np.empty(2 * max_shift + 1)
    best = 0
    for s in range(2 * max_shift + 1):
        scores[s] = _ncc(prof, s, tmpl_d, norm)
        if scores[s] > scores[best]:
            best = s
    off = 0.0
    if 0 < best < 2 * max_shift:
        a, b, c = scores[best - 1], scores[best], scores[best + 1]
        den = a - 2.0 * b + c
        if den < -1e-12:
            off = 0.5 * (a - c) / den
    return best - max_shift + off, scores[best]


@njit(cache=True)
def strip_means(img, c0, c1, a0, a1, b0, b1):
    """Mean grey level of `img` (H, W) uint8 over columns c0..c1-1 in rows a0..a1-1 and
    in rows b0..b1-1 (each range clipped to the image): (above, below), NaN for an
    empty range. The fringe test's two strips (`parts.on_a_fringe_edge`)."""
    h, w = img.shape
    c0, c1 = max(c0, 0), min(c1, w)
    out = np.full(2, np.nan)
    if c1 <= c0:
        return out[0], out[1]
    for k, (r0, r1) in enumerate(((a0, a1), (b0, b1))):
        r0, r1 = max(r0, 0), min(r1, h)
        if r1 <= r0:
            continue
        s = 0.0
        for r in range(r0, r1):
            for c in range(c0, c1):
                s += img[r, c]
        out[k] = s / ((r1 - r0) * (c1 - c0))
    return out[0], out[1]
