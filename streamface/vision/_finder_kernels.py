"""Numba kernels of the finders' small mask and profile loops (eyes, mouth, nostrils).

Each replaces a few NumPy calls on a small array whose Python overhead outweighed
the arithmetic; each gives the same numbers as the NumPy expression it replaces,
kept in `_finder_reference.py` as its test oracle (tests/test_finder_kernels.py):

* `label_dark`     labelling of the pixels at or below a threshold
* `column_ends`    a mask's first and last columns and the mean row of each
* `row_span`       the first and last rows a mask covers in a band of columns
* `column_means`   the per-row mean of a band of columns, as float64
* `walk_band`      the walk of `mouth.walk_dark_band` out from its darkest column
* `colour_walk`    an open mouth's corner walked out to the lips' redness's end
"""
from __future__ import annotations

import numpy as np
from numba import njit

from streamface.vision._kernels import label_components


@njit(cache=True)
def label_dark(img, thr, labels):
    """`label_components` of the pixels of `img` (H, W) uint8 at or below `thr`.

    Returns (n, stats, centroids) as `label_components`; fills labels (H, W) int32."""
    h, w = img.shape
    binary = np.empty((h, w), np.uint8)
    for i in range(h):
        for j in range(w):
            binary[i, j] = 255 if img[i, j] <= thr else 0
    return label_components(binary, labels)


@njit(cache=True)
def column_ends(img, value):
    """The first and last columns of `img` (H, W) holding `value`, and the mean row
    of those pixels in each: (first, last, mean row in first, mean row in last), or
    (-1, -1, nan, nan) if no pixel holds it."""
    h, w = img.shape
    first, last = -1, -1
    for j in range(w):
        for i in range(h):
            if img[i, j] == value:
                if first < 0:
                    first = j
                last = j
                break
    if first < 0:
        return -1, -1, np.nan, np.nan
    return first, last, _mean_row(img, value, first), _mean_row(img, value, last)


@njit(cache=True)
def _mean_row(img, value, col):
    s, n = 0, 0
    for i in range(img.shape[0]):
        if img[i, col] == value:
            s += i
            n += 1
    return s / n


@njit(cache=True)
def row_span(img, value, col0, col1):
    """The first and last rows of `img` (H, W) with `value` in columns col0..col1-1
    (clipped to the image), and how many rows have it: (first, last, count), (-1, -1, 0)
    if none."""
    h, w = img.shape
    c0, c1 = max(col0, 0), min(col1, w)
    first, last, count = -1, -1, 0
    for i in range(h):
        for j in range(c0, c1):
            if img[i, j] == value:
                if first < 0:
                    first = i
                last = i
                count += 1
                break
    return first, last, count


@njit(cache=True)
def column_means(img, col0, col1):
    """The mean of columns col0..col1-1 (clipped to the image) of each row of `img`
    (H, W): (H,) float64; the sums of uint8 values are exact, so it equals NumPy's
    `img[:, max(col0, 0):col1].astype(float).mean(axis=1)` for col1 >= 0."""
    h, w = img.shape
    c0, c1 = max(col0, 0), min(col1, w)
    out = np.full(h, np.nan)                  # no columns: NaN, as NumPy's mean of nothing
    if c1 <= c0:
        return out
    for i in range(h):
        s = 0.0
        for j in range(c0, c1):
            s += img[i, j]
        out[i] = s / (c1 - c0)
    return out


@njit(cache=True)
def walk_band(strong, rows, ic, max_gap, max_step):
    """Ends (a, b) of a band walked from index `ic` to each side over columns whose
    `strong` (n,) bool holds and whose darkest row `rows` (n,) moves less than
    `max_step` (rows) times one more than the gap since the last such column, allowing
    gaps of up to `max_gap` columns (see `mouth.walk_dark_band`)."""
    n = strong.shape[0]
    ends = np.empty(2, np.int64)
    for s in range(2):
        step = -1 if s == 0 else 1
        i, last, gap = ic, ic, 0
        while 0 <= i + step < n:
            i += step
            if strong[i] and abs(rows[i] - rows[last]) < max_step * (1 + gap):
                last, gap = i, 0
            else:
                gap += 1
                if gap > max_gap:
                    break
        ends[s] = last
    return ends[0], ends[1]


