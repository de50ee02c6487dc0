"""Muscle parameters from a personal expression model (thesis ch. 4): the thesis's solver and lsq.

    s = MuscleSolver(personal_neutral)
    r = s.solve(expression_vertices, method="lsq" (or another of METHODS), mouth="vertical" | "radial")

* "thesis" (eq. 4.1-4.4, as published): each channel from its own muscle point's
  displacement alone; linear muscles and the radial mouth model by the magnitude (the
  sign is lost), vertical-line models (eyes, mouth opening) by the y component with
  its sign. Only the mouth model chosen by the §4.2 decision is solved.
* "lsq": all 22 channels at once, by ridge-regularised least squares over the
  displacements of the feature points (F.P.; of the brow points only their height,
  the one coordinate the extractor measures), with the channel ranges as
  bounds; it uses the model's linearity in c (eq. 2.1, 2.2), keeps signs, and fits
  both mouth models together. Two Gauss-Newton steps on the real model then account
  for the sphincters' limits (lids that have met, lips that have closed). The
  mouth's points are compared in the mouth's own frame: a shift of the whole mouth
  up, down or sideways is taken out of their rows before the solve
  (`mouth_shift_rows`), so the channels read the mouth's shape (lips apart, corners
  up or down against the lips, corner to corner), the three things the observer
  measures, not where the mouth sits under the eyes.
  A dead zone (`DEADZONE`, an L1 weight, relaxed, with a continuous onset) keeps
  the channels that noise alone would move at 0.
* "lsq-vshift": the lsq of 3670030: only the vertical shift taken out, no dead zone.
* "lsq-anchored": the earlier lsq: neither shift taken out (the mouth's place under the
  eyes counts), no dead zone.

Displacements are in model units (normalised faces, eye distance 1), x and y only.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from streamface import params as P
from streamface.model.deform import Deformer
from streamface.model.face import FaceModel
from streamface.points import POINT_INDEX, POINT_NAMES
from streamface.solve import _kernels as K
from streamface.solve._step_kernels import cached_gauss_newton_step, observed_rows, relaxed_bounds, step_constants

VERTICAL, RADIAL = P.CHANNEL_INDEX["orbicularis_oris_vertical"], P.CHANNEL_INDEX["orbicularis_oris_radial"]
SIGNED_Y = np.array([0] * P.N_LINEAR + [1, 1, 1, 0], np.int64)
SPHINCTERS = tuple(range(P.N_LINEAR, P.N_CHANNELS))
FD_STEP = 0.02
#: The lsq solve's weight of each feature point's displacement (26,): all 1 by default.
#: LIGHT_OUTER_LIPS weighs the outer lip points OUTER_LIP_WEIGHT instead: their edges
#: are the least certain of the mouth's and the vertical mouth channel moves them with
#: the inner lips, so with equal weights the solved opening follows their noise
#: (re-projected mouth open r against the extracted inner lips, franck: 0.60 -> 0.75),
#: but the observer then saw the target's mouth open less (franck -> astronaut, slope
#: 0.42 -> 0.28): our inner lips under-read the opening and the outer lips made up for
#: it. Selectable with MuscleSolver(point_weights=LIGHT_OUTER_LIPS).
OUTER_LIP_WEIGHT = 0.3
POINT_WEIGHTS = np.ones(len(POINT_NAMES))
LIGHT_OUTER_LIPS = POINT_WEIGHTS.copy()
LIGHT_OUTER_LIPS[[POINT_INDEX["lip_upper_outer"], POINT_INDEX["lip_lower_outer"]]] = OUTER_LIP_WEIGHT
METHODS = ("thesis", "lsq", "lsq-vshift", "lsq-anchored")
#: "lsq"'s dead zone: an L1 weight on each channel that moves the mouth's corners (the
#: zygomatic, the depressor, the levators and the radial pucker), in units of that
#: channel (the weight is DEADZONE times its column's energy, so a channel acting alone
#: is solved DEADZONE lower and stays 0 until it explains more than DEADZONE of its
#: range). Relaxed: the channels it keeps are then solved again without it, so an
#: expression is not read smaller, and taken at a factor rising from 0 at the dead
#: zone's edge to 1 at twice it (`_onset`: no jump of DEADZONE in one frame). Why: these
#: channels overlap (each pulls a corner; a straight lift or drop takes two of them),
#: and the least squares with a ridge alone read a face at rest as several of them
#: pulling against each other (franck at rest: a zygomatic and the same side's depressor
#: at 0.2 each, the pucker at 0.3, together moving the corners by less than the
#: extraction's noise); L1 prefers the fewest channels that explain the points. The
#: opening, the brows and the eyes have none (on the brows it cost GRID's small brow
#: motions: swiz3n's brow slopes against the solver input 0.95 -> 0.83 / 0.63). Measured
#: (docs/fidelity.md).
DEADZONE = 0.06
LASSO_CHANNELS = np.array([1.0 if n.startswith(("zygomatic", "angular_depressor", "levator", "orbicularis_oris_radial"))
                           else 0.0 for n in P.CHANNELS])
#: The brows' channels' ridge (the frontalis and the corrugator), a fraction of the
#: others'. The ridge (`ridge` times the mean column's energy) read a brow channel
#: acting alone 0.94-0.95 of its value (its column's energy is near the mean:
#: e / (e + ridge)): the re-projected brows came back at slope 0.94 against the solver's
#: own input with r 1.00, and 0.94 of their input's slope against the observer. The
#: brows' heights are measured well enough; their ridge is there only to choose among
#: the four channels that share a brow's three heights, which a tenth of it does (brow
#: slope against the input 0.99). 1.0: as before.
BROW_RIDGE = 0.1
BROW_CHANNELS = np.array([n.startswith(("frontalis", "corrugator")) for n in P.CHANNELS])
#: The lsq methods' mouth shifts taken out of the rows (`mouth_shift_rows` axes), and
#: whether the dead zone applies.
SHIFT_AXES = {"lsq": (0, 1), "lsq-vshift": (1,), "lsq-anchored": ()}
WITH_DEADZONE = {"lsq": True, "lsq-vshift": False, "lsq-anchored": False}
#: The points whose common shift (vertical, sideways) the lsq solve does not read as expression.
MOUTH_POINTS = tuple(POINT_INDEX[n] for n in ("mouth_r_corner", "mouth_l_corner", "lip_upper_outer",
                                               "lip_lower_outer", "lip_upper_inner", "lip_lower_inner"))


def mouth_shift_rows(observed: np.ndarray, feature_points: np.ndarray, w: np.ndarray,
                     axes: tuple[int, ...] = (0, 1)) -> np.ndarray:
    """The projection (2K, 2K) that takes a common shift of the mouth's points out of
    the solve's weighted rows (x, y interleaved per observed vertex), along `axes`
    (0 sideways, 1 vertical).

    Why: the model's mouth channels move the lips against the corners and against each
    other (the vertical channel drops the lower lip 4.7 times as far as it lifts the
    upper one; the zygomatic and the depressor of one side pull that corner out);
    nothing in it moves the whole mouth up, down or sideways. Real faces do, and so
    does what is left of a nod or a turn after the pose is taken out (the mouth sits in
    front of the eyes' plane): the upper lip lifted in a laugh with the teeth showing,
    or all six points 0.02 eye distances lower on a nod, were read as the mouth closing
    or opening (the lower lips outweigh the upper ones in the vertical channel's
    column); the mouth shifted sideways as one corner out and the other in (a
    zygomatic and the opposite side's depressor together, on a face at rest).
    Measured against the observer's own series of the source (re-projected on the
    personal model, `benchmarks/fidelity.py`, stage b*), the vertical shift: mouth open
    r franck 0.59 -> 0.82, cap12 0.81 -> 0.93; the sideways shift: see docs/fidelity.md.

    Parameters
    ----------
    observed : (K,) int
        The solve's observed vertices, in row order.
    feature_points : (26,) int
        The model's feature-point vertices.
    w : (2K,) float
        The rows' weights.
    axes : tuple of int
        The shifts taken out: 0 the common x of the six points, 1 their common y.

    Returns
    -------
    (2K, 2K) float
        I - sum over axes of u u', u the unit vector of the mouth points' rows of that
        axis, weighted (the vectors of the two axes are orthogonal: disjoint rows).
    """
    proj = np.eye(len(w))
    for axis in axes:
        rows = [2 * int(np.searchsorted(observed, feature_points[i])) + axis for i in MOUTH_POINTS]
        u = np.zeros(len(w))
        u[rows] = w[rows]
        norm = np.linalg.norm(u)
        if norm > 0:
            u /= norm
            proj -= np.outer(u, u)
    return proj


@dataclass(frozen=True)
class SolveResult:
    """params (22,) in the channel ranges; confidence (22,) in [0, 1]; the mouth model used."""
    params: np.ndarray
    confidence: np.ndarray
    mouth_model: str


class MuscleSolver:
    """Muscle parameters from a personal expression model, by either solver.

    Parameters
    ----------
    neutral : FaceModel
        The subject's personal neutral model.
    ridge : float
        The lsq solver's regularisation weight (toward 0, the neutral).
    """

    def __init__(self, neutral: FaceModel, ridge: float = 5e-2, point_weights: np.ndarray | None = None,
                 deadzone: float = DEADZONE, relax: bool = True, brow_ridge: float | None = None):
        """point_weights (26,): how much each feature point's displacement counts in the
        lsq solve (default `POINT_WEIGHTS`, all ones: every point alike, the thesis's
        equal footing; `LIGHT_OUTER_LIPS` lightens the outer lips). deadzone: "lsq"'s
        L1 weight per channel in units of the channel (`DEADZONE`; 0: none; the other
        lsq methods have none); relax: the channels the dead zone keeps are then solved
        without it; brow_ridge: the brows' channels' ridge, a fraction of `ridge`
        (None: `BROW_RIDGE` as it is at the call; 1.0: the same as the others')."""
        brow_ridge = BROW_RIDGE if brow_ridge is None else brow_ridge
        self.neutral = neutral
        self._xy = np.ascontiguousarray(neutral.vertices[:, :2])
        self._deformer = Deformer(neutral)
        J = self._deformer.jacobian()[:, :2, :]                          # (N, 2, 22)
        self._J = J
        mp = neutral.muscle_points
        self._mp = mp
        self._j_mp = np.ascontiguousarray(J[mp, :, np.arange(P.N_CHANNELS)])   # (22, 2)
        # the feature points only: they are what a frame shows; the muscle points of an
        # expression model are the fitting's interpolation between them, and weighing
        # them in pulled the solution away from the points (re-projected corner lift on
        # franck's reference track, exclusive zones: slope 0.42 with them, 0.52 without)
        self.observed, first = np.unique(neutral.feature_points, return_index=True)
        weights = POINT_WEIGHTS if point_weights is None else np.asarray(point_weights, float)
        # the brows' x is not measured (the extractor finds each brow point's height in a
        # fixed column of the face patch), so it does not count
        brows = neutral.feature_points[[POINT_INDEX[n] for n in POINT_NAMES if n.startswith("brow_")]]
        w = np.repeat(weights[first][:, None], 2, axis=1)
        w[np.isin(self.observed, brows), 0] = 0.0
        self._w = w.reshape(-1)                                         # (2K,) per x and y row
        A = self._w[:, None] * J[self.observed].reshape(-1, P.N_CHANNELS)   # (2K, 22)
        self._A = np.ascontiguousarray(A)
        scale = np.mean(np.einsum("ij,ij->j", A, A))
        self._ridge = ridge * scale * np.where(BROW_CHANNELS, brow_ridge, 1.0)     # (22,) per channel
        # per lsq method: (G, A, projection, L1 weights, the Gauss-Newton step's constant
        # part (pa0, g0)) of the rows with its mouth shifts taken out
        # ((P A)' b = A' P b: P is a projection; an empty (0, 0) projection is none)
        self._rows = {}
        m, n = self._A.shape
        for method, axes in SHIFT_AXES.items():
            proj = mouth_shift_rows(self.observed, neutral.feature_points, self._w, axes)
            PA = np.ascontiguousarray(proj @ A)
            G = np.ascontiguousarray(PA.T @ PA + np.diag(self._ridge))
            proj = np.ascontiguousarray(proj) if axes else np.zeros((0, 0))
            pa0, g0 = np.empty((m, n)), np.empty((n, n))
            step_constants(proj, self._A, SPHINCTERS[0], pa0, g0)
            self._rows[method] = (G, PA, proj, deadzone * WITH_DEADZONE[method] * LASSO_CHANNELS
                                  * np.einsum("ij,ij->j", PA, PA), (pa0, g0))
        self._proj, self._no_proj = self._rows["lsq"][2], self._rows["lsq-anchored"][2]
        self._observed_deformer = self._deformer.restricted(self.observed)   # refine's 18 applies
        self._observed_xy = self._xy[self.observed]
        self._verts = np.empty((len(self.observed), 3))
        self._lower = np.ascontiguousarray(P.LOWER, np.float64)
        self._upper = np.ascontiguousarray(P.UPPER, np.float64)
        self._c = np.zeros(P.N_CHANNELS)
        self._no_l1 = np.zeros(P.N_CHANNELS)
        self.relax = relax
        self._deadzone = deadzone
        self._relaxed = tuple(np.empty(P.N_CHANNELS) for _ in range(3))   # the relaxed solve's lo, hi, onset

    def jacobian(self) -> np.ndarray:
        """(N, 2, 22): each vertex's x, y displacement per unit of each parameter, model units."""
        return self._J

    def solve(self, expression: np.ndarray, method: str = "lsq", mouth: str = "vertical",
              confidence: np.ndarray | None = None, refine: int = 2) -> SolveResult:
        """Parameters of an expression model's vertices (N, 2 or 3), neutral = zero.

        `mouth` is the §4.2 decision ("vertical" or "radial"; used by the thesis solver);
        `confidence` (22,) defaults to 1 for every channel.
        """
        if method not in METHODS:
            raise ValueError(f"solver must be one of {METHODS}, got {method!r}")
        expression = np.asarray(expression)
        b = None
        if method != "thesis" and expression.dtype == np.float64 and expression.ndim == 2 \
                and expression.shape[1] >= 2 and len(expression) == len(self._xy):
            b = np.empty(2 * len(self.observed))     # the lsq rows' targets, in one kernel
            if not observed_rows(expression, self._xy, self.observed, self._w, b):
                raise ValueError("expression vertices must be finite")
        else:
            d = expression[:, :2] - self._xy
            if not np.isfinite(d).all():
                raise ValueError("expression vertices must be finite")
        conf = np.ones(P.N_CHANNELS) if confidence is None else np.asarray(confidence, float)
        out = np.zeros(P.N_CHANNELS)
        if method == "thesis":
            K.thesis_params(self._j_mp, np.ascontiguousarray(d[self._mp]), SIGNED_Y, out)
            out[RADIAL if mouth == "vertical" else VERTICAL] = 0.0
        else:
            G, A, proj, l1, constants = self._rows[method]
            b = self._w * d[self.observed].reshape(-1) if b is None else b
            self._c[:] = 0.0
            h = A.T @ b
            K.box_ridge(G, h, self._lower, self._upper, self._c, 200, l1)
            for _ in range(refine):
                self._refine(b, proj, l1, self._lower, self._upper, constants)
            # (a dead zone that kept no channel leaves nothing to relax: the same solve)
            # relaxed: the dead zone chose the channels; they are solved without it
            # (the channels it left at 0 stay there), so a real expression is not
            # read smaller by the dead zone; the bounds and `_onset` in one kernel
            lo, hi, onset = self._relaxed
            if self.relax and relaxed_bounds(self._c, l1, self._lower, self._upper, self._deadzone, lo, hi, onset):
                K.box_ridge(G, h, lo, hi, self._c, 200, self._no_l1)
                for _ in range(refine):
                    self._refine(b, proj, self._no_l1, lo, hi, constants)
                self._c *= onset
            out[:] = self._c
        return SolveResult(P.clamp(out), conf, mouth)

    def _onset(self, l1: np.ndarray) -> np.ndarray:
        """(22,) the factor each relaxed channel is taken at: a channel with a dead zone
        comes in over the first DEADZONE of its shrunk value (0 at the dead zone's edge,
        1 from twice it on; others 1), so a channel crossing the edge rises from 0
        instead of jumping to DEADZONE in one frame."""
        ramp = np.minimum(np.abs(self._c) / self._deadzone, 1.0) if self._deadzone > 0 else 1.0
        return np.where(l1 > 0.0, ramp, 1.0)

    def _observed_displacement(self, c: np.ndarray) -> np.ndarray:
        """The observed vertices' displacement (2K,) at parameters c (x, y interleaved),
        each row times its weight (the points' weights; the brows' x rows are 0)."""
        d = self._observed_deformer
        out = np.empty(2 * len(self.observed))
        K.observed_displacement(d._base, d._ev, d._ech, d._evec, d._elim, d._lower, d._upper,
                                self._observed_xy, np.ascontiguousarray(c, np.float64), self._verts, out)
        return self._w * out

    def _refine(self, b: np.ndarray, proj: np.ndarray, l1: np.ndarray, lower: np.ndarray,
                upper: np.ndarray, constants: tuple[np.ndarray, np.ndarray]) -> None:
        """One Gauss-Newton step on the real model: near their limits the sphincters'
        vertices stop (the lids meet, the lips close), so their columns of the Jacobian
        are re-measured at the current estimate by central differences (one numba
        kernel, `_step_kernels.cached_gauss_newton_step`; `_kernels.gauss_newton_step`
        and `_reference.gauss_newton_step` are its oracles). proj (2K, 2K): the rows'
        projection (`_proj`, the mouth's shift taken out, as "lsq"; `_no_proj`, (0, 0),
        none); l1 (22,): the channels' L1 weights (`box_ridge`); lower, upper (22,): the
        bounds (a channel held at 0 has both 0); constants: (pa0, g0) of
        `_step_kernels.step_constants` for this projection, kept in `_rows`."""
        d = self._observed_deformer
        cached_gauss_newton_step(d._base, d._ev, d._ech, d._evec, d._elim, lower, upper, self._observed_xy, self._w,
                                 self._A, self._ridge, b, self._c, FD_STEP, SPHINCTERS[0], 200, proj, l1, *constants)
