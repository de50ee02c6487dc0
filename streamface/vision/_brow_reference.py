"""Plain NumPy version of `_brow_kernels.profile_shift` (its test oracle)."""
from __future__ import annotations

import numpy as np


def profile_shift(prof, template, max_shift):
    """NumPy oracle of `_brow_kernels.profile_shift`."""
    prof, template = np.asarray(prof, float), np.asarray(template, float)
    n = len(template)
    if n < 3 or len(prof) != n + 2 * max_shift:
        return 0.0, 0.0
    t = np.diff(template)
    t = t - t.mean()
    if np.linalg.norm(t) <= 1e-12:
        return 0.0, 0.0
    scores = []
    for s in range(2 * max_shift + 1):
        d = np.diff(prof[s:s + n])
        d = d - d.mean()
        nd = np.linalg.norm(d)
        scores.append(0.0 if nd <= 1e-12 else float(d @ t / (nd * np.linalg.norm(t))))
    scores = np.array(scores)
    best = int(np.argmax(scores))
    off = 0.0
    if 0 < best < 2 * max_shift:
        a, b, c = scores[best - 1:best + 2]
        if a - 2 * b + c < -1e-12:
            off = 0.5 * (a - c) / (a - 2 * b + c)
    return best - max_shift + off, float(scores[best])


def strip_means(img, c0, c1, a0, a1, b0, b1):
    """NumPy oracle of `_brow_kernels.strip_means`: the column means of the band's
    rows, sliced (the fringe test's expression before the kernel)."""
    band = img[:, max(c0, 0):max(c1, 0)]
    if band.shape[1] == 0:
        return np.nan, np.nan
    col = band.astype(float).mean(axis=1)
    above, below = col[max(a0, 0):max(a1, 0)], col[max(b0, 0):max(b1, 0)]
    return (above.mean() if above.size else np.nan), (below.mean() if below.size else np.nan)