@njit(cache=True)
def valley_walk(gray, col, row, step, n_cols, limit, depth_min, keep, half):
    """(col, row) of the last column of a thin dark valley walked from column `col`,
    row `row`, `step` (-1, +1) at a time over at most `n_cols` columns and not beyond
    column `limit`: each column's darkest row within one of the last (the first such,
    from above), while it lies `depth_min` grey levels, and `keep` times the first
    column's depth, below the lesser of the two-row means `half` + 1.. rows above and
    below it; (-1, -1) if the first column is no valley (see `mouth.valley_tip`)."""
    h, w = gray.shape
    first = 0.0
    best_c, best_r = -1, -1
    for k in range(1, n_cols + 1):
        c = col + step * k
        if (c - limit) * step > 0 or c < 0 or c >= w or row < half + 3 or row >= h - half - 3:
            break
        r = row - 1
        for cand in (row, row + 1):
            if gray[cand, c] < gray[r, c]:
                r = cand
        up = 0.5 * (float(gray[r - half - 2, c]) + float(gray[r - half - 1, c]))
        down = 0.5 * (float(gray[r + half + 1, c]) + float(gray[r + half + 2, c]))
        depth = min(up, down) - float(gray[r, c])
        if k == 1:
            first = depth
        if depth < depth_min or depth < keep * first:
            break
        row = r
        best_c, best_r = c, r
    return best_c, best_r


@njit(cache=True)
def colour_walk(red, row0, row1, col, step, inside, skin0, skin1, share, reach, min_contrast):
    """Window column (float) where the lips' redness ends beyond column `col`, walked
    `step` (-1, +1): each column's reddest value in rows row0:row1, averaged over it and
    its two neighbours (the missing ones as 0, np.convolve's "same"); the lip's level the
    most of those `inside` columns inside `col` and at `col`, the skin's their median
    `skin0`..`skin1` columns beyond it; walked while above `share` of the way from the
    skin's to the lip's, at most `reach` columns, the end where it crosses that level
    (linear between column centres); NaN if the lip is not `min_contrast` above the
    skin or the windows miss (see `mouth_corners.colour_tip`)."""
    h, w = red.shape
    if row1 - row0 < 3 or row0 < 0 or row1 > h:
        return np.nan
    prof = np.empty(w)
    for c in range(w):
        m = red[row0, c]
        for r in range(row0 + 1, row1):
            if red[r, c] > m:
                m = red[r, c]
        prof[c] = m
    sm = np.empty(w)
    for c in range(w):
        s = prof[c]
        if c > 0:
            s += prof[c - 1]
        if c + 1 < w:
            s += prof[c + 1]
        sm[c] = s / 3.0
    lo_c = col - step * inside
    if not (0 <= lo_c < w) or not (0 <= col < w):
        return np.nan
    lip = sm[min(col, lo_c)]
    for c in range(min(col, lo_c) + 1, max(col, lo_c) + 1):
        if sm[c] > lip:
            lip = sm[c]
    a, b = col + step * skin0, col + step * skin1
    a, b = max(min(a, b), 0), min(max(a, b), w - 1)
    if b - a < 2:
        return np.nan
    skin = np.median(sm[a:b + 1])
    if lip - skin < min_contrast:
        return np.nan
    level = skin + share * (lip - skin)
    c = col
    for _ in range(reach):
        nx = c + step
        if not (0 <= nx < w) or sm[nx] <= level:
            break
        c = nx
    nx = c + step
    frac = 0.5
    if 0 <= nx < w and sm[c] > level >= sm[nx]:
        frac = 0.5 + (sm[c] - level) / (sm[c] - sm[nx])
    return c + 0.5 + step * (frac - 0.5)


@njit(cache=True)
def trace_end(labels, k, col, row, step, reach, thin):
    """An eye blob's end traced on along a thin dark line: from (col, row) window pixels,
    column by column in direction step (+-1), at most reach columns, onto the next column's
    pixels of label k within 1.5 rows of the last row (the new row their mean), until that
    column has none or its run of k rows through them is longer than thin rows (a shadow,
    not a lash line; thin <= 0: no limit). labels (H, W) int32. Returns (col, row)."""
    h, w = labels.shape
    for _ in range(reach):
        c2 = col + step
        if c2 < 0 or c2 >= w:
            break
        s, n, a, b = 0.0, 0, -1, -1
        for i in range(h):
            if labels[i, c2] == k and abs(i - row) <= 1.5:
                s += i
                n += 1
                if a < 0:
                    a = i
                b = i
        if n == 0:
            break
        while a > 0 and labels[a - 1, c2] == k:
            a -= 1
        while b < h - 1 and labels[b + 1, c2] == k:
            b += 1
        if thin > 0 and b - a + 1 > thin:
            break
        col, row = c2, s / n
    return col, row
