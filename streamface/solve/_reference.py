"""Plain NumPy versions of the solver kernels (test oracles)."""
from __future__ import annotations

import numpy as np


def thesis_params(j_mp, d_mp, signed_y):
    nj = np.linalg.norm(j_mp, axis=1)
    mag = np.where(nj > 1e-12, np.linalg.norm(d_mp, axis=1) / np.where(nj > 1e-12, nj, 1), 0.0)
    jy = j_mp[:, 1]
    sy = np.where(np.abs(jy) > 1e-12, d_mp[:, 1] / np.where(np.abs(jy) > 1e-12, jy, 1), 0.0)
    return np.where(signed_y.astype(bool), sy, mag)


def kkt_violation(G, h, lower, upper, c, l1=None):
    """Largest violation of the optimality conditions of 0.5 c'Gc - h'c + l1' |c| over
    lower <= c <= upper (l1 (n,) >= 0, default none; lower <= 0 <= upper): the
    proximal-gradient residual |c - prox(c - t grad)| / t, 0 exactly at the minimum."""
    l1 = np.zeros(len(c)) if l1 is None else np.asarray(l1, float)
    t = 1.0 / np.linalg.eigvalsh(G).max()
    x = c - t * (G @ c - h)
    prox = np.clip(np.sign(x) * np.maximum(np.abs(x) - t * l1, 0.0), lower, upper)
    return float(np.abs(c - prox).max() / t) if len(c) else 0.0


def gauss_newton_step(displacement, A0, ridge, b, c, lower, upper, fd_step, first_fd, solve_box, proj=None):
    """NumPy version of `_kernels.gauss_newton_step` (the solver's former `_refine`):
    displacement(c) -> (2K,) the observed vertices' displacement (weighted as A0 and b
    are); ridge (C,): each channel's ridge weight; solve_box(G, h, c)
    solves the bounded ridge problem into c; proj (2K, 2K) or None: the projection
    applied to the rows. Updates c in place."""
    model = displacement(c)
    A = A0.copy()
    for ch in range(first_fd, len(c)):
        lo, hi = max(c[ch] - fd_step, lower[ch]), min(c[ch] + fd_step, upper[ch])
        if hi <= lo:                      # a channel held at 0: its column as it is
            continue
        cp, cm = c.copy(), c.copy()
        cp[ch], cm[ch] = hi, lo
        A[:, ch] = (displacement(cp) - displacement(cm)) / (hi - lo)
    r = b - model + A @ c
    if proj is not None:
        A, r = proj @ A, proj @ r
    G = A.T @ A + np.diag(ridge)
    h = A.T @ r
    solve_box(G, h, c)
