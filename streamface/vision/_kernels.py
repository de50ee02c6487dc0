"""Numba image-processing kernels of the feature-point extractor (thesis §3.4).

Each kernel works on small uint8 / int32 / float32 arrays and has an OpenCV or
NumPy equivalent used as its test oracle (see tests/test_vision_kernels.py):

* `ptile_threshold`  p-tile threshold from the histogram   (np.quantile)
* `label_components` 8-connected labelling with statistics (cv2.connectedComponentsWithStats)
* `column_profile_min`, `column_band_minima`, `dark_run`, `dark_band_centre`:
  searches along image columns for dark bands (brows, lids, the lips' line), with
  their NumPy oracles in `_reference.py`
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def histogram(img):
    """256-bin histogram of a uint8 image (any shape, C-contiguous 2-D)."""
    h = np.zeros(256, np.int64)
    for i in range(img.shape[0]):
        for j in range(img.shape[1]):
            h[img[i, j]] += 1
    return h


@njit(cache=True)
def ptile_threshold(img, p):
    """The smallest level t with at least a fraction p of the pixels <= t (p-tile method)."""
    h = histogram(img)
    total = img.shape[0] * img.shape[1]
    need = p * total
    acc = 0
    for t in range(256):
        acc += h[t]
        if acc >= need:
            return t
    return 255


@njit(cache=True)
def _find(parent, x):
    while parent[x] != x:
        parent[x] = parent[parent[x]]
        x = parent[x]
    return x


@njit(cache=True)
def label_components(binary, labels):
    """8-connected components of the nonzero pixels of `binary` (H, W) uint8.

    Fills labels (H, W) int32 with 0 for background and 1..n in raster order of
    each component's first pixel; returns (n, stats, centroids): stats (n + 1, 5)
    int64 as [left, top, width, height, area] (row 0 = background, like OpenCV),
    centroids (n + 1, 2) float64 as (x, y).
    """
    h, w = binary.shape
    parent = np.arange(h * w + 1, dtype=np.int64)
    nxt = 1
    for i in range(h):
        for j in range(w):
            if binary[i, j] == 0:
                labels[i, j] = 0
                continue
            best = 0
            for di, dj in ((-1, -1), (-1, 0), (-1, 1), (0, -1)):
                ii, jj = i + di, j + dj
                if ii < 0 or jj < 0 or jj >= w:
                    continue
                lab = labels[ii, jj]
                if lab == 0:
                    continue
                if best == 0:
                    best = lab
                else:
                    a, b = _find(parent, best), _find(parent, lab)
                    if a != b:
                        if a < b:
                            parent[b] = a
                        else:
                            parent[a] = b
            if best == 0:
                best = nxt
                nxt += 1
            labels[i, j] = best
    # resolve to consecutive labels in raster order of first appearance
    remap = np.zeros(nxt, np.int64)
    n = 0
    for i in range(h):
        for j in range(w):
            lab = labels[i, j]
            if lab == 0:
                continue
            r = _find(parent, lab)
            if remap[r] == 0:
                n += 1
                remap[r] = n
            labels[i, j] = remap[r]
    stats = np.zeros((n + 1, 5), np.int64)
    cent = np.zeros((n + 1, 2), np.float64)
    for k in range(n + 1):
        stats[k, 0] = w
        stats[k, 1] = h
        stats[k, 2] = -1
        stats[k, 3] = -1
    for i in range(h):
        for j in range(w):
            k = labels[i, j]
            if j < stats[k, 0]:
                stats[k, 0] = j
            if i < stats[k, 1]:
                stats[k, 1] = i
            if j > stats[k, 2]:
                stats[k, 2] = j
            if i > stats[k, 3]:
                stats[k, 3] = i
            stats[k, 4] += 1
            cent[k, 0] += j
            cent[k, 1] += i
    for k in range(n + 1):
        if stats[k, 4] > 0:
            stats[k, 2] = stats[k, 2] - stats[k, 0] + 1
            stats[k, 3] = stats[k, 3] - stats[k, 1] + 1
            cent[k, 0] /= stats[k, 4]
            cent[k, 1] /= stats[k, 4]
        else:
            stats[k, 0] = stats[k, 1] = stats[k, 2] = stats[k, 3] = 0
    return n, stats, cent


@njit(cache=True)
def _column_profile(img, r0, r1, c0, c1):
    """Mean of columns c0..c1-1 for each row r0..r1-1, (r1 - r0,) float64."""
    prof = np.empty(r1 - r0)
    for k in range(r1 - r0):
        s = 0.0
        for c in range(c0, c1):
            s += img[r0 + k, c]
        prof[k] = s / (c1 - c0)
    return prof


@njit(cache=True)
def column_profile_min(img, col, half_w, row0, row1):
    """Row of the darkest horizontal band at column `col`: the mean of columns
    col-half_w..col+half_w is smoothed over 3 rows and minimised over rows
    row0..row1-1. Returns (row, darkness contrast = median - min of the profile)."""
    h, w = img.shape
    c0, c1 = max(col - half_w, 0), min(col + half_w + 1, w)
    r0, r1 = max(row0, 1), min(row1, h - 1)
    if c1 <= c0 or r1 <= r0:
        return -1.0, 0.0
    n = r1 - r0
    prof = np.empty(n)
    for k in range(n):
        s = 0.0
        for r in range(r0 + k - 1, r0 + k + 2):
            for c in range(c0, c1):
                s += img[r, c]
        prof[k] = s / (3 * (c1 - c0))
    return _profile_minimum(prof, np.empty(n), r0)


@njit(cache=True)
def dark_run(gray, col, top, bottom, max_gap=0):
    """The first dark run from above in one column (3-column mean), rows top..bottom-1:
    rows darker than half-way between the column's darkest value and its median;
    brighter gaps of up to `max_gap` rows inside it do not end it.
    Returns (first row, row after the run) as floats with sub-pixel ends, or (-1, -1)."""
    h, w = gray.shape
    c0, c1 = max(col - 1, 0), min(col + 2, w)
    r0, r1 = max(top, 0), min(bottom, h)
    n = r1 - r0
    if n < 5 or c1 <= c0:
        return -1.0, -1.0
    prof = _column_profile(gray, r0, r1, c0, c1)
    lo = prof.min()
    med = _middle_value(prof, np.empty(n))
    if med - lo < 4.0:
        return -1.0, -1.0
    t = lo + 0.5 * (med - lo)
    a = -1
    for k in range(n):
        if prof[k] < t:
            a = k
            break
    if a < 0:
        return -1.0, -1.0
    b = a
    k = a + 1
    while k < n:                       # gaps of up to `max_gap` rows (a catchlight) continue the run
        if prof[k] < t:
            b = k
        elif k - b > max_gap:
            break
        k += 1
    start = float(a)
    if a > 0 and prof[a - 1] != prof[a]:
        start = a - 1 + (prof[a - 1] - t) / (prof[a - 1] - prof[a])
    end = float(b + 1)
    if b + 1 < n and prof[b + 1] != prof[b]:
        end = b + (t - prof[b]) / (prof[b + 1] - prof[b]) + 0.5
    return r0 + start, r0 + end


@njit(cache=True)
def column_band_minima(img, col0, col1, half_w, row0, row1, rows, contrast):
    """`column_profile_min` for every column col0..col1-1, into rows and contrast (n,).

    The same numbers, from integer sums shared between neighbouring columns (each
    3-row sum is taken once; the uint8 sums are exact, so the profile is too)."""
    h, w = img.shape
    r0, r1 = max(row0, 1), min(row1, h - 1)
    n = r1 - r0
    lo, hi = max(col0 - half_w, 0), min(col1 + half_w, w)       # the columns any window reads
    if n <= 0 or hi <= lo:
        for k in range(col1 - col0):
            rows[k], contrast[k] = column_profile_min(img, col0 + k, half_w, row0, row1)
        return
    tall = np.zeros((n, hi - lo + 1), np.int64)                 # prefix sums along each row of 3-row sums
    for k in range(n):
        acc = 0
        for c in range(lo, hi):
            acc += np.int64(img[r0 + k - 1, c]) + img[r0 + k, c] + img[r0 + k + 1, c]
            tall[k, c - lo + 1] = acc
    prof = np.empty(n)
    srt = np.empty(n)
    for j in range(col1 - col0):
        col = col0 + j
        c0, c1 = max(col - half_w, 0), min(col + half_w + 1, w)
        if c1 <= c0:
            rows[j], contrast[j] = -1.0, 0.0
            continue
        den = 3 * (c1 - c0)
        for k in range(n):
            prof[k] = float(tall[k, c1 - lo] - tall[k, c0 - lo]) / den
        rows[j], contrast[j] = _profile_minimum(prof, srt, r0)


@njit(cache=True)
def _profile_minimum(prof, srt, r0):
    """`column_profile_min`'s result from its profile prof (n,): the darkest row of
    rows r0.. with a sub-pixel parabola through it and its neighbours, and the
    profile's median less its minimum (srt: scratch (n,))."""
    n = prof.shape[0]
    best = 0
    for k in range(1, n):
        if prof[k] < prof[best]:
            best = k
    off = 0.0
    if 0 < best < n - 1:
        a, b, c = prof[best - 1], prof[best], prof[best + 1]
        den = a - 2 * b + c
        if den > 1e-9:
            off = 0.5 * (a - c) / den
    return r0 + best + off, _middle_value(prof, srt) - prof[best]


