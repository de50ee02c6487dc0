"""Folds of the deformed skin smoothed out before it is drawn.

The muscles move the skin vertex by vertex: where a strong pull (the angular
depressors on the mouth's corners, the lower lip's rows carried down with them,
`render.lip_carry`) moves a vertex past its neighbours, the skin's triangles there turn
over. On a photo target a fold draws the photo twice and squeezed (dark specks beside
the lower lip): franck's clip onto the astronaut had a median of 12 skin triangles
folded per frame (every 10th frame: p90 22, max 36), most between the lower lip's outer
row and the skin below it and on the cheeks. Here each
vertex of a folded triangle (but the model's feature points, which the muscles place
and the observer measures) takes the mean displacement of its neighbours, a few
times over, until no triangle is folded: the pull is spread over the skin around it
instead of piling up. The rest of the skin is not touched.

    unfold = Unfold(model)
    unfold.apply(deformed)                # (N, 3) in place, each frame after the deformation
"""
from __future__ import annotations

import numpy as np

from streamface.model.face import FaceModel
from streamface.render import _unfold_kernels as K

#: At most this many smoothing passes per frame (each over the folded triangles' vertices).
PASSES = 6


class Unfold:
    """Smooths a model's folded skin triangles out (see the module's docstring).

    Parameters
    ----------
    model : FaceModel
        The model drawn, at rest: its skin triangles' orientation at rest is unfolded.
    passes : int
        At most this many smoothing passes per frame (`PASSES`).
    """

    def __init__(self, model: FaceModel, passes: int = PASSES):
        self.passes = int(passes)
        self._rest = np.asarray(model.vertices, float).copy()
        self._tris = np.asarray(model.triangles, np.int64)
        self._sign = np.sign(self._areas(self._rest))
        n = len(self._rest)
        edges = np.r_[self._tris[:, [0, 1]], self._tris[:, [1, 2]], self._tris[:, [2, 0]]]
        edges = np.unique(np.sort(edges, axis=1), axis=0)
        edges = np.r_[edges, edges[:, ::-1]]
        degree = np.bincount(edges[:, 0], minlength=n)
        order = np.argsort(edges[:, 0], kind="stable")
        width = max(int(degree.max()), 1)
        # the neighbours of each vertex, padded with itself (weight 0)
        self._nbr = np.repeat(np.arange(n)[:, None], width, axis=1)
        slot = np.arange(len(edges)) - np.repeat(np.cumsum(degree) - degree, degree)
        self._nbr[edges[order, 0], slot] = edges[order, 1]
        self._weight = (np.arange(width)[None, :] < degree[:, None]) / np.maximum(degree, 1)[:, None]
        self._fixed = np.zeros(n, bool)
        self._fixed[np.asarray(model.feature_points)] = True
        self._fixed[degree == 0] = True
        self.last_folded = 0                    # folded triangles found on the last frame, before
        self._bad = np.empty(len(self._tris), np.int64)         # the kernels' buffers, kept across frames
        self._free = np.empty(n, np.int64)
        self._mark = np.zeros(n, bool)

    def _areas(self, v: np.ndarray) -> np.ndarray:
        x, y = v[:, 0], v[:, 1]
        a, b, c = self._tris.T
        return (x[b] - x[a]) * (y[c] - y[a]) - (x[c] - x[a]) * (y[b] - y[a])

    def folded(self, deformed: np.ndarray) -> np.ndarray:
        """The indices (K,) of the skin triangles turned over in `deformed` (N, 3), ascending."""
        return self._bad[:K.folded_triangles(deformed, self._tris, self._sign, self._bad)].copy()

    def folded_reference(self, deformed: np.ndarray) -> np.ndarray:
        """`folded` in NumPy: the kernel's oracle."""
        return np.flatnonzero(self._areas(deformed) * self._sign < 0.0)

    def apply(self, deformed: np.ndarray) -> np.ndarray:
        """Smooth the folds of `deformed` (N, 3), model units, in place; returns it."""
        n_bad = K.folded_triangles(deformed, self._tris, self._sign, self._bad)
        self.last_folded = n_bad
        for _ in range(self.passes):
            if not n_bad:
                break
            n_free = K.free_vertices(self._tris, self._bad, n_bad, self._fixed, self._mark, self._free)
            if not n_free:
                break
            self._smooth(deformed, self._free[:n_free])
            n_bad = K.folded_triangles(deformed, self._tris, self._sign, self._bad)
        return deformed

    def apply_reference(self, deformed: np.ndarray) -> np.ndarray:
        """`apply` in NumPy (`folded_reference`, np.unique): the kernels' oracle."""
        bad = self.folded_reference(deformed)
        self.last_folded = len(bad)
        for _ in range(self.passes):
            if not len(bad):
                break
            idx = np.unique(self._tris[bad])
            idx = idx[~self._fixed[idx]]
            if not len(idx):
                break
            self._smooth(deformed, idx)
            bad = self.folded_reference(deformed)
        return deformed

    def _smooth(self, deformed: np.ndarray, idx: np.ndarray) -> None:
        """One pass: vertices idx (K,) of `deformed` take their neighbours' mean displacement."""
        nbr = self._nbr[idx]
        moved = deformed[nbr] - self._rest[nbr]             # (K, width, 3): the neighbours' only
        deformed[idx] = self._rest[idx] + np.einsum("kw,kwd->kd", self._weight[idx], moved)
