"""The One Euro filter's step over all channels in one numba kernel.

It does per channel the NumPy expressions of `OneEuro.step_reference` (its test
oracle, tests/test_one_euro.py), in the same order, so its numbers are the same to
the bit; one call instead of about twenty NumPy calls on a (26, 2) or (22,) vector.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

TWO_PI = 2.0 * math.pi          # as `smoothing_factor` computes 2.0 * math.pi * cutoff: this product first


@njit(cache=True)
def one_euro_step(x, prev, dprev, min_cutoff, beta, deadband, a_d, dt, y, dy):
    """One filter step: x, prev, dprev (C,) float64 this sample, the last output and
    the last derivative; min_cutoff, beta, deadband (C,) or (1,) float64 (one for all:
    the speed below which the cutoff stays at min_cutoff); a_d the
    derivative's smoothing factor; dt > 0 seconds. Writes the output to y (C,) and
    the new derivative to dy (C,); y and dy may be prev and dprev themselves."""
    n = x.shape[0]
    one_mc, one_beta, one_db = min_cutoff.shape[0] == 1, beta.shape[0] == 1, deadband.shape[0] == 1
    for i in range(n):
        xi, pi, di = x[i], prev[i], dprev[i]
        fresh = (not np.isfinite(pi)) and np.isfinite(xi)
        dx = (xi - pi) / dt
        if not np.isfinite(dx):
            dx = 0.0
        d = di + a_d * (dx - di)
        mc = min_cutoff[0] if one_mc else min_cutoff[i]
        b = beta[0] if one_beta else beta[i]
        db = deadband[0] if one_db else deadband[i]
        cutoff = mc + b * max(abs(d) - db, 0.0)
        tau = 1.0 / (TWO_PI * cutoff)
        a = 1.0 / (1.0 + tau / dt)
        out = pi + a * (xi - pi)
        if fresh or not np.isfinite(out) or a >= 1.0:
            out = xi
        y[i] = out
        dy[i] = 0.0 if fresh else d
