"""Fitting the generic model to a person (thesis §3.5, eq. 3.1-3.3).

* Pre-alignment (eq. 3.1): scale s_x, s_y and translation t_x, t_y of the generic
  model's feature-point vertices onto the extracted points, by least squares over all
  26 points (no manual clicks).
* Fitting (eq. 3.2, 3.3): the feature-point vertices move onto the points, every other
  vertex by the thesis's weights omega, which it leaves undefined. streamface uses a
  thin-plate spline (TPS) over the feature points: it interpolates the displacements
  exactly at the points, reproduces any affine motion of the face exactly (a moved
  or scaled face moves the whole mesh the same way), and is the smoothest such
  interpolant (least bending energy), so vertices between points move smoothly and
  no region tears. z stays unchanged (frontal images).

The TPS weights depend only on the control points, so for a fixed personal neutral
model an expression frame is one matrix product: `ExpressionFitter`.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
from numba import njit

from streamface.model.face import FaceModel, LinearMuscles, Part, Sphincters


def prealign(model_xy: np.ndarray, points: np.ndarray) -> tuple[float, float, float, float]:
    """(s_x, s_y, t_x, t_y) minimising |s * model + t - points|^2 per axis (eq. 3.1).

    model_xy, points (K, 2) model units; rows with NaN are ignored.
    """
    ok = np.isfinite(points).all(axis=1) & np.isfinite(model_xy).all(axis=1)
    out = []
    for axis in (0, 1):
        x, y = model_xy[ok, axis], points[ok, axis]
        xm, ym = x.mean(), y.mean()
        s = ((x - xm) * (y - ym)).sum() / max(((x - xm) ** 2).sum(), 1e-12)
        out.append((s, ym - s * xm))
    (sx, tx), (sy, ty) = out
    return sx, sy, tx, ty


def _tps_u(r2: np.ndarray) -> np.ndarray:
    """TPS radial basis U = r^2 log r^2 (from squared distances; 0 at 0)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(r2 > 0, r2 * np.log(r2), 0.0)


def tps_inverse(controls: np.ndarray) -> np.ndarray:
    """The inverse (K + 3, K + 3) of the TPS system of controls (K, 2), for `tps_weights`."""
    k = len(controls)
    d2 = ((controls[:, None] - controls[None]) ** 2).sum(-1)
    P = np.c_[np.ones(k), controls]
    L = np.zeros((k + 3, k + 3))
    L[:k, :k] = _tps_u(d2)
    L[:k, k:] = P
    L[k:, :k] = P.T
    return np.linalg.pinv(L)


def tps_weights(controls: np.ndarray, targets: np.ndarray, inverse: np.ndarray | None = None) -> np.ndarray:
    """W (T, K) such that the TPS interpolation of control displacements D (K, 2)
    at the targets is W @ D. controls (K, 2), targets (T, 2); inverse: the controls'
    `tps_inverse`, if already known (a fit moves many point sets by one spline)."""
    k = len(controls)
    Linv = tps_inverse(controls) if inverse is None else inverse
    t2 = ((targets[:, None] - controls[None]) ** 2).sum(-1)
    B = np.c_[_tps_u(t2), np.ones(len(targets)), targets]
    return B @ Linv[:, :k]


@njit(cache=True)
def apply_tps(W, base, disp, out):
    """out[:, :2] = base[:, :2] + W @ disp; out[:, 2] = base[:, 2] (z unchanged).

    W (N, K), base and out (N, 3), disp (K, 2)."""
    n, k = W.shape
    for i in range(n):
        sx = 0.0
        sy = 0.0
        for j in range(k):
            sx += W[i, j] * disp[j, 0]
            sy += W[i, j] * disp[j, 1]
        out[i, 0] = base[i, 0] + sx
        out[i, 1] = base[i, 1] + sy
        out[i, 2] = base[i, 2]


def _move(xy: np.ndarray, controls: np.ndarray, disp: np.ndarray, inverse: np.ndarray | None = None) -> np.ndarray:
    return xy + tps_weights(controls, xy, inverse) @ disp


#: How far a personal model's muscles move its skin (`FaceModel.reach`, read by
#: `Deformer`): "eye", the generic model's displacements as they are, in eye distances
#: (the normalised faces' unit), so a unit of a channel moves every face's brows,
#: corners and lips as far relative to its own eye distance; "prealign", scaled by the
#: pre-alignment (s_x, s_y) as before. Why: s_y is the least-squares vertical scale of
#: all 26 points, set mostly by how far the nose and mouth lie below the eyes (0.79 on
#: the astronaut, 0.96 on franck's video, 1.09 on swiz3n), and it scaled every
#: channel's vertical reach with it, the brows' too; a source and a target of
#: different proportions then moved by s_y(target) / s_y(source) of each other
#: (franck -> astronaut 0.82: its brows and opening drawn 18% short). The eye
#: sphincters keep their fit to the personal lids either way (`Deformer._fit_lids`).
REACHES = ("eye", "prealign")
REACH = "eye"


