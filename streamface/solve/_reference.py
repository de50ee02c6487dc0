"""Plain NumPy versions of the solver kernels (test oracles)."""
from __future__ import annotations

import numpy as np


def thesis_params(j_mp, d_mp, signed_y):
    nj = np.linalg.norm(j_mp, axis=1)
    mag = np.where(nj > 1e-12, np.linalg.norm(d_mp, axis=1) / np.where(nj > 1e-12, nj, 1), 0.0)
    jy = j_mp[:, 1]
    sy = np.where(np.abs(jy) > 1e-12, d_mp[:, 1] / np.where(np.abs(jy) > 1e-12, jy, 1), 0.0)
    return np.where(signed_y.astype(bool), sy, mag)


def kkt_violation(G, h, lower, upper, c):
    """Largest violation of the optimality conditions of the box-constrained quadratic."""
    g = G @ c - h
    free = (c > lower + 1e-9) & (c < upper - 1e-9)
    at_lo = ~free & (c <= lower + 1e-9)
    at_hi = ~free & (c >= upper - 1e-9)
    v = np.zeros_like(c)
    v[free] = np.abs(g[free])
    v[at_lo] = np.maximum(-g[at_lo], 0)
    v[at_hi] = np.maximum(g[at_hi], 0)
    return float(v.max()) if v.size else 0.0


def gauss_newton_step(displacement, A0, ridge, b, c, lower, upper, fd_step, first_fd, solve_box, proj=None):
    """NumPy version of `_kernels.gauss_newton_step` (the solver's former `_refine`):
    displacement(c) -> (2K,) the observed vertices' displacement (weighted as A0 and b
    are); solve_box(G, h, c)
    solves the bounded ridge problem into c; proj (2K, 2K) or None: the projection
    applied to the rows. Updates c in place."""
    model = displacement(c)
    A = A0.copy()
    for ch in range(first_fd, len(c)):
        lo, hi = max(c[ch] - fd_step, lower[ch]), min(c[ch] + fd_step, upper[ch])
        cp, cm = c.copy(), c.copy()
        cp[ch], cm[ch] = hi, lo
        A[:, ch] = (displacement(cp) - displacement(cm)) / (hi - lo)
    r = b - model + A @ c
    if proj is not None:
        A, r = proj @ A, proj @ r
    G = A.T @ A + ridge * np.eye(len(c))
    h = A.T @ r
    solve_box(G, h, c)
