"""Numba kernel of the head-pose refinement; `_pose_reference.py` holds its NumPy oracle."""
from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _rotate_by(w0, w1, w2, R):
    """R <- exp([w]x) R (Rodrigues), in place."""
    th = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
    if th < 1e-15:
        return
    k0, k1, k2 = w0 / th, w1 / th, w2 / th
    c, s = math.cos(th), math.sin(th)
    v = 1.0 - c
    E = np.empty((3, 3))
    E[0, 0], E[0, 1], E[0, 2] = c + k0 * k0 * v, k0 * k1 * v - k2 * s, k0 * k2 * v + k1 * s
    E[1, 0], E[1, 1], E[1, 2] = k1 * k0 * v + k2 * s, c + k1 * k1 * v, k1 * k2 * v - k0 * s
    E[2, 0], E[2, 1], E[2, 2] = k2 * k0 * v - k1 * s, k2 * k1 * v + k0 * s, c + k2 * k2 * v
    for j in range(3):
        a0, a1, a2 = R[0, j], R[1, j], R[2, j]
        for i in range(3):
            R[i, j] = E[i, 0] * a0 + E[i, 1] * a1 + E[i, 2] * a2


@njit(cache=True)
def _solve6(A, b):
    """x with A x = b for a symmetric positive definite 6x6 A (Cholesky)."""
    n = 6
    L = np.zeros((n, n))
    for i in range(n):
        for j in range(i + 1):
            s = A[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = math.sqrt(max(s, 1e-300)) if i == j else s / L[j, j]
    y = np.empty(n)
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= L[i, k] * y[k]
        y[i] = s / L[i, i]
    x = np.empty(n)
    for i in range(n - 1, -1, -1):
        s = y[i]
        for k in range(i + 1, n):
            s -= L[k, i] * x[k]
        x[i] = s / L[i, i]
    return x


@njit(cache=True)
def refine_pose(obj, img, weight, f, cx, cy, R, t, iters, damping, prior, prior_weight, robust=0.0):
    """Gauss-Newton refinement of a pose (OpenCV camera axes: x right, y down, z
    forward) minimising the reprojection error of obj (K, 3) onto img (K, 2) pixels,
    each coordinate's squared error times weight (K, 2) (0: that coordinate unused),
    plus prior_weight (pixels^2 per radian^2) times the squared turn and nod away from
    the rotation `prior` (3, 3) (the rotation about the camera's x and y axes, as
    sin(angle) times the axis of R prior^T; the roll is left free).

    robust > 0 (pixels): iteratively reweighted across, each step's x weights times
    the Cauchy factor 1 / (1 + e^2 / robust^2) of that coordinate's error e (pixels)
    at the step's start, so a point found far to one side of where the others' pose
    puts it counts little; the heights stay plain (see `pose.ROBUST_SCALE`); 0: plain
    least squares.

    R (3, 3) and t (3,) are updated in place (R <- exp([w]x) R, t <- t + dt);
    `damping` is added to the normal equations' diagonal. Returns the final RMS
    reprojection error in pixels (weighted)."""
    K = obj.shape[0]
    for it in range(iters + 1):
        JtJ = np.zeros((6, 6))
        Jtr = np.zeros(6)
        err = 0.0
        # the prior's residual: x, y of w = vee(D - D^T) / 2 with D = R prior^T, whose
        # derivative by the increment is (trace(D) I - D) / 2
        D = np.zeros((3, 3))
        for i in range(3):
            for j in range(3):
                D[i, j] = R[i, 0] * prior[j, 0] + R[i, 1] * prior[j, 1] + R[i, 2] * prior[j, 2]
        w = (0.5 * (D[2, 1] - D[1, 2]), 0.5 * (D[0, 2] - D[2, 0]))
        tr = D[0, 0] + D[1, 1] + D[2, 2]
        for a in range(2):
            for i in range(3):
                ja_i = 0.5 * ((tr if a == i else 0.0) - D[a, i])
                Jtr[i] += prior_weight * ja_i * w[a]
                for j in range(3):
                    JtJ[i, j] += prior_weight * ja_i * 0.5 * ((tr if a == j else 0.0) - D[a, j])
        for k in range(K):
            q0 = R[0, 0] * obj[k, 0] + R[0, 1] * obj[k, 1] + R[0, 2] * obj[k, 2]
            q1 = R[1, 0] * obj[k, 0] + R[1, 1] * obj[k, 1] + R[1, 2] * obj[k, 2]
            q2 = R[2, 0] * obj[k, 0] + R[2, 1] * obj[k, 1] + R[2, 2] * obj[k, 2]
            p0, p1, p2 = q0 + t[0], q1 + t[1], q2 + t[2]
            iz = 1.0 / p2
            wu, wv = weight[k, 0], weight[k, 1]
            ru = cx + f * p0 * iz - img[k, 0]
            rv = cy + f * p1 * iz - img[k, 1]
            err += wu * ru * ru + wv * rv * rv
            if robust > 0.0:                  # the across error's Cauchy factor
                wu = wu / (1.0 + ru * ru / (robust * robust))
            # d(u, v)/dP, then dP/dw = -[q]x and dP/dt = I
            a0, a2 = f * iz, -f * p0 * iz * iz
            b1, b2 = f * iz, -f * p1 * iz * iz
            ju = np.array([a2 * q1, a0 * q2 - a2 * q0, -a0 * q1, a0, 0.0, a2])
            jv = np.array([-b1 * q2 + b2 * q1, -b2 * q0, b1 * q0, 0.0, b1, b2])
            for i in range(6):
                Jtr[i] += wu * ju[i] * ru + wv * jv[i] * rv
                for j in range(6):
                    JtJ[i, j] += wu * ju[i] * ju[j] + wv * jv[i] * jv[j]
        if it == iters:
            return math.sqrt(err / max(weight.sum() / 2.0, 1e-12))
        for i in range(6):
            JtJ[i, i] += damping
        d = _solve6(JtJ, -Jtr)
        _rotate_by(d[0], d[1], d[2], R)
        t[0] += d[3]
        t[1] += d[4]
        t[2] += d[5]
    return 0.0


@njit(cache=True)
def found_rows(points, use, first, obj, weight, obj_out, img_out, w_out):
    """The pose solve's rows whose image point is found: for each row r of `use` (R,)
    (indices into points (26, 2) pixels) with both coordinates finite, its model point
    obj[r] (R, 3), image point and weight[r] (R, 2) written in order to the next row of
    obj_out, img_out, w_out (R, 3), (R, 2), (R, 2). Returns (rows written, how many of
    them are a point's first row, `first` (R,) bool)."""
    k = 0
    n = 0
    for r in range(use.shape[0]):
        u, v = points[use[r], 0], points[use[r], 1]
        if np.isfinite(u) and np.isfinite(v):
            obj_out[k, 0], obj_out[k, 1], obj_out[k, 2] = obj[r, 0], obj[r, 1], obj[r, 2]
            img_out[k, 0], img_out[k, 1] = u, v
            w_out[k, 0], w_out[k, 1] = weight[r, 0], weight[r, 1]
            k += 1
            if first[r]:
                n += 1
    return k, n


@njit(cache=True)
def all_finite(R, t):
    """Whether every entry of R (3, 3) and t (3,) is finite."""
    for i in range(3):
        if not np.isfinite(t[i]):
            return False
        for j in range(3):
            if not np.isfinite(R[i, j]):
                return False
    return True
