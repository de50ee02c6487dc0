"""Normalisation of feature points (thesis §4.3).

Points are moved so that the midpoint of the outer eye corners is the origin, the
eye-corner line is horizontal and the eye-corner distance is 1, with y UP: the
model's own units. A rotated, scaled or shifted copy of a face therefore gives the
same normalised points.
"""
from __future__ import annotations

import numpy as np

from streamface.points import POINT_INDEX

R_OUTER, L_OUTER = POINT_INDEX["eye_r_outer"], POINT_INDEX["eye_l_outer"]


class DegenerateFrame(ValueError):
    """The frame's eye corners are missing or coincide: it cannot be normalised."""


def normalize_points(points: np.ndarray) -> np.ndarray:
    """(26, 2) image pixels (y down) -> (26, 2) model units (y up); NaN rows stay NaN.

    Raises DegenerateFrame if an outer eye corner is missing or they coincide.
    """
    return normalize_with(points, points)


def normalize_with(points: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Any points (K, 2) image pixels -> model units by the normalisation of
    `reference` (26, 2) pixels (its outer eye corners); raises DegenerateFrame as
    `normalize_points`."""
    p = np.asarray(points, float)
    ref = np.asarray(reference, float)
    r, l = ref[R_OUTER], ref[L_OUTER]
    v = l - r
    d = float(np.hypot(*v)) if np.isfinite(v).all() else 0.0
    if d < 1e-6:
        raise DegenerateFrame("the outer eye corners are missing or coincide")
    c, s = v / d
    rot = np.array([[c, s], [-s, c]]) / d          # rotate the eye line onto +x, scale to 1
    q = (p - (r + l) / 2) @ rot.T
    q[:, 1] *= -1.0                                 # image y down -> model y up
    return q


def mouth_width(model_points: np.ndarray) -> float:
    """Distance between the mouth corners (m.d.) in normalised units (eye distance 1)."""
    a, b = model_points[POINT_INDEX["mouth_r_corner"]], model_points[POINT_INDEX["mouth_l_corner"]]
    return float(np.hypot(*(a - b)))


#: The mouth-model decision of §4.2: the vertical-line model while the mouth width
#: stays within these factors of the neutral's, the radial model outside them.
MOUTH_RATIO_LOW, MOUTH_RATIO_HIGH = 2.0 / 3.0, 4.0 / 3.0


def mouth_model(neutral_points: np.ndarray, expression_points: np.ndarray) -> str:
    """"vertical" or "radial" from the mouth widths of two normalised point sets."""
    ratio = mouth_width(expression_points) / max(mouth_width(neutral_points), 1e-9)
    return "vertical" if MOUTH_RATIO_LOW < ratio < MOUTH_RATIO_HIGH else "radial"
