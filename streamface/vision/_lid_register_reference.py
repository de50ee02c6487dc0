"""Plain NumPy versions of `_lid_register_kernels.register_step` (it forms and solves the
normal equations itself) and `learn_template` (their test oracles)."""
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


def learn_template(tpl: np.ndarray, cur: np.ndarray, up: int, down: int, half: int, c0: int, c1: int,
                   d_up: float, d_low: float, rate: float) -> None:
    """See the kernel: tpl updated in place."""
    tpl += rate * (unshifted(cur, up, down, half, c0, c1, d_up, d_low) - tpl)


def unshifted(win: np.ndarray, up: int, down: int, half: int, c0: int, c1: int, d_up: float, d_low: float) -> np.ndarray:
    """The registered window (H, W) with its lid bands moved back by their shifts (rows
    up +- half by d_up, down +- half by d_low, columns c0..c1-1; linear along the rows),
    so the template keeps its lids where they were. A new array."""
    out = np.array(win, np.float64)
    h = out.shape[0]
    taken = set()
    for mid, d in ((up, d_up), (down, d_low)):
        rows = np.array([r for r in range(max(mid - half, 0), min(mid + half + 1, h)) if r not in taken], int)
        taken.update(rows.tolist())
        y = np.clip(rows + d, 0, h - 1.001)
        y0 = np.floor(y).astype(int)
        f = (y - y0)[:, None]
        out[rows, c0:c1] = win[y0, c0:c1] * (1 - f) + win[y0 + 1, c0:c1] * f
    return out
