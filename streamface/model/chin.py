"""A fitted face's chin kept as deep as the generic face's.

The fit (`model.fitting.fit_neutral`) scales the generic face vertically by the 26
points, all of them at or above the lower lip, and bends it through them: below the
lower lip nothing holds the mesh, and a face whose mouth sits high (a smile) got its
chin squeezed up with the mouth. On the shared photos the fitted face ended 0.08
(astronaut), 0.17-0.24 (obama, franck, cap12, sbia1a, bbaf2n) eye distances below the
lower lip where the generic face's ends 0.35 below it and the photos' chins lie 0.4-0.5
below: the jaw and chin were not skin but the photo around the face, which neither
dropped with an opening jaw nor turned with the head (drawn with the head's pose, the
mouth's measures on the astronaut fell from r 0.74-0.79 to 0.63-0.64). `with_chin`
stretches everything below the lower lip's lowest point down, about that line, until
the face reaches the generic face's depth below it, in eye distances (the pre-
alignment's horizontal scale: the eye distance is the unit, so faces share it). A
fit that already reaches as deep is left as it is.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from streamface.model.face import FaceModel, LinearMuscles, Part, Sphincters
from streamface.points import POINT_INDEX

DEPTH_RTOL = 1e-9
"""A chin this close (relative) to the wanted depth counts as deep enough: stretching one
again, after rounding, would move it by less than a float's error."""


def chin_depth(model: FaceModel) -> float:
    """How far the model's lowest vertex lies below its lower lip's outer point (model units)."""
    lip = model.vertices[model.feature_points[POINT_INDEX["lip_lower_outer"]], 1]
    return float(lip - model.vertices[:, 1].min())


def with_chin(model: FaceModel) -> FaceModel:
    """The fitted `model` with its face below the lower lip stretched down to the generic
    face's depth there times the fit's horizontal scale (see the module's docstring).

    Parameters
    ----------
    model : FaceModel
        A fitted personal model (its `generic` and `prealign` set by the fit).

    Returns
    -------
    FaceModel
        The same model where it is already deep enough (or has no generic).
    """
    if model.generic is None or model.prealign is None:
        return model
    want = chin_depth(model.generic) * abs(model.prealign[0])
    have = chin_depth(model)
    if not (have > 1e-6 and want > have * (1 + DEPTH_RTOL)):
        return model
    line = float(model.vertices[model.feature_points[POINT_INDEX["lip_lower_outer"]], 1])
    k = want / have

    def down(xyz: np.ndarray) -> np.ndarray:
        out = np.array(xyz, float)
        below = out[:, 1] < line
        out[below, 1] = line - k * (line - out[below, 1])
        return out

    lm, sp = model.linear, model.sphincters
    linear = LinearMuscles(down(lm.fixed), down(lm.skin), lm.beta, lm.r1, lm.r2, lm.scale)
    sphincters = Sphincters(down(np.c_[sp.centre, np.zeros(len(sp.centre))])[:, :2], sp.slope, sp.inner,
                            sp.outer, sp.vertical_gain, sp.radial_gain)
    parts = {n: Part(down(p.vertices), p.triangles, p.colors) for n, p in model.parts.items()}
    return replace(model, vertices=down(model.vertices), linear=linear, sphincters=sphincters, parts=parts)