@njit(cache=True)
def _middle_value(prof, srt):
    """`np.sort(prof)[n // 2]` of a short profile (n,) by insertion sort into srt
    (scratch (n,)): the same value without the sort call's overhead."""
    n = prof.shape[0]
    for k in range(n):
        v = prof[k]
        i = k
        while i > 0 and srt[i - 1] > v:
            srt[i] = srt[i - 1]
            i -= 1
        srt[i] = v
    return srt[n // 2]


@njit(cache=True)
def _band_row(prof):
    """The darkest row of a band: the darkest row that the profile rises from on both
    sides by at least a fifth of its range (so not a slope running out of the window,
    such as hair above a faint brow); the darkest row if there is no such row."""
    n = prof.shape[0]
    below = np.empty(n)                      # below[k]: the brightest of rows k..n-1
    below[n - 1] = prof[n - 1]
    for k in range(n - 2, -1, -1):
        below[k] = max(prof[k], below[k + 1])
    lo = prof.min()
    need = 0.2 * (below[0] - lo)
    best = -1
    above = prof[0]                          # the brightest of rows 0..k-1
    for k in range(1, n - 1):
        if prof[k] <= prof[k - 1] and prof[k] <= prof[k + 1] and min(above, below[k + 1]) - prof[k] >= need \
                and (best < 0 or prof[k] < prof[best]):
            best = k
        above = max(above, prof[k])
    if best < 0:
        best = int(np.argmin(prof))
    return best


@njit(cache=True)
def dark_band_centre(img, col, half_w, row0, row1):
    """Centre row of the dark band at column `col` (mean of col-half_w..col+half_w):
    midway between its upper and lower edge, the half-darkness crossings (between the
    profile's minimum and median) on either side of the band's darkest row in
    row0..row1-1 (see `_band_row`).
    Returns (centre row, contrast = median - min), (-1, 0) if the window is empty."""
    h, w = img.shape
    c0, c1 = max(col - half_w, 0), min(col + half_w + 1, w)
    r0, r1 = max(row0, 0), min(row1, h)
    n = r1 - r0
    if c1 <= c0 or n < 3:
        return -1.0, 0.0
    prof = _column_profile(img, r0, r1, c0, c1)
    best = _band_row(prof)
    med = _middle_value(prof, np.empty(n))
    t = prof[best] + 0.5 * (med - prof[best])
    a = best
    while a > 0 and prof[a - 1] < t:
        a -= 1
    top = float(a)
    if a > 0 and prof[a - 1] != prof[a]:
        top = a - 1 + (prof[a - 1] - t) / (prof[a - 1] - prof[a]) + 0.5
    b = best
    while b < n - 1 and prof[b + 1] < t:
        b += 1
    bottom = float(b + 1)
    if b < n - 1 and prof[b + 1] != prof[b]:
        bottom = b + (t - prof[b]) / (prof[b + 1] - prof[b]) + 0.5
    return r0 + 0.5 * (top + bottom), med - prof[best]


@njit(cache=True)
def pick_eye_component(stats, cent, cx, cy, sigma, stack_dy, min_width):
    """The eye among labelled dark components (stats, centroids as from
    `label_components`): the largest near (cx, cy) (weight exp(-(d / sigma)^2)), a
    component touching the window's top edge counting a fifth (brows, hair); then, of
    two blobs one above the other (horizontal overlap over half the narrower, the lower
    at least `stack_dy` further down, with 35% of the area and `min_width`), the
    lower: the brow is the upper one. Returns the label (1..n), or -1 if there is none."""
    n = stats.shape[0] - 1
    if n <= 0:
        return -1
    k, best = -1, -1.0
    for j in range(1, n + 1):
        d2 = (cent[j, 0] - cx) ** 2 + (cent[j, 1] - cy) ** 2
        score = stats[j, 4] * math.exp(-d2 / (sigma * sigma))
        if stats[j, 1] == 0:
            score *= 0.2
        if score > best:
            k, best = j, score
    for j in range(1, n + 1):
        overlap = min(stats[j, 0] + stats[j, 2], stats[k, 0] + stats[k, 2]) - max(stats[j, 0], stats[k, 0])
        if j != k and cent[j, 1] > cent[k, 1] + stack_dy and overlap > 0.5 * min(stats[j, 2], stats[k, 2]) \
                and stats[j, 4] > 0.35 * stats[k, 4] and stats[j, 2] > min_width:
            k = j
    return k


@njit(cache=True)
def opening_bounds(profile, start, level):
    """The run of rows around `start` whose value stays below `level` (a column's
    redness through the mouth: teeth and the dark inside are less red than the lips).

    profile (n,) float64; returns (a, b) with rows a..b-1 below level, or (start, start)
    if profile[start] is not below it (closed lips)."""
    n = profile.shape[0]
    if start < 0 or start >= n or profile[start] >= level:
        return start, start
    a = start
    while a > 0 and profile[a - 1] < level:
        a -= 1
    b = start + 1
    while b < n and profile[b] < level:
        b += 1
    return a, b
