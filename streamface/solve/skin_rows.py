"""The lsq solve with rows for more vertices than the feature points (tracked skin).

    s = SkinRowsSolver(MuscleSolver(neutral), extra_vertices, weight=10.0)
    params = s.solve(expression_vertices, extra_displacement, unseen)

`MuscleSolver`'s lsq reads the 26 feature points' displacements. Here each extra
vertex adds its own two rows, against its column of the model's Jacobian, `weight`
times a feature point's, and a row not observed this frame (NaN: the flow lost the
point; `unseen`: a feature point the finders missed) weighs 0. The same bounded ridge
solve and Gauss-Newton steps on the real model (the sphincters' limits) follow, over
all the rows, weighted. The feature points' rows are read as `MuscleSolver`'s
"lsq-anchored" reads them (the mouth's height counts: the skin around it is tracked).
"""
from __future__ import annotations

import numpy as np

from streamface import params as P
from streamface.solve import _kernels as K
from streamface.solve.solvers import FD_STEP, SPHINCTERS, MuscleSolver


class SkinRowsSolver:
    """lsq over a MuscleSolver's feature points and extra vertices.

    Parameters
    ----------
    base : MuscleSolver
        The personal neutral's solver (its feature-point rows, ridge and bounds).
    extra : ndarray of int, shape (E,)
        Vertices observed besides the feature points (none of them a feature point).
    weight : float
        An extra vertex's rows' weight against a feature point's.
    """

    def __init__(self, base: MuscleSolver, extra: np.ndarray, weight: float = 1.0):
        self.base = base
        self.extra = np.asarray(extra, np.int64)
        self.weight = float(weight)
        J = base._deformer.jacobian()[:, :2, :]
        self._A = np.ascontiguousarray(np.vstack([base._A, J[self.extra].reshape(-1, P.N_CHANNELS)]))
        rows = np.concatenate([base.observed, self.extra])
        self._deformer = base._deformer.restricted(rows)          # raises if extra repeats one
        self._xy = base._xy[rows]
        self._n_feature = len(base.observed)
        self._c = np.zeros(P.N_CHANNELS)
        self._l1 = np.zeros(P.N_CHANNELS)      # no dead zone: the plain bounded ridge

    def solve(self, expression: np.ndarray, extra_displacement: np.ndarray,
              unseen: np.ndarray | None = None, refine: int = 2) -> np.ndarray:
        """Parameters (22,) of an expression model's vertices (N, 2 or 3) and the extra
        vertices' displacements (E, 2) model units (NaN rows: not observed); `unseen`:
        indices (into the 26) of feature points not observed this frame."""
        b0 = self.base
        d = np.asarray(expression)[b0.observed, :2] - b0._xy[b0.observed]
        extra = np.asarray(extra_displacement, float)
        seen = np.isfinite(extra).all(axis=1)
        fw = np.ones(self._n_feature)
        if unseen is not None and len(unseen):
            fw[np.searchsorted(b0.observed, b0.neutral.feature_points[np.asarray(unseen, int)])] = 0.0
        w = np.repeat(np.concatenate([fw, self.weight * seen]), 2)
        b = np.concatenate([d.reshape(-1), np.where(seen[:, None], extra, 0.0).reshape(-1)])
        A = self._A * w[:, None]
        G = A.T @ A + np.diag(b0._ridge)
        self._c[:] = 0.0
        K.box_ridge(np.ascontiguousarray(G), A.T @ (w * b), b0._lower, b0._upper, self._c, 200, self._l1)
        for _ in range(refine):
            self._refine(b, w)
        return P.clamp(self._c.copy())

    def _displacement(self, c: np.ndarray) -> np.ndarray:
        return (self._deformer.apply(c)[:, :2] - self._xy).reshape(-1)

    def _refine(self, b: np.ndarray, w: np.ndarray) -> None:
        """One weighted Gauss-Newton step on the real model (as `MuscleSolver`'s): the
        sphincters' columns re-measured at the estimate by central differences."""
        c, b0 = self._c, self.base
        model = self._displacement(c)
        A = self._A.copy()
        for ch in SPHINCTERS:
            lo, hi = max(c[ch] - FD_STEP, P.LOWER[ch]), min(c[ch] + FD_STEP, P.UPPER[ch])
            cp, cm = c.copy(), c.copy()
            cp[ch], cm[ch] = hi, lo
            A[:, ch] = (self._displacement(cp) - self._displacement(cm)) / (hi - lo)
        r = (b - model + A @ c) * w
        A *= w[:, None]
        G = A.T @ A + np.diag(b0._ridge)
        K.box_ridge(np.ascontiguousarray(G), A.T @ r, b0._lower, b0._upper, c, 200, self._l1)
