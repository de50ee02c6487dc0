"""Numba kernels of the tracker's per-frame bookkeeping (`vision.extract`).

Each does the NumPy expressions of its oracle in `_track_reference.py` element by
element, in the same order, so its numbers are the same to the bit
(tests/test_track_kernels.py); one call instead of a dozen NumPy calls on (26, 2).

* `expected_uv`   where the finders look: the previous points kept near the mean shape, in patch pixels
"""
from __future__ import annotations

import numpy as np
from numba import njit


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
