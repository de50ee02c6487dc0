"""The 3-D normalisation's last step: a turned head's §4.3-normalised points unturned.

    q0 = unrotate(q, pose.seen.rotation, depth)     # (26, 2) -> (26, 2), model units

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
