"""Numba kernels of the eye window's registration (their NumPy oracle:
`_lid_register_reference.py`; used by `lid_register.LidRegister`).

The Jacobian is the template's own gradient (as in inverse-compositional
Lucas-Kanade), so the normal matrix `normal_matrix` depends on the template alone and
is factored once per frame (`LidRegister.edges`: the template learns between frames);
each `register_step` is then one pass over the window.
"""
from __future__ import annotations

import numpy as np
from numba import njit

BORDER = 2                   # pixels at the window's edges left out (the gradient and the warp's border)


@njit(cache=True)
def _jacobian(tpl, r, c, up, down, half, c0, c1, cy, cx, j):
    """Fill j (5,) with d(template)/d(shift x, shift y, turn, upper band, lower band) at (r, c)."""
    gx = 0.5 * (tpl[r, c + 1] - tpl[r, c - 1])
    gy = 0.5 * (tpl[r + 1, c] - tpl[r - 1, c])
    j[0], j[1], j[2], j[3], j[4] = gx, gy, gy * (c - cx) - gx * (r - cy), 0.0, 0.0
    if c0 <= c < c1:
        if abs(r - up) <= half:
            j[3] = gy
        elif abs(r - down) <= half:
            j[4] = gy


@njit(cache=True)
def normal_matrix(tpl, up, down, half, c0, c1, a):
    """Fill a (5, 5) with the Cholesky factor (lower) of the template's normal matrix J^T J.

    tpl (H, W) float64 the template; the lid bands: rows up +- half and down +- half,
    columns c0..c1-1 (window pixels)."""
    h, w = tpl.shape
    cy, cx = 0.5 * (h - 1), 0.5 * (w - 1)
    j = np.zeros(5)
    a[:, :] = 0.0
    for r in range(BORDER, h - BORDER):
        for c in range(BORDER, w - BORDER):
            _jacobian(tpl, r, c, up, down, half, c0, c1, cy, cx, j)
            for k in range(5):
                for m in range(k + 1):
                    a[k, m] += j[k] * j[m]
    for k in range(5):
        a[k, k] += 1e-9
        s = a[k, k]
        for m in range(k):
            s -= a[k, m] * a[k, m]
        a[k, k] = np.sqrt(max(s, 1e-12))
        for i in range(k + 1, 5):
            s = a[i, k]
            for m in range(k):
                s -= a[i, m] * a[k, m]
            a[i, k] = s / a[k, k]
        for m in range(k + 1, 5):
            a[k, m] = 0.0


@njit(cache=True)
def register_step(cur, tpl, up, down, half, c0, c1, chol, p):
    """One Gauss-Newton step aligning the window `cur` to the template `tpl`.

    Parameters
    ----------
    cur : (H, W) float32
        The window sampled with the current motion p[:3].
    tpl : (H, W) float64
        The template.
    up, down, half, c0, c1 : int
        The lid bands: rows up +- half and down +- half, columns c0..c1-1.
    chol : (5, 5) float64
        `normal_matrix` of the template and bands.
    p : (5,) float64
        Updated in place: the window's shift (x, y; pixels) and turn (radians, about its
        centre) gain this step's increment; p[3], p[4] become the upper and lower lid
        band's downward shift (pixels) in `cur` against `tpl`.
    """
    h, w = tpl.shape
    cy, cx = 0.5 * (h - 1), 0.5 * (w - 1)
    b = np.zeros(5)
    j = np.zeros(5)
    for r in range(BORDER, h - BORDER):
        for c in range(BORDER, w - BORDER):
            _jacobian(tpl, r, c, up, down, half, c0, c1, cy, cx, j)
            e = cur[r, c] - tpl[r, c]
            for k in range(5):
                b[k] += j[k] * e
    for i in range(5):                     # forward, then back substitution
        for m in range(i):
            b[i] -= chol[i, m] * b[m]
        b[i] /= chol[i, i]
    for i in range(4, -1, -1):
        for m in range(i + 1, 5):
            b[i] -= chol[m, i] * b[m]
        b[i] /= chol[i, i]
    for k in range(3):
        p[k] -= b[k]
    p[3], p[4] = -b[3], -b[4]


@njit(cache=True)
def learn_template(tpl, cur, up, down, half, c0, c1, d_up, d_low, rate):
    """Move the template tpl (H, W) float64 in place `rate` of the way to the registered
    window cur (H, W), its lid bands (rows up +- half, down +- half, columns c0..c1-1)
    read back by their shifts d_up, d_low (linear along the rows) so the template keeps
    its lids where they were."""
    h, w = tpl.shape
    for r in range(h):
        d = 0.0
        inside = False
        if abs(r - up) <= half:
            d, inside = d_up, True
        elif abs(r - down) <= half:
            d, inside = d_low, True
        y = min(max(r + d, 0.0), h - 1.001)
        y0 = int(y)
        f = y - y0
        for c in range(w):
            if inside and c0 <= c < c1:
                x = cur[y0, c] * (1.0 - f) + cur[y0 + 1, c] * f
            else:
                x = cur[r, c]
            tpl[r, c] += rate * (x - tpl[r, c])
