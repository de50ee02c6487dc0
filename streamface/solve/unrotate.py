"""The 3-D normalisation's last step: a turned head's §4.3-normalised points unturned;
and a frame's pixels taken into the head's frame.

    q0 = unrotate(q, pose.seen.rotation, depth)     # (26, 2) -> (26, 2), model units
    f = frontalise(points, pose, model_points, camera)   # (26, 2) pixels -> model units

(`streamface.solve.pose` re-exports it; `streamface.solve.frame` uses it for
`--pose-normalise 3d`.)
"""
from __future__ import annotations

import numpy as np


def unrotate(points: np.ndarray, rotation: np.ndarray, depth: np.ndarray) -> np.ndarray:
    """§4.3-normalised points (26, 2) of a head turned by `rotation` (3, 3) -> the
    points of the unturned head (26, 2), model units.

    Orthographic: the normalisation has already taken out the translation and the
    scale (eye distance 1) and laid the eye line flat; what the turn adds is each
    point's depth `depth` (26,) (relative to the outer eye corners') moved across the
    image and the face foreshortened. Both are undone here, exactly for the eye
    corners, so a roll alone changes nothing and a frontal head gives the points back.
    """
    e = rotation[:2, 0]                          # the eye line, turned, as the image sees it
    s = float(np.hypot(*e))
    A = rotation[:2, :2]
    det = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
    if s < 1e-6 or abs(det) < 1e-3:              # turned edge-on: nothing to undo with
        return np.asarray(points, float).copy()
    c, sn = e / s
    seen = s * np.asarray(points, float) @ np.array([[c, -sn], [sn, c]]).T
    rhs = seen - np.outer(np.asarray(depth, float), rotation[:2, 2])
    inv = np.array([[A[1, 1], -A[0, 1]], [-A[1, 0], A[0, 0]]]) / det
    return rhs @ inv.T


def frontalise(points: np.ndarray, pose, model_points: np.ndarray, camera) -> np.ndarray:
    """Image points (26, 2) pixels -> model units (26, 2) with the head's pose undone
    (pose: a `pose.HeadPose`, camera: a `pose.Camera`).

    Each point's viewing ray is cut with the plane z = z_k of the model (its own
    depth, `model_points` (26, 3)) in the head's frame: the x, y where the ray meets
    it. NaN rows stay NaN."""
    p = np.asarray(points, float)
    rays = np.c_[(p[:, 0] - camera.cx) / camera.focal, -(p[:, 1] - camera.cy) / camera.focal,
                 -np.ones(len(p))]                          # camera space, model axes
    Rt = pose.rotation.T
    d = rays @ Rt.T                                          # the rays in the head's frame
    o = -Rt @ pose.translation                               # the camera centre there
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = (np.asarray(model_points, float)[:, 2] - o[2]) / d[:, 2]
    return o[:2] + lam[:, None] * d[:, :2]
