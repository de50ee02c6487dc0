"""The eye line's two angles in one numba kernel (`eye_roll.EyeLineRoll.correct`'s arithmetic).

`eye_line_angles_reference` is the same in NumPy expressions, its test oracle
(tests/test_eye_roll.py).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def eye_line_angles(rotation, translation, points, idx, eyes):
    """(drawn, seen) degrees: the image angle (counter-clockwise as seen) of the line from
    the right eye's centre to the left's, as the pose (rotation (3, 3), translation (3,),
    camera = R X + t, model axes) draws the model's eye points eyes (3, 12) (each eye's
    centre the mean of its six projections), and as the frame's points (26, 2) pixels at
    idx (12,) (the right eye's six, then the left's) show it; (nan, nan) if any of those
    points is not finite."""
    k = idx.shape[0] // 2
    su = np.zeros(2)
    sv = np.zeros(2)
    du = np.zeros(2)
    dv = np.zeros(2)
    for j in range(idx.shape[0]):
        e = j // k
        x, y = points[idx[j], 0], points[idx[j], 1]
        if not (np.isfinite(x) and np.isfinite(y)):
            return math.nan, math.nan
        su[e] += x
        sv[e] += y
        X = rotation[0, 0] * eyes[0, j] + rotation[0, 1] * eyes[1, j] + rotation[0, 2] * eyes[2, j] + translation[0]
        Y = rotation[1, 0] * eyes[0, j] + rotation[1, 1] * eyes[1, j] + rotation[1, 2] * eyes[2, j] + translation[1]
        Z = rotation[2, 0] * eyes[0, j] + rotation[2, 1] * eyes[1, j] + rotation[2, 2] * eyes[2, j] + translation[2]
        du[e] += X / -Z
        dv[e] += Y / -Z
    drawn = math.degrees(math.atan2((dv[1] - dv[0]) / k, (du[1] - du[0]) / k))
    seen = math.degrees(math.atan2(-(sv[1] - sv[0]) / k, (su[1] - su[0]) / k))
    return drawn, seen


def eye_line_angles_reference(rotation, translation, points, idx, eyes):
    """`eye_line_angles` in NumPy expressions (the test oracle)."""
    seen = np.asarray(points, float)[idx]
    if not np.isfinite(seen).all():
        return math.nan, math.nan
    s = seen.reshape(2, -1, 2).mean(axis=1)
    X = np.asarray(rotation) @ eyes + np.asarray(translation)[:, None]
    u = (X[0] / -X[2]).reshape(2, -1).mean(axis=1)
    v = (X[1] / -X[2]).reshape(2, -1).mean(axis=1)
    return (math.degrees(math.atan2(v[1] - v[0], u[1] - u[0])),
            math.degrees(math.atan2(-(s[1, 1] - s[0, 1]), s[1, 0] - s[0, 0])))
