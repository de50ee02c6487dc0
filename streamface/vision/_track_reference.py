"""NumPy oracles of `_track_kernels` (the expressions the extractor used before them)."""
from __future__ import annotations

import numpy as np


def expected_uv(mean, prev, has_prev, frozen, adapt, s, u0, v0, out):
    """See `_track_kernels.expected_uv`."""
    model = mean.copy()
    if has_prev:
        ok = np.isfinite(prev).all(axis=1)
        ok[frozen] = False
        model[ok] += np.clip(prev[ok] - mean[ok], -adapt, adapt)
    out[:] = np.stack([u0 + s * model[..., 0], v0 - s * model[..., 1]], axis=-1)
    return out


def named_points(model, offsets, upper, lower, gain, out):
    """See `_track_kernels.named_points` (`Extractor._named` before it)."""
    out[:] = model + offsets
    out[lower, 1] -= gain * np.maximum(model[upper, 1] - model[lower, 1], 0.0)
    return out


def lid_gaps(filtered, raw, upper, lower, out):
    """See `_track_kernels.lid_gaps` (`extract.unfiltered_lid_gaps` before it)."""
    out[:] = filtered
    mid = 0.5 * (filtered[upper] + filtered[lower])
    half = 0.5 * (raw[upper] - raw[lower])
    out[upper], out[lower] = mid + half, mid - half
    return out


def place_eye_lids(model, idx, mean, w, gap, centre, drop_outer, drop_inner):
    """See `_track_kernels.place_eye_lids` (`eyes.place_lids` before it)."""
    outer, inner = w * model[idx[0]] + (1 - w) * mean[0], w * model[idx[3]] + (1 - w) * mean[3]
    span = mean[3, 0] - mean[0, 0]
    mean_gap = 0.5 * ((mean[1, 1] - mean[5, 1]) + (mean[2, 1] - mean[4, 1]))
    for up, low, drop in ((1, 5, drop_outer), (2, 4, drop_inner)):
        f = (mean[up, 0] - mean[0, 0]) / span
        x = outer[0] + f * (inner[0] - outer[0])
        half = 0.5 * gap * (mean[up, 1] - mean[low, 1]) / mean_gap
        model[idx[up]] = (x, centre - drop + half)
        model[idx[low]] = (x, centre - drop - half)
