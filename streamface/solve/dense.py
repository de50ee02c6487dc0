"""Muscle parameters from the 26 points AND tracked skin points (denser observations).

    ds = DenseFrameSolver(neutral_points)            # (26, 2) pixels of the neutral frame
    tracker.start(neutral_frame, neutral_sim, ds.skin_image_points, ds.rigid)
    r = ds.solve(points, tracker.track(frame, sim))  # SolveResult (sim: the extractor's)

The thesis solves from the 26 feature points' displacements, each frame normalised by
its two outer eye corners (§4.3). On frames rendered from known parameters
(`benchmarks/recovery_solve.py --rendered`, obama.jpg) both are the limit: the
extracted corners move by a few pixels from frame to frame, which rescales and turns
every other point, and 26 points see 16 of the 22 channels. Here the personal neutral
model's skin vertices are followed in the image (`streamface.vision.skin`): the rigid
ones (no muscle moves them) align each frame onto the neutral frame, the others are
observed beside the feature points, each vertex's displacement against its own
column of the model's Jacobian (`skin_rows.SkinRowsSolver`). Frames are compared in the
neutral frame's normalisation (its eye corners), 2-D: a turned head is taken out by
the rigid points' similarity only.
"""
from __future__ import annotations

import numpy as np

from streamface import params as P
from streamface.model.deform import Deformer
from streamface.model.face import FaceModel
from streamface.points import N_POINTS
from streamface.solve.frame import FrameSolver
from streamface.solve.normalize import normalize_with
from streamface.solve.skin_rows import SkinRowsSolver
from streamface.solve.solvers import SolveResult
from streamface.vision.shape import eye_similarity
from streamface.vision.skin import SkinObservation, apply_affine

#: a skin vertex's rows weigh this much against a feature point's: the tracked skin
#: is the more exact observation (obama.jpg rendered, mean MAE 0.056 with 10, 0.058 with 3)
SKIN_WEIGHT = 10.0
MOVED = 1e-3          # model units per unit parameter: a vertex some channel moves
STRIDE = 1            # every STRIDE-th of the skin vertices is tracked


def skin_vertices(model: FaceModel, stride: int = STRIDE) -> tuple[np.ndarray, np.ndarray]:
    """(moved, rigid) vertex indices of a model to track: skin some channel moves, and
    skin none moves; both without the lids' and lips' rows (they part and close, the
    flow loses them), the outline (it borders the background) and the feature points."""
    J = Deformer(model).jacobian()[:, :2]
    reach = np.abs(J).max(axis=(1, 2))
    rows = [v for k, v in model.rows.items() if k.startswith(("lid", "lip_upper_inner", "lip_lower_inner")) or k == "outline"]
    skip = np.zeros(model.n_vertices, bool)
    skip[np.concatenate(rows)] = True
    skip[model.feature_points] = True
    return np.flatnonzero(~skip & (reach > MOVED))[::stride], np.flatnonzero(~skip & (reach == 0.0))[::stride]


class DenseFrameSolver:
    """A subject's frames to parameters from the 26 points and tracked skin points.

    Parameters
    ----------
    neutral_points : ndarray, shape (26, 2)
        The neutral frame's feature points, pixels.
    generic : FaceModel or None
        The generic model to fit (default: the shipped one).
    weight : float
        A skin vertex's weight against a feature point's.
    stride : int
        Track every `stride`-th skin vertex (fewer: faster, less exact).
    """

    def __init__(self, neutral_points: np.ndarray, generic: FaceModel | None = None,
                 weight: float = SKIN_WEIGHT, stride: int = STRIDE):
        self.frame = FrameSolver(neutral_points, generic, method="lsq-anchored", normalise="2d")
        neutral = self.frame.neutral
        moved, rigid = skin_vertices(neutral, stride)
        self.vertices = np.concatenate([rigid, moved])
        #: (K,) bool: which of `vertices` (and of `skin_image_points`) are rigid
        self.rigid = np.arange(len(self.vertices)) < len(rigid)
        self._neutral_px = np.asarray(neutral_points, float)
        to_image = eye_similarity(self._neutral_px)
        #: (K, 2) where the tracked vertices lie in the neutral frame, pixels
        self.skin_image_points = to_image.to_image(neutral.vertices[self.vertices, :2])
        self._moved = ~self.rigid
        self.solver = SkinRowsSolver(self.frame.solver, moved, weight)
        self._skin0 = neutral.vertices[moved, :2]

    def solve(self, points: np.ndarray | None, skin: SkinObservation | None) -> SolveResult:
        """The muscle parameters of one frame: points (26, 2) pixels (NaN = missing,
        None = no face found) and its tracked skin. A part the finders missed (or all
        of them) is left to the skin points; without an alignment (too few rigid
        points kept) the 26 points alone, as `FrameSolver` (2-D)."""
        if skin is None or skin.to_reference is None:
            return self.frame.solve(points)
        m = skin.to_reference
        pts = np.full((N_POINTS, 2), np.nan) if points is None else np.asarray(points, float)
        q = normalize_with(apply_affine(m, pts), self._neutral_px)
        unseen = np.flatnonzero(~np.isfinite(q).all(axis=1))
        fs = self.frame
        fs.missing_parts(q)
        fs.fitter.fit(q, out=fs._verts)
        tracked = normalize_with(apply_affine(m, skin.points[self._moved]), self._neutral_px)
        d = np.where(skin.ok[self._moved, None], tracked - self._skin0, np.nan)
        return SolveResult(self.solver.solve(fs._verts, d, unseen), np.ones(P.N_CHANNELS), "vertical")
