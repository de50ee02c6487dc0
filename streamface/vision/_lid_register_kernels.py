"""Numba kernel of one registration step of an eye window (its NumPy oracle:
`_lid_register_reference.py`; used by `lid_register.LidRegister`)."""
from __future__ import annotations

import numpy as np
from numba import njit

BORDER = 2                   # pixels at the window's edges left out (the gradient and the warp's border)


@njit(cache=True)
def _solve(a, b):
    """x with a x = b for a symmetric positive definite a (n, n), by Cholesky (a is overwritten)."""
    n = b.shape[0]
    for k in range(n):
        s = a[k, k]
        for m in range(k):
            s -= a[k, m] * a[k, m]
        a[k, k] = np.sqrt(max(s, 1e-12))
        for i in range(k + 1, n):
            s = a[i, k]
            for m in range(k):
                s -= a[i, m] * a[k, m]
            a[i, k] = s / a[k, k]
    x = b.copy()
    for i in range(n):
        for m in range(i):
            x[i] -= a[i, m] * x[m]
        x[i] /= a[i, i]
    for i in range(n - 1, -1, -1):
        for m in range(i + 1, n):
            x[i] -= a[m, i] * x[m]
        x[i] /= a[i, i]
    return x


@njit(cache=True)
def register_step(cur, tpl, up, down, half, c0, c1, p):
    """One Gauss-Newton step aligning the window `cur` to the template `tpl`.

    Parameters
    ----------
    cur : (H, W) float32
        The window sampled with the current motion p[:3].
    tpl : (H, W) float64
        The template.
    up, down, half, c0, c1 : int
        The lid bands: rows up +- half and down +- half, columns c0..c1-1.
    p : (5,) float64
        Updated in place: the window's shift (x, y; pixels) and turn (radians, about its
        centre) gain this step's increment; p[3], p[4] become the upper and lower lid
        band's downward shift (pixels) in `cur` against `tpl`.
    """
    h, w = tpl.shape
    cy, cx = 0.5 * (h - 1), 0.5 * (w - 1)
    a = np.zeros((5, 5))
    b = np.zeros(5)
    j = np.zeros(5)
    for r in range(BORDER, h - BORDER):
        band = 0
        if abs(r - up) <= half:
            band = 3
        elif abs(r - down) <= half:
            band = 4
        for c in range(BORDER, w - BORDER):
            gx = 0.5 * (tpl[r, c + 1] - tpl[r, c - 1])
            gy = 0.5 * (tpl[r + 1, c] - tpl[r - 1, c])
            j[0], j[1], j[2], j[3], j[4] = gx, gy, gy * (c - cx) - gx * (r - cy), 0.0, 0.0
            if band > 0 and c0 <= c < c1:
                j[band] = gy
            e = cur[r, c] - tpl[r, c]
            for k in range(5):
                b[k] += j[k] * e
                for m in range(k, 5):
                    a[k, m] += j[k] * j[m]
    for k in range(5):
        a[k, k] += 1e-9
        for m in range(k):
            a[k, m] = a[m, k]
    x = _solve(a, b)
    for k in range(3):
        p[k] -= x[k]
    p[3], p[4] = -x[3], -x[4]
