"""Plain NumPy version of the head-pose refinement (the test oracle of `_pose_kernels`)."""
from __future__ import annotations

import numpy as np


def _skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def _expm(w):
    th = np.linalg.norm(w)
    if th < 1e-15:
        return np.eye(3)
    k = _skew(w / th)
    return np.eye(3) + np.sin(th) * k + (1 - np.cos(th)) * k @ k


def refine_pose(obj, img, weight, f, cx, cy, R, t, iters, damping, prior, prior_weight, robust=0.0):
    """As `_pose_kernels.refine_pose`, with a numerical Jacobian: returns (R, t, rms)."""
    R, t = R.copy(), t.copy()
    k = len(obj)

    def residual(w, dt, wt=weight):
        Rw = _expm(w) @ R
        P = obj @ Rw.T + (t + dt)
        D = Rw @ prior.T
        turn = 0.5 * np.array([D[2, 1] - D[1, 2], D[0, 2] - D[2, 0]])
        return np.r_[np.sqrt(wt[:, 0]) * (cx + f * P[:, 0] / P[:, 2] - img[:, 0]),
                     np.sqrt(wt[:, 1]) * (cy + f * P[:, 1] / P[:, 2] - img[:, 1]),
                     np.sqrt(prior_weight) * turn]

    for _ in range(iters):
        wt = weight
        if robust > 0:                            # the across errors' Cauchy factors now
            across = residual(np.zeros(3), np.zeros(3), np.ones_like(weight))[:k]
            wt = weight.copy()
            wt[:, 0] /= 1.0 + across ** 2 / robust ** 2
        r0 = residual(np.zeros(3), np.zeros(3), wt)
        J = np.empty((len(r0), 6))
        for i in range(6):
            e = np.zeros(6)
            e[i] = 1e-7
            J[:, i] = (residual(e[:3], e[3:], wt) - r0) / 1e-7
        d = np.linalg.solve(J.T @ J + damping * np.eye(6), -J.T @ r0)
        R, t = _expm(d[:3]) @ R, t + d[3:]
    r = residual(np.zeros(3), np.zeros(3))[:2 * k]
    return R, t, float(np.sqrt((r ** 2).sum() / max(weight.sum() / 2.0, 1e-12)))


def found_rows(points, use, first, obj, weight):
    """As `_pose_kernels.found_rows`, returning (obj, img, weight, first rows found) of the rows found."""
    img = np.asarray(points, float)[use]
    ok = np.isfinite(img).all(axis=1)
    return obj[ok], img[ok], weight[ok], int((ok & first).sum())
