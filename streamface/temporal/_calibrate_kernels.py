"""The adaptive neutral's per-frame steps in numba kernels (`temporal.calibrate`): the
NumPy expressions of `NeutralCalibration._ramp` and `correct_head`, element by element
in the same order (their oracles, tests/test_calibrate_kernels.py): one call each
instead of several NumPy calls on (26, 2) arrays."""
from __future__ import annotations

import math

import numpy as np
from numba import njit

_MAX = np.finfo(np.float64).max        # np.nan_to_num's stand-in for an infinity


@njit(cache=True)
def ramp_toward(in_use, target, a, out):
    """out = np.where(np.isfinite(target), in_use + a * (target - in_use), in_use) for
    in_use, target, out (26, 2) float64 (out may not be in_use's memory)."""
    for i in range(in_use.shape[0]):
        for j in range(in_use.shape[1]):
            t = target[i, j]
            out[i, j] = in_use[i, j] + a * (t - in_use[i, j]) if math.isfinite(t) else in_use[i, j]


@njit(cache=True)
def shifted(q, solver_neutral, in_use, out):
    """out = q + np.nan_to_num(solver_neutral - in_use) for (26, 2) float64 arrays."""
    for i in range(q.shape[0]):
        for j in range(q.shape[1]):
            d = solver_neutral[i, j] - in_use[i, j]
            if math.isnan(d):
                d = 0.0
            elif d == math.inf:
                d = _MAX
            elif d == -math.inf:
                d = -_MAX
            out[i, j] = q[i, j] + d
