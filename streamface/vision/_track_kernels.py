"""Numba kernels of the tracker's per-frame bookkeeping (`vision.extract`).

Each does the NumPy expressions of its oracle in `_track_reference.py` element by
element, in the same order, so its numbers are the same to the bit
(tests/test_track_kernels.py); one call instead of a dozen NumPy calls on (26, 2).

* `expected_uv`   where the finders look: the previous points kept near the mean shape, in patch pixels
* `named_points`, `lid_gaps`, `steady_lids`, `eye_aspect_ratios`   the output points' bookkeeping
* `walk_dark_band`   the mouth's dark line between the lips, walked out (oracle `mouth.walk_dark_band_reference`)
* `kept_components`   the lips' colour components kept (oracle `mouth.kept_components_reference`)
* `eye_blob`   an eye window's dark component at one p-tile (the kernels `eye_trace._eye_blob` called one by one)
* `tracked_brow_rows`   the brow tracker's six profiles and matches (its oracle: `BrowTracker.rows_reference`)
"""
from __future__ import annotations

import numpy as np
from numba import njit

from streamface.vision._brow_kernels import profile_shift
from streamface.vision._finder_kernels import label_dark, walk_band
from streamface.vision._kernels import _column_profile, column_band_minima, pick_eye_component, ptile_threshold


@njit(cache=True)
def expected_uv(mean, prev, has_prev, frozen, adapt, s, u0, v0, out):
    """The expected patch positions (26, 2) into `out`: each point of `prev` (26, 2)
    model units found (finite) and not `frozen` (26,) bool, moved from `mean` (26, 2)
    toward it by at most `adapt` per axis, the others at `mean`; has_prev False: all at
    `mean`. Patch pixels: (u0 + s x, v0 - s y)."""
    for i in range(mean.shape[0]):
        x, y = mean[i, 0], mean[i, 1]
        if has_prev and not frozen[i] and np.isfinite(prev[i, 0]) and np.isfinite(prev[i, 1]):
            x = x + min(max(prev[i, 0] - mean[i, 0], -adapt), adapt)
            y = y + min(max(prev[i, 1] - mean[i, 1], -adapt), adapt)
        out[i, 0] = u0 + s * x
        out[i, 1] = v0 - s * y
    return out


@njit(cache=True)
def _nan_max0(d):
    """np.maximum(d, 0.0): d where d >= 0 or NaN (a -0.0 kept), else 0.0."""
    return d if (d >= 0.0 or d != d) else 0.0


@njit(cache=True)
def named_points(model, offsets, upper, lower, gain, out):
    """out (26, 2) = model + offsets, each `lower` lid point moved down by `gain` times
    its column's opening (its `upper` point's height over it, at least 0); model units."""
    for i in range(model.shape[0]):
        out[i, 0] = model[i, 0] + offsets[i, 0]
        out[i, 1] = model[i, 1] + offsets[i, 1]
    for k in range(upper.shape[0]):
        lo = lower[k]
        out[lo, 1] = out[lo, 1] - gain * _nan_max0(model[upper[k], 1] - model[lo, 1])
    return out


@njit(cache=True)
def lid_gaps(filtered, raw, upper, lower, out):
    """out (26, 2) = `filtered` with each (upper, lower) lid pair about its middle
    there, `raw`'s gap apart (see `extract.unfiltered_lid_gaps`)."""
    for i in range(filtered.shape[0]):
        out[i, 0] = filtered[i, 0]
        out[i, 1] = filtered[i, 1]
    for k in range(upper.shape[0]):
        u, lo = upper[k], lower[k]
        for c in range(2):
            mid = 0.5 * (filtered[u, c] + filtered[lo, c])
            half = 0.5 * (raw[u, c] - raw[lo, c])
            out[u, c] = mid + half
            out[lo, c] = mid - half
    return out


@njit(cache=True)
def steady_lids(points, eye_idx, open_widths, scale, out):
    """out (26, 2) = `points` with each eye's lid pairs scaled about their middles by
    its corner distance over `open_widths[k] * scale` (see `eyes.lids_over_steady_width`;
    eye_idx (2, 6): each eye's EAR points, outer, upper outer, upper inner, inner,
    lower inner, lower outer)."""
    for i in range(points.shape[0]):
        out[i, 0] = points[i, 0]
        out[i, 1] = points[i, 1]
    for k in range(2):
        idx = eye_idx[k]
        width = np.hypot(out[idx[0], 0] - out[idx[3], 0], out[idx[0], 1] - out[idx[3], 1])
        steady = open_widths[k] * scale
        if not (np.isfinite(width) and np.isfinite(steady) and steady > 0):
            continue
        ratio = width / steady
        for up, low in ((idx[1], idx[5]), (idx[2], idx[4])):
            for c in range(2):
                mid = 0.5 * (out[up, c] + out[low, c])
                half = 0.5 * (out[up, c] - out[low, c]) * ratio
                out[up, c] = mid + half
                out[low, c] = mid - half
    return out


