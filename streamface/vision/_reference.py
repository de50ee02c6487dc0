"""Plain NumPy versions of the column-search kernels in `_kernels.py` (test oracles)."""
from __future__ import annotations

import numpy as np


def _profile(img, col, half_w, row0, row1, smooth_rows=False):
    h, w = img.shape
    c0, c1 = max(col - half_w, 0), min(col + half_w + 1, w)
    r0, r1 = (max(row0, 1), min(row1, h - 1)) if smooth_rows else (max(row0, 0), min(row1, h))
    if c1 <= c0 or r1 <= r0:
        return None, r0
    # sums of the uint8 values are exact, so ties fall the same way as in the kernels
    sums = img[:, c0:c1].astype(float).sum(axis=1)
    if smooth_rows:
        prof = np.array([sums[r - 1:r + 2].sum() for r in range(r0, r1)]) / (3 * (c1 - c0))
    else:
        prof = sums[r0:r1] / (c1 - c0)
    return prof, r0


def column_profile_min(img, col, half_w, row0, row1):
    prof, r0 = _profile(img, col, half_w, row0, row1, smooth_rows=True)
    if prof is None:
        return -1.0, 0.0
    best = int(np.argmin(prof))
    off = 0.0
    if 0 < best < len(prof) - 1:
        a, b, c = prof[best - 1:best + 2]
        if a - 2 * b + c > 1e-9:
            off = 0.5 * (a - c) / (a - 2 * b + c)
    return r0 + best + off, np.sort(prof)[len(prof) // 2] - prof[best]


def _threshold(prof, lo=None):
    lo, med = (prof.min() if lo is None else lo), np.sort(prof)[len(prof) // 2]
    return lo, med, lo + 0.5 * (med - lo)


def dark_run(img, col, top, bottom, max_gap=0):
    prof, r0 = _profile(img, col, 1, top, bottom)
    if prof is None or len(prof) < 5:
        return -1.0, -1.0
    lo, med, t = _threshold(prof)
    if med - lo < 4.0:
        return -1.0, -1.0
    dark = np.flatnonzero(prof < t)
    a = int(dark[0])
    b = a
    for k in dark[1:]:
        if k - b - 1 > max_gap:
            break
        b = int(k)
    start = float(a) if a == 0 or prof[a - 1] == prof[a] else a - 1 + (prof[a - 1] - t) / (prof[a - 1] - prof[a])
    end = float(b + 1)
    if b + 1 < len(prof) and prof[b + 1] != prof[b]:
        end = b + (t - prof[b]) / (prof[b + 1] - prof[b]) + 0.5
    return r0 + start, r0 + end


def dark_band_centre(img, col, half_w, row0, row1):
    prof, r0 = _profile(img, col, half_w, row0, row1)
    if prof is None or len(prof) < 3:
        return -1.0, 0.0
    need = 0.2 * (prof.max() - prof.min())
    bands = [k for k in range(1, len(prof) - 1) if prof[k] <= prof[k - 1] and prof[k] <= prof[k + 1]
             and min(prof[:k].max(), prof[k + 1:].max()) - prof[k] >= need]
    best = min(bands, key=lambda k: (prof[k], k)) if bands else int(np.argmin(prof))
    lo, med, t = _threshold(prof, prof[best])
    a = best
    while a > 0 and prof[a - 1] < t:
        a -= 1
    top = float(a) if a == 0 or prof[a - 1] == prof[a] else a - 1 + (prof[a - 1] - t) / (prof[a - 1] - prof[a]) + 0.5
    b = best
    while b < len(prof) - 1 and prof[b + 1] < t:
        b += 1
    bottom = float(b + 1)
    if b < len(prof) - 1 and prof[b + 1] != prof[b]:
        bottom = b + (t - prof[b]) / (prof[b + 1] - prof[b]) + 0.5
    return r0 + 0.5 * (top + bottom), med - lo


def pick_eye_component(stats, cent, cx, cy, sigma, stack_dy, min_width):
    """NumPy version of `_kernels.pick_eye_component`."""
    n = len(stats) - 1
    if n <= 0:
        return -1
    d = np.hypot(cent[1:, 0] - cx, cent[1:, 1] - cy)
    score = stats[1:, 4] * np.exp(-(d / sigma) ** 2)
    score[stats[1:, 1] == 0] *= 0.2
    k = int(np.argmax(score)) + 1
    for j in range(1, n + 1):
        overlap = min(stats[j, 0] + stats[j, 2], stats[k, 0] + stats[k, 2]) - max(stats[j, 0], stats[k, 0])
        if j != k and cent[j, 1] > cent[k, 1] + stack_dy and overlap > 0.5 * min(stats[j, 2], stats[k, 2]) \
                and stats[j, 4] > 0.35 * stats[k, 4] and stats[j, 2] > min_width:
            k = j
    return k


def opening_bounds(profile, start, level):
    """NumPy oracle of `_kernels.opening_bounds`."""
    profile = np.asarray(profile, float)
    if not 0 <= start < len(profile) or profile[start] >= level:
        return start, start
    lip = np.flatnonzero(profile >= level)
    above, below = lip[lip < start], lip[lip > start]
    return (int(above[-1]) + 1 if above.size else 0), (int(below[0]) if below.size else len(profile))
