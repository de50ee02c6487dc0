"""Numba kernels of the muscle solvers; `streamface/solve/_reference.py` holds their oracles."""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from streamface.model._kernels import apply_basis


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
def box_ridge(G, h, lower, upper, c, sweeps, l1):
    """Minimise 0.5 c'Gc - h'c + sum_j l1[j] |c_j| subject to lower <= c <= upper
    (lower <= 0 <= upper) by cyclic coordinate descent (exact per coordinate: the
    soft-thresholded step, then clipped): G (n, n) positive definite, h (n,), l1 (n,)
    >= 0 (zeros: the plain bounded ridge). `c` holds the start and receives the
    solution; returns the last sweep's largest step."""
    n = h.shape[0]
    step = 0.0
    for _ in range(sweeps):
        step = 0.0
        for j in range(n):
            r = h[j]
            for k in range(n):
                if k != j:
                    r -= G[j, k] * c[k]
            if r > l1[j]:
                r -= l1[j]
            elif r < -l1[j]:
                r += l1[j]
            else:
                r = 0.0
            v = min(max(r / G[j, j], lower[j]), upper[j])
            step = max(step, abs(v - c[j]))
            c[j] = v
        if step < 1e-10:
            break
    return step


@njit(cache=True)
def observed_displacement(base, ev, ech, evec, elim, lower, upper, xy, c, verts, out):
    """out (2K,) = the restricted model's vertices at parameters c less their neutral
    xy (K, 2), x and y interleaved; base, ev, ech, evec, elim, lower, upper as
    `model._kernels.apply_basis` takes them; verts (K, 3) is scratch."""
    apply_basis(base, ev, ech, evec, elim, lower, upper, c, verts)
    for i in range(xy.shape[0]):
        out[2 * i] = verts[i, 0] - xy[i, 0]
        out[2 * i + 1] = verts[i, 1] - xy[i, 1]


@njit(cache=True)
def linearised(base, ev, ech, evec, elim, lower, upper, xy, w, A0, b, c, fd_step, first_fd):
    """(A, r) of a Gauss-Newton step at c (`gauss_newton_step`'s arguments): A0 (2K, n)
    with its columns first_fd.. re-measured at c by central differences, and the rows'
    target r = b - model(c) + A c (2K,), each row weighted by w."""
    m, n = A0.shape
    k = xy.shape[0]
    verts = np.empty((k, 3))
    model = np.empty(m)
    plus = np.empty(m)
    minus = np.empty(m)
    observed_displacement(base, ev, ech, evec, elim, lower, upper, xy, c, verts, model)
    for i in range(m):
        model[i] *= w[i]
    A = A0.copy()
    cp = c.copy()
    for ch in range(first_fd, n):
        lo, hi = max(c[ch] - fd_step, lower[ch]), min(c[ch] + fd_step, upper[ch])
        if hi <= lo:                      # a channel held at 0: its column as it is
            continue
        cp[ch] = hi
        observed_displacement(base, ev, ech, evec, elim, lower, upper, xy, cp, verts, plus)
        cp[ch] = lo
        observed_displacement(base, ev, ech, evec, elim, lower, upper, xy, cp, verts, minus)
        cp[ch] = c[ch]
        for i in range(m):
            A[i, ch] = w[i] * (plus[i] - minus[i]) / (hi - lo)
    r = b - model
    for i in range(m):
        for j in range(n):
            r[i] += A[i, j] * c[j]
    return A, r


@njit(cache=True)
def gauss_newton_step(base, ev, ech, evec, elim, lower, upper, xy, w, A0, ridge, b, c, fd_step, first_fd, sweeps,
                      proj, l1):
    """One Gauss-Newton step of the lsq solver on the real model, c (n,) updated in
    place: the columns first_fd.. of the Jacobian A0 (2K, n) re-measured at c by central
    differences of step fd_step (within the bounds), then the box-bounded ridge
    problem min |P (A dc - (b - model(c)))|^2 + sum_j ridge_j (c + dc)_j^2 (+ 2 l1' |c + dc|,
    l1 (n,) >= 0, see `box_ridge`) solved for c + dc; ridge (n,) each channel's weight. Each
    row of the model's displacement is weighted by w (2K,), as A0 and b already are.
    proj: P (2K, 2K), a projection taking out what the solve must not read (see
    `MuscleSolver`), or an empty (0, 0) array for none. The oracle is
    `_reference.gauss_newton_step`. The solver now steps by
    `_step_kernels.cached_gauss_newton_step`; this kernel stays as its bit-exact oracle
    (tests/test_step_kernels.py)."""
    m, n = A0.shape
    A, r = linearised(base, ev, ech, evec, elim, lower, upper, xy, w, A0, b, c, fd_step, first_fd)
    if proj.shape[0] > 0:
        A, r = _project(proj, A, r)
    G = np.zeros((n, n))
    h = np.zeros(n)
    for i in range(m):
        for j in range(n):
            a = A[i, j]
            h[j] += a * r[i]
            for q in range(n):
                G[j, q] += a * A[i, q]
    for j in range(n):
        G[j, j] += ridge[j]
    box_ridge(G, h, lower, upper, c, sweeps, l1)


@njit(cache=True)
def _project(proj, A, r):
    """(P A, P r) for a projection P (m, m), A (m, n), r (m,) (`gauss_newton_step`'s, the oracle's)."""
    m, n = A.shape
    pa = np.zeros((m, n))
    pr = np.zeros(m)
    project_columns(proj, A, r, pa, pr, 0)
    return pa, pr


@njit(cache=True)
def project_columns(proj, A, r, pa, pr, j0):
    """pa[:, j0:] += P A[:, j0:] and pr += P r, in place, for a projection P (m, m),
    A (m, n), r (m,): each sum over P's non-zero entries of its row, in order."""
    m, n = A.shape
    for i in range(m):
        for k in range(m):
            p = proj[i, k]
            if p != 0.0:
                pr[i] += p * r[k]
                for j in range(j0, n):
                    pa[i, j] += p * A[k, j]
