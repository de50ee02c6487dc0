"""The mean face shape and 2-D similarity transforms between model and image.

Model units: outer-eye-corner distance 1, origin at the midpoint of the outer eye
corners, x toward the subject's left (image right), y UP. Image: pixels, y down.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from streamface.points import POINT_INDEX, POINT_NAMES

#: The mean face: the average position of each named point, model units, y up:
#: medians of the reference tracks of the shared clips, symmetrised (see DESIGN.md).
#: The one source of these numbers: the generic model is built on them too
#: (tools/build_face_model.py). MEAN_HALF_FACE: the left side (x > 0) of the paired
#: points; MEAN_MIDLINE_Y: y of the points on the midline (x = 0).
MEAN_HALF_FACE = {
    "brow_inner": (0.157, 0.203), "brow_mid": (0.459, 0.248), "brow_outer": (0.626, 0.151),
    "eye_outer": (0.500, 0.000), "eye_upper_outer": (0.428, 0.043), "eye_upper_inner": (0.314, 0.050),
    "eye_inner": (0.192, -0.018), "eye_lower_inner": (0.300, -0.038), "eye_lower_outer": (0.416, -0.038),
    "nostril": (0.195, -0.521), "mouth_corner": (0.277, -0.829),
}
MEAN_MIDLINE_Y = {"lip_upper_outer": -0.734, "lip_lower_outer": -0.983, "lip_upper_inner": -0.801,
                  "lip_lower_inner": -0.867}


def _mean_shape() -> np.ndarray:
    """The mean face as (26, 2) in `POINT_NAMES` order, both sides mirrored."""
    out = np.zeros((len(POINT_NAMES), 2))
    for i, name in enumerate(POINT_NAMES):
        if name in MEAN_MIDLINE_Y:
            out[i] = (0.0, MEAN_MIDLINE_Y[name])
            continue
        side = "_r" if "_r_" in name or name.endswith("_r") else "_l"
        key = name[: -len(side)] if name.endswith(side) else name.replace(side + "_", "_")
        x, y = MEAN_HALF_FACE[key]
        out[i] = (-x if side == "_r" else x, y)
    return out


#: (26, 2) model units, y up, in `POINT_NAMES` order
MEAN_SHAPE = _mean_shape()


@dataclass(frozen=True)
class Similarity:
    """image = scale * R(angle) @ (x, -y) + (tx, ty): model (y up) to image pixels (y down).

    `angle` is the in-plane rotation of the face in the image (radians, positive =
    the subject's left eye, on the image right, lower than the right one).
    """
    scale: float
    angle: float
    tx: float
    ty: float

    def matrix(self) -> np.ndarray:
        """2x3 affine matrix of model (x, y up) -> image (a new array each call)."""
        return self._matrix.copy()

    @cached_property
    def _matrix(self) -> np.ndarray:
        # computed once per similarity: the tracker asks for it several times a frame
        c, s = np.cos(self.angle) * self.scale, np.sin(self.angle) * self.scale
        return np.array([[c, s, self.tx], [s, -c, self.ty]])

    @cached_property
    def _inverse_linear(self) -> np.ndarray:
        return np.linalg.inv(self._matrix[:, :2])

    def to_image(self, pts: np.ndarray) -> np.ndarray:
        """(K, 2) model -> (K, 2) image pixels."""
        m = self._matrix
        return pts @ m[:, :2].T + m[:, 2]

    def to_model(self, pts: np.ndarray) -> np.ndarray:
        """(K, 2) image pixels -> (K, 2) model units."""
        return (pts - self._matrix[:, 2]) @ self._inverse_linear.T


def fit_similarity(model_pts: np.ndarray, image_pts: np.ndarray, weights: np.ndarray | None = None) -> Similarity:
    """Least-squares similarity mapping model points (y up) onto image points (y down).

    Rows with a NaN in either array are ignored; needs at least 2 valid rows.
    """
    a = np.asarray(model_pts, float) * [1.0, -1.0]          # to y down
    b = np.asarray(image_pts, float)
    ok = np.isfinite(a).all(1) & np.isfinite(b).all(1)
    w = np.ones(len(a)) if weights is None else np.asarray(weights, float)
    ok &= w > 0
    if ok.sum() < 2:
        raise ValueError("a similarity needs at least two valid point pairs")
    a, b, w = a[ok], b[ok], w[ok] / w[ok].sum()
    ma, mb = w @ a, w @ b
    a0, b0 = a - ma, b - mb
    # complex-number form of the 2-D Procrustes problem: b0 ~ z * a0
    za = a0[:, 0] + 1j * a0[:, 1]
    zb = b0[:, 0] + 1j * b0[:, 1]
    z = (w * np.conj(za) * zb).sum() / max((w * np.abs(za) ** 2).sum(), 1e-12)
    scale, angle = float(abs(z)), float(np.angle(z))
    t = mb - np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]) @ ma * scale
    return Similarity(scale, angle, float(t[0]), float(t[1]))


def eye_similarity(points: np.ndarray) -> Similarity:
    """The similarity taking normalised model units (thesis §4.3: outer eye corners at
    x = -0.5 and 0.5, y up) back to the image of these points (26, 2) pixels."""
    r, l = points[POINT_INDEX["eye_r_outer"]], points[POINT_INDEX["eye_l_outer"]]
    v = l - r
    return Similarity(float(np.hypot(*v)), float(np.arctan2(v[1], v[0])), *((r + l) / 2))
