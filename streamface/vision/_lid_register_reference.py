"""Plain NumPy version of `_lid_register_kernels.register_step` (its test oracle)."""
from __future__ import annotations

import numpy as np

from streamface.vision._lid_register_kernels import BORDER


def register_step(cur: np.ndarray, tpl: np.ndarray, up: int, down: int, half: int, c0: int, c1: int,
                  p: np.ndarray) -> None:
    """See the kernel: p (5,) updated in place."""
    tpl = np.asarray(tpl, np.float64)
    h, w = tpl.shape
    gy, gx = np.gradient(tpl)
    rr, cc = np.mgrid[0:h, 0:w].astype(float)
    cy, cx = 0.5 * (h - 1), 0.5 * (w - 1)
    cols = (cc >= c0) & (cc < c1)
    upper = (np.abs(rr - up) <= half) & cols
    lower = (np.abs(rr - down) <= half) & ~(np.abs(rr - up) <= half) & cols
    jac = np.stack([gx, gy, gy * (cc - cx) - gx * (rr - cy), np.where(upper, gy, 0.0), np.where(lower, gy, 0.0)], -1)
    inner = (slice(BORDER, h - BORDER), slice(BORDER, w - BORDER))
    a = jac[inner].reshape(-1, 5)
    e = (np.asarray(cur, np.float64) - tpl)[inner].ravel()
    x = np.linalg.solve(a.T @ a + 1e-9 * np.eye(5), a.T @ e)
    p[:3] -= x[:3]
    p[3:] = -x[3:]