@njit(cache=True)
def eye_aspect_ratios(points, eye_idx, out):
    """out (2,) = each eye's EAR (see `points.eye_aspect_ratio`; eye_idx (2, 6) as
    `steady_lids`), NaN where a point is missing or the corners coincide."""
    for k in range(2):
        idx = eye_idx[k]
        finite = True
        for j in range(6):
            if not (np.isfinite(points[idx[j], 0]) and np.isfinite(points[idx[j], 1])):
                finite = False
        a = np.hypot(points[idx[1], 0] - points[idx[5], 0], points[idx[1], 1] - points[idx[5], 1])
        b = np.hypot(points[idx[2], 0] - points[idx[4], 0], points[idx[2], 1] - points[idx[4], 1])
        c = np.hypot(points[idx[0], 0] - points[idx[3], 0], points[idx[0], 1] - points[idx[3], 1])
        out[k] = (a + b) / (2.0 * c) if finite and c > 1e-9 else np.nan
    return out


@njit(cache=True)
def tracked_brow_rows(gray, r0, cols, half_w, max_shift, n, template, base, rows, score):
    """`BrowTracker.rows` once its template is fixed, in one call: for each brow point
    j whose `base` level is finite, its profile (columns cols[j] +- half_w, rows
    r0[j] - max_shift .. r0[j] + n + max_shift of `gray`, `_kernels._column_profile`)
    matched to template[j] (`_brow_kernels.profile_shift`); rows[j] = base[j] + the
    shift, score[j] its NCC. Returns False, touching nothing, if a profile leaves
    the patch (the tracker then keeps the finder's rows)."""
    h, w = gray.shape
    for j in range(r0.shape[0]):
        if r0[j] - max_shift < 0 or cols[j] - half_w < 0 or r0[j] + n + max_shift > h or cols[j] + half_w + 1 > w:
            return False
    for j in range(r0.shape[0]):
        if not np.isfinite(base[j]):
            continue
        prof = _column_profile(gray, r0[j] - max_shift, r0[j] + n + max_shift, cols[j] - half_w, cols[j] + half_w + 1)
        shift, s = profile_shift(prof, template[j], max_shift)
        rows[j] = base[j] + shift
        score[j] = s
    return True


@njit(cache=True)
def place_eye_lids(model, idx, mean, w, gap, centre, drop_outer, drop_inner):
    """`eyes.place_lids` in one call: the four lid points idx[1], idx[2], idx[4], idx[5]
    of one eye (idx (6,): its EAR points) into `model` (26, 2) in place, at the mean
    eye's (`mean` (6, 2)) column fractions between the corners (each `w` of the found
    one, 1 - w of the mean one's), `gap` apart scaled like the mean eye's lids, about
    the height `centre` less the midline's drop (model units)."""
    ox = w * model[idx[0], 0] + (1 - w) * mean[0, 0]
    ix = w * model[idx[3], 0] + (1 - w) * mean[3, 0]
    span = mean[3, 0] - mean[0, 0]
    mean_gap = 0.5 * ((mean[1, 1] - mean[5, 1]) + (mean[2, 1] - mean[4, 1]))
    for up, low, drop in ((1, 5, drop_outer), (2, 4, drop_inner)):
        f = (mean[up, 0] - mean[0, 0]) / span
        x = ox + f * (ix - ox)
        half = 0.5 * gap * (mean[up, 1] - mean[low, 1]) / mean_gap
        model[idx[up], 0] = x
        model[idx[up], 1] = centre - drop + half
        model[idx[low], 0] = x
        model[idx[low], 1] = centre - drop - half


@njit(cache=True)
def _first_argmax(values, idx):
    """np.argmax over values[idx] (idx (m,) >= 1 long) as an index into values: the
    first of the largest, or the first NaN."""
    best = idx[0]
    for k in idx:
        v = values[k]
        if v != v:
            return k
        if v > values[best]:
            best = k
    return best


