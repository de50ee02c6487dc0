"""The lsq solver's Gauss-Newton step with its constant part computed once.

A step re-measures only the sphincters' columns (first_fd..) of the Jacobian; the
other columns, their projection and their block of the normal matrix are the same in
every step of a solver and method. `step_constants` computes those once, by the
loops `_kernels.gauss_newton_step` runs (each sum over the same rows in the same
order, from the same 0.0), and `cached_gauss_newton_step` adds the rest: the same
numbers, bit for bit. `_kernels.gauss_newton_step` is its oracle (tests/test_step_kernels.py).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from streamface.solve._kernels import box_ridge, linearised, project_columns


@njit(cache=True)
def step_constants(proj, A0, first_fd, pa0, g0):
    """pa0 (m, n): the columns ..first_fd of A0 (m, n) projected by proj (m, m; an empty
    (0, 0): none, then A0's own), the others 0; g0 (n, n): their block of pa0' pa0
    (rows and columns ..first_fd), the rest 0."""
    m, n = A0.shape
    pa0[:, :] = 0.0
    if proj.shape[0] > 0:
        for i in range(m):
            for k in range(m):
                p = proj[i, k]
                if p != 0.0:
                    for j in range(first_fd):
                        pa0[i, j] += p * A0[k, j]
    else:
        for i in range(m):
            for j in range(first_fd):
                pa0[i, j] = A0[i, j]
    g0[:, :] = 0.0
    for i in range(m):
        for j in range(first_fd):
            a = pa0[i, j]
            for q in range(first_fd):
                g0[j, q] += a * pa0[i, q]


@njit(cache=True)
def cached_gauss_newton_step(base, ev, ech, evec, elim, lower, upper, xy, w, A0, ridge, b, c, fd_step, first_fd,
                             sweeps, proj, l1, pa0, g0):
    """`_kernels.gauss_newton_step` (the same arguments and result, c (n,) updated in
    place) with pa0, g0 from `step_constants(proj, A0, first_fd, ...)`: only the
    re-measured columns are projected and only their rows of the normal matrix summed
    (the normal matrix the oracle sums is symmetric to the bit)."""
    m, n = A0.shape
    A, r = linearised(base, ev, ech, evec, elim, lower, upper, xy, w, A0, b, c, fd_step, first_fd)
    if proj.shape[0] > 0:
        pa = pa0.copy()                   # the constant columns projected; the others from 0
        pr = np.zeros(m)
        project_columns(proj, A, r, pa, pr, first_fd)
    else:
        pa, pr = A, r
    G = g0.copy()
    h = np.zeros(n)
    for i in range(m):
        ri = pr[i]
        for j in range(n):
            h[j] += pa[i, j] * ri
        for j in range(first_fd, n):      # the re-measured rows, whole
            a = pa[i, j]
            for q in range(n):
                G[j, q] += a * pa[i, q]
    # and their columns: G[q, j] sums the products G[j, q] sums (a * b = b * a), in the same order
    for j in range(first_fd, n):
        for q in range(first_fd):
            G[q, j] = G[j, q]
    for j in range(n):
        G[j, j] += ridge[j]
    box_ridge(G, h, lower, upper, c, sweeps, l1)


@njit(cache=True)
def relaxed_bounds(c, l1, lower, upper, deadzone, lo, hi, onset):
    """The relaxed solve's bounds and onset (`MuscleSolver.solve`; its NumPy
    expressions are the oracle): False, and nothing written, if no channel with a dead
    zone (l1 > 0) is kept (non-zero in c); else lo, hi (n,) the bounds with the channels
    the dead zone left at 0 held there, onset (n,) `MuscleSolver._onset`, and True."""
    n = c.shape[0]
    kept = False
    for j in range(n):
        if l1[j] > 0.0 and c[j] != 0.0:
            kept = True
    if not kept:
        return False
    for j in range(n):
        keep = c[j] != 0.0 or l1[j] == 0.0
        lo[j] = lower[j] if keep else 0.0
        hi[j] = upper[j] if keep else 0.0
        onset[j] = 1.0
        if l1[j] > 0.0 and deadzone > 0:
            x = abs(c[j]) / deadzone
            onset[j] = x if (x <= 1.0 or x != x) else 1.0     # np.minimum(x, 1.0), NaN kept
    return True


@njit(cache=True)
def observed_rows(expression, xy, observed, w, b):
    """b (2K,) = w * (expression[observed, :2] - xy[observed]) row by row, x and y
    interleaved (`MuscleSolver.solve`'s NumPy expressions, its oracle), for expression
    (N, >= 2) and xy (N, 2); returns whether every difference expression[:, :2] - xy is
    finite (b is written either way)."""
    finite = True
    for i in range(xy.shape[0]):
        if not (math.isfinite(expression[i, 0] - xy[i, 0]) and math.isfinite(expression[i, 1] - xy[i, 1])):
            finite = False
    for k in range(observed.shape[0]):
        v = observed[k]
        b[2 * k] = w[2 * k] * (expression[v, 0] - xy[v, 0])
        b[2 * k + 1] = w[2 * k + 1] * (expression[v, 1] - xy[v, 1])
    return finite
