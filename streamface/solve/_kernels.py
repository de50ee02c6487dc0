"""Numba kernels of the muscle solvers; `streamface/solve/_reference.py` holds their oracles."""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def thesis_params(j_mp, d_mp, signed_y, out):
    """Eq. 4.1-4.4 per channel from its muscle point's displacement d_mp (22, 2) and the
    displacement j_mp (22, 2) a unit parameter gives there.

    signed_y[ch] = 1: vertical-line sphincter, c = d_y / j_y (sign kept, eq. 4.4);
    otherwise c = |d| / |j| (eq. 4.1-4.3: the magnitude; the sign is lost).
    """
    for ch in range(j_mp.shape[0]):
        jx, jy = j_mp[ch, 0], j_mp[ch, 1]
        dx, dy = d_mp[ch, 0], d_mp[ch, 1]
        if signed_y[ch]:
            out[ch] = dy / jy if abs(jy) > 1e-12 else 0.0
        else:
            nj = math.sqrt(jx * jx + jy * jy)
            out[ch] = math.sqrt(dx * dx + dy * dy) / nj if nj > 1e-12 else 0.0


@njit(cache=True)
def box_ridge(G, h, lower, upper, c, sweeps):
    """Minimise 0.5 c'Gc - h'c subject to lower <= c <= upper by cyclic coordinate
    descent (exact per coordinate, then clipped): G (n, n) positive definite, h (n,).
    `c` holds the start and receives the solution; returns the last sweep's largest step."""
    n = h.shape[0]
    step = 0.0
    for _ in range(sweeps):
        step = 0.0
        for j in range(n):
            r = h[j]
            for k in range(n):
                if k != j:
                    r -= G[j, k] * c[k]
            v = min(max(r / G[j, j], lower[j]), upper[j])
            step = max(step, abs(v - c[j]))
            c[j] = v
        if step < 1e-10:
            break
    return step