@njit(cache=True)
def walk_dark_band(gray, c0, c1, centre_col, v0, v1, keep, max_gap, max_step_px, end_share, central_px, inside, out,
                   end_reach_px=0.0):
    """`mouth.walk_dark_band` after its int() of the bounds, in one call: the band over
    columns c0..c1 (inclusive) and rows v0..v1 (`_kernels.column_band_minima`), its
    darkest column within `central_px` of `centre_col`, the walk (`_finder_kernels.walk_band`)
    and the ends' return to `end_share` of their side's darkest; with `inside`, a column
    whose darkest row is the window's first or last is no part of the band (neither the
    start nor strong), unless no central column's is inside (the line itself along the
    window's edge: every column as without it); with `end_reach_px` > 0, each side's darkest
    only over its strong columns within that many columns of the walk's end (the line's
    darkness near its corner, `mouth_line.LINE_END_REACH`). out (4,) = left (u, v), right (u, v). Returns 1 (found), 0 (none) or -1 (a NaN contrast, or no end column:
    the caller's NumPy way decides, raising where it raised)."""
    n = c1 - c0 + 1
    if n < 3:
        return 0
    rows = np.empty(n)
    contrast = np.empty(n)
    column_band_minima(gray, c0, c1 + 1, 1, v0, v1, rows, contrast)
    for k in range(n):
        if contrast[k] != contrast[k]:
            return -1
    inner = np.ones(n, np.bool_)
    if inside:
        top, bottom = max(v0, 1), min(v1, gray.shape[0] - 1) - 1     # the rows the profiles cover
        for k in range(n):
            inner[k] = rows[k] != top and rows[k] != bottom
    m = 0
    central = np.empty(n, np.int64)
    for attempt in range(2 if inside else 1):
        for k in range(n):
            if abs((c0 + k) - centre_col) < central_px and inner[k]:
                central[m] = k
                m += 1
        if m > 0:
            break
        inner[:] = True             # no central column inside: the line runs along the window's edge
    if m == 0:
        return 0
    ic = _first_argmax(contrast, central[:m])
    if contrast[ic] < 6:
        return 0
    strong = np.empty(n, np.bool_)
    for k in range(n):
        strong[k] = contrast[k] > keep * contrast[ic] and inner[k]
    a, b = walk_band(strong, rows, ic, max_gap, max_step_px)
    if end_share > 0:
        la, rb = ic, ic                   # the columns each side's darkest is read over
        if end_reach_px > 0:
            la, rb = min(a + int(end_reach_px), ic), max(b - int(end_reach_px), ic)
        left_max, right_max = contrast[a], contrast[b if end_reach_px > 0 else ic]   # the strong columns' darkest
        for k in range(a, la + 1):
            if strong[k]:
                left_max = max(left_max, contrast[k])
        for k in range(rb, b + 1):
            if strong[k]:
                right_max = max(right_max, contrast[k])
        na, nb = -1, -1             # (none: only where keep >= 1 or end_share > 1; NumPy's way raises)
        for k in range(a, ic + 1):
            if strong[k] and contrast[k] >= end_share * left_max:
                na = k
                break
        for k in range(b, ic - 1, -1):
            if strong[k] and contrast[k] >= end_share * right_max:
                nb = k
                break
        if na < 0 or nb < 0:
            return -1
        a, b = na, nb
    out[0], out[1] = (c0 + a) + 0.5, rows[a] + 0.5
    out[2], out[3] = (c0 + b) + 0.5, rows[b] + 0.5
    return 1


@njit(cache=True)
def kept_components(labels, stats, cent, k, share, reach, out):
    """out (H, W) bool = the pixels of `labels` (H, W) int32 in component k or in a
    component of at least `share` of k's area (stats[:, 4]) whose centroid (cent) lies
    within `reach` of k's on both axes (`mouth._lip_blob`'s lips); labels 1..n, 0 none."""
    n = stats.shape[0] - 1
    kept = np.zeros(n + 1, np.bool_)
    for j in range(1, n + 1):
        kept[j] = (stats[j, 4] >= share * stats[k, 4] and abs(cent[j, 0] - cent[k, 0]) < reach
                   and abs(cent[j, 1] - cent[k, 1]) < reach)
    kept[k] = True
    h, w = labels.shape
    for i in range(h):
        for j in range(w):
            out[i, j] = kept[labels[i, j]]
    return out


@njit(cache=True)
def eye_blob(sub, fraction, cx, cy, sigma, stack_dy, min_width, labels):
    """`eye_trace._eye_blob` in one call: the window `sub` (H, W) uint8 thresholded at its
    darkest `fraction` (`_kernels.ptile_threshold`), labelled into `labels`
    (`_finder_kernels.label_dark`), and the eye's component near (cx, cy)
    (`_kernels.pick_eye_component`, taking sigma, stack_dy, min_width): (label or -1, stats)."""
    n, stats, cent = label_dark(sub, ptile_threshold(sub, fraction), labels)
    if n == 0:
        return -1, stats
    return pick_eye_component(stats, cent, cx, cy, sigma, stack_dy, min_width), stats