def fit_neutral(generic: FaceModel, points: np.ndarray, reach: str | None = None) -> FaceModel:
    """See `_fit_neutral`; a personal model given as `generic` is refitted from its
    generic. reach: "eye" or "prealign" (`REACHES`; None: `REACH` as it is at the call,
    so a comparison can set the module's for every model a run fits)."""
    reach = REACH if reach is None else reach
    if reach not in REACHES:
        raise ValueError(f"reach must be one of {REACHES}, got {reach!r}")
    if generic.generic is not None:
        generic = generic.generic
    return replace(_fit_neutral(generic, points), reach=reach)


def _fit_neutral(generic: FaceModel, points: np.ndarray) -> FaceModel:
    """The personal neutral model A' from a neutral frame's normalised points (26, 2).

    Missing points (NaN) keep the pre-aligned generic position. The muscles' ends,
    the sphincters' centres and the parts move with the skin; ellipse axes and muscle
    radii scale with the pre-alignment. The muscles' action on the personal model is
    the generic model's, carried over (see `Deformer`): each vertex keeps its muscle
    and its weight r cos(alpha), so a feature point that the fit moves a little
    outside its muscle's sector still moves with it.
    """
    fp = generic.feature_points
    sx, sy, tx, ty = prealign(generic.vertices[fp, :2], points)
    v = generic.vertices.copy()
    v[:, 0] = sx * v[:, 0] + tx
    v[:, 1] = sy * v[:, 1] + ty
    ctrl = v[fp, :2]
    disp = np.where(np.isfinite(points), points - ctrl, 0.0)
    inverse = tps_inverse(ctrl)
    W = tps_weights(ctrl, v[:, :2], inverse)
    out = np.empty_like(v)
    apply_tps(W, v, disp, out)

    def moved(xy):
        pre = np.c_[sx * xy[:, 0] + tx, sy * xy[:, 1] + ty]
        return _move(pre, ctrl, disp, inverse)

    lm = generic.linear
    s_mean = 0.5 * (abs(sx) + abs(sy))
    fixed = np.c_[moved(lm.fixed[:, :2]), lm.fixed[:, 2]]
    skin = np.c_[moved(lm.skin[:, :2]), lm.skin[:, 2]]
    linear = LinearMuscles(fixed, skin, lm.beta, lm.r1 * s_mean, lm.r2 * s_mean, lm.scale * s_mean)
    sp = generic.sphincters
    scale3 = np.array([abs(sx), abs(sy), abs(sy)])
    sphincters = Sphincters(moved(sp.centre), sp.slope * abs(sy) / abs(sx), sp.inner * scale3,
                            sp.outer * scale3, sp.vertical_gain * abs(sy), sp.radial_gain * s_mean)
    parts = {name: Part(np.c_[moved(p.vertices[:, :2]), p.vertices[:, 2]], p.triangles, p.colors)
             for name, p in generic.parts.items()}
    return replace(generic, vertices=out, linear=linear, sphincters=sphincters, parts=parts,
                   source=f"{generic.source} fitted", generic=generic, prealign=(float(sx), float(sy)))


class ExpressionFitter:
    """The personal expression model a' of each frame from the personal neutral A' (eq. 3.3).

    fit(points) -> vertices (N, 3): the neutral's vertices moved by the TPS of the
    feature-point displacements points - F.P.(neutral); missing points count as unmoved.
    """

    def __init__(self, neutral: FaceModel):
        self.neutral = neutral
        self._base = np.ascontiguousarray(neutral.vertices, np.float64)
        self._ctrl = self._base[neutral.feature_points, :2].copy()
        self._W = np.ascontiguousarray(tps_weights(self._ctrl, self._base[:, :2]))
        self._disp = np.zeros_like(self._ctrl)
        self._rows_fit: tuple | None = None       # fit_rows's rows and their spline weights

    def fit(self, points: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """The personal expression model of one frame.

        Parameters
        ----------
        points : ndarray, shape (26, 2)
            The frame's normalised feature points (model units); NaN = missing (unmoved).
        out : ndarray, shape (N, 3), optional
            Where to write the vertices.

        Returns
        -------
        ndarray, shape (N, 3)
            The neutral's vertices moved by the thin-plate spline of the displacements.
        """
        out = np.empty_like(self._base) if out is None else out
        self._set_displacements(points)
        apply_tps(self._W, self._base, self._disp, out)
        return out

    def _set_displacements(self, points: np.ndarray) -> None:
        """The control points' displacements to `points` into the kept buffer (a missing
        point's, NaN, as 0: it stays where the neutral has it)."""
        d = points - self._ctrl
        np.copyto(self._disp, np.where(np.isfinite(d), d, 0.0))

    def fit_rows(self, points: np.ndarray, rows: np.ndarray, out: np.ndarray) -> np.ndarray:
        """`fit` for the vertex rows `rows` (R,) int of `out` (N, 3) only, the others
        left as they are: each row's numbers are `fit`'s (the spline's sum of each row
        is taken alone, in the same order). A solve that reads a few vertices need not
        move all of them. Returns out."""
        cached = self._rows_fit
        if cached is None or cached[0] is not rows:
            cached = self._rows_fit = (rows, np.ascontiguousarray(self._W[rows]),
                                       np.ascontiguousarray(self._base[rows]), np.empty((len(rows), 3)))
        _, w_rows, base_rows, buf = cached
        self._set_displacements(points)
        apply_tps(w_rows, base_rows, self._disp, buf)
        out[rows] = buf
        return out
