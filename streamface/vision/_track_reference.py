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
