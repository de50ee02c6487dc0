"""Plain NumPy versions of the kernels in `_finder_kernels.py` (test oracles): the
expressions the finders used before the kernels replaced them."""
from __future__ import annotations

import numpy as np

from streamface.vision._kernels import label_components


def label_dark(img, thr, labels):
    return label_components((img <= thr).astype(np.uint8) * 255, labels)


def column_ends(img, value):
    blob = img == value
    cols = np.flatnonzero(blob.any(axis=0))
    if cols.size == 0:
        return -1, -1, np.nan, np.nan
    first, last = cols[0], cols[-1]
    return first, last, np.flatnonzero(blob[:, first]).mean(), np.flatnonzero(blob[:, last]).mean()


def row_span(img, value, col0, col1):
    rows = np.flatnonzero((img[:, max(col0, 0):col1] == value).any(axis=1))
    return (rows[0], rows[-1], rows.size) if rows.size else (-1, -1, 0)


def column_means(img, col0, col1):
    return img[:, max(col0, 0):col1].astype(np.float64).mean(axis=1)


def walk_band(strong, rows, ic, max_gap, max_step):
    ends = []
    for step in (-1, 1):
        i, last, gap = ic, ic, 0
        while 0 <= i + step < len(strong):
            i += step
            if strong[i] and abs(rows[i] - rows[last]) < max_step * (1 + gap):
                last, gap = i, 0
            else:
                gap += 1
                if gap > max_gap:
                    break
        ends.append(last)
    return tuple(ends)


def valley_walk(gray, col, row, step, n_cols, limit, depth_min, keep, half):
    h, w = gray.shape
    first, best = None, (-1, -1)
    for k in range(1, n_cols + 1):
        c = col + step * k
        if (c - limit) * step > 0 or not (0 <= c < w and half + 3 <= row < h - half - 3):
            break
        colv = gray[:, c].astype(float)
        r = min((row - 1, row, row + 1), key=lambda x: colv[x])
        depth = min(colv[r - half - 2:r - half].mean(), colv[r + half + 1:r + half + 3].mean()) - colv[r]
        first = depth if first is None else first
        if depth < depth_min or depth < keep * first:
            break
        row, best = r, (c, r)
    return best


def colour_walk(red, row0, row1, col, step, inside, skin0, skin1, share, reach, min_contrast):
    h, w = red.shape
    if row1 - row0 < 3 or row0 < 0 or row1 > h:
        return np.nan
    prof = np.convolve(red[row0:row1].max(axis=0).astype(float), np.ones(3), mode="same") / 3.0
    lo_c = col - step * inside
    if not (0 <= lo_c < w and 0 <= col < w):
        return np.nan
    lip = prof[min(col, lo_c):max(col, lo_c) + 1].max()
    a, b = sorted((col + step * skin0, col + step * skin1))
    a, b = max(a, 0), min(b, w - 1)
    if b - a < 2:
        return np.nan
    skin = np.median(prof[a:b + 1])
    if lip - skin < min_contrast:
        return np.nan
    level = skin + share * (lip - skin)
    c = col
    for _ in range(reach):
        if not (0 <= c + step < w) or prof[c + step] <= level:
            break
        c += step
    frac = 0.5
    if 0 <= c + step < w and prof[c] > level >= prof[c + step]:
        frac = 0.5 + (prof[c] - level) / (prof[c] - prof[c + step])
    return c + 0.5 + step * (frac - 0.5)


def trace_end(labels, k, col, row, step, reach, thin):
    h, w = labels.shape
    for _ in range(reach):
        c2 = col + step
        if not 0 <= c2 < w:
            break
        rows = np.flatnonzero(labels[:, c2] == k)
        near = rows[np.abs(rows - row) <= 1.5]
        if near.size == 0:
            break
        a, b = int(near[0]), int(near[-1])
        held = set(rows.tolist())
        while a - 1 in held:
            a -= 1
        while b + 1 in held:
            b += 1
        if thin > 0 and b - a + 1 > thin:
            break
        col, row = c2, float(near.mean())
    return col, row
