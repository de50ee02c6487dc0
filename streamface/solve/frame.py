"""From one frame's feature points to muscle parameters: normalise, fit, solve.

    fs = FrameSolver(neutral_points)                 # (26, 2) pixels of the subject's neutral
    r = fs.solve(points)                             # SolveResult for a frame's (26, 2) pixels

The personal neutral model is fitted once (§3.5); each frame's points are
normalised (§4.3), the personal expression model fitted from them (eq. 3.3) and the
parameters solved. A part whose points are missing (NaN) is held at neutral and its
channels get zero confidence; a frame without both outer eye corners, or with
coinciding ones, gives neutral parameters with zero confidence; nothing raises.
"""
from __future__ import annotations

import time
from typing import Callable

import numpy as np

from streamface import params as P
from streamface.model.face import FaceModel, load_generic
from streamface.model.fitting import ExpressionFitter, fit_neutral
from streamface.points import PARTS, POINT_INDEX
from streamface.solve.brow_pitch import BROW_PITCH_S, SteadyPitch
from streamface.solve.head_size import SCALE, HeadSize
from streamface.solve.normalize import R_OUTER, DegenerateFrame, mouth_model, normalize_points
from streamface.solve.corner_guard import CORNER_GUARD, GUARD_SOLVE, Guard
from streamface.solve.pose import HeadPose, head_tracker
from streamface.solve.unrotate import unrotate
from streamface.solve.solvers import MuscleSolver, SolveResult

#: Which part's points each channel depends on.
CHANNEL_PARTS: dict[str, tuple[str, ...]] = {}
for _name in P.CHANNELS:
    if _name.startswith(("frontalis", "corrugator")):
        CHANNEL_PARTS[_name] = ("brows",)
    elif _name.startswith("orbicularis_oculi"):
        CHANNEL_PARTS[_name] = ("eyes",)
    elif _name.startswith("levator_labii_inner"):
        CHANNEL_PARTS[_name] = ("mouth", "nose")
    else:
        CHANNEL_PARTS[_name] = ("mouth",)
#: Per part: its point indices, and which channels depend on it (22,) bool.
_PART_POINTS = {part: list(idx) for part, idx in PARTS.items()}
_PART_CHANNELS = {part: np.array([part in CHANNEL_PARTS[n] for n in P.CHANNELS]) for part in PARTS}
#: Pose points that an expression moves, solved for the pose where the last frame's
#: parameters put them on the personal model (linearly), not at their neutral: the
#: mouth corners (a smile's corners no longer read as a nod). Against the observer, on
#: the fa92a9a run's points (r yaw / pitch / roll): cap12 0.831 / 0.814 / 0.775 ->
#: 0.840 / 0.828 / 0.782, cap13 0.951 / 0.866 / 0.916 -> 0.954 / 0.868 / 0.922, franck
#: 0.894 / 0.907 / 0.983 -> 0.904 / 0.898 / 0.982. () keeps every pose point neutral.
EXPRESSION_POSE_POINTS = ("mouth_r_corner", "mouth_l_corner")


NORMALISATIONS = ("3d", "2d")
#: What the brow finder and tracker read at the outer brow points (`vision.parts`,
#: `vision.brow_tracking`) rises and falls with a nod more than the brow's tail does: its
#: height error against the reference tracker's falls 0.0023 eye distances per degree of
#: our pitch (median of both outer points on franck, cap12 and cap13: 0.6-3.0 x 1e-3 per
#: degree, five of the six 2.0-3.0; the same median without franck; the inner and middle
#: points -0.7 to +0.2 x 1e-3), as a point 0.13 nearer the camera would. So in the 3-D
#: normalisation their height is un-nodded at their depth plus this (across they keep the
#: model's depth); `FrameSolver(brow_nod_depth=0.0)` the earlier way. (pose.py's
#: NOSTRIL_NOD_DEPTH is the nostrils' same finding for the head pose.)
BROW_NOD_DEPTH = 0.13
_OUTER_BROWS = (POINT_INDEX["brow_r_outer"], POINT_INDEX["brow_l_outer"])
_BROWS = list(PARTS["brows"])
#: ... and on the side turned away from the camera more, growing with the turn, with the
#: chin up: on franck (turned 9 degrees, median) the far (left) brow's middle and outer
#: points' height error against the reference tracker's, both un-rotated by our pose,
#: moves with the nod as if they lay 0.066 and 0.086 eye distances nearer per 10 degrees
#: of turn beyond BROW_NOD_DEPTH (least squares on nod x turn; the near side's -0.02).
#: So the far side's middle and outer brow points are un-nodded this much nearer per unit
#: of the turn's sine (0.44 x sin 10 degrees = 0.076), the turn taken at most
#: `FAR_TURN_LIMIT` (per 3 degrees of turn the same fit wants 0.095, 0.095, 0.126, 0.152
#: at 3-15 degrees and 0.117 at 15-18: no more beyond 15). Measured with the chin up only
#: (franck: 4751 of 4800 frames; turned over 5 degrees and nodded down over 2: 14), so a
#: nod down is left as before (cap12's frames 570-585, a nod of 14 degrees that our pose
#: reads turned 15-19, the source 2). `FrameSolver(far_brow_nod_depth=0.0)` the earlier
#: way. Through the observer (docs/fidelity.md, "The far brow's nod"): franck's left brow
#: 0.541 -> 0.598 (self), 0.492 -> 0.553 (astronaut), 0.674 -> 0.669 (sbia1a); cap12's
#: 0.788 -> 0.782, cap13's right 0.827 -> 0.824.
FAR_BROW_NOD_DEPTH = 0.44
FAR_TURN_LIMIT = float(np.sin(np.radians(15.0)))
_FAR_BROWS = ((POINT_INDEX["brow_r_mid"], POINT_INDEX["brow_r_outer"]),      # far when turned right (yaw < 0)
              (POINT_INDEX["brow_l_mid"], POINT_INDEX["brow_l_outer"]))      # far when turned left (yaw > 0)
#: How thick a lip (its outer point's height beyond its inner one's) may be, as a share of
#: the neutral's: beyond it the outer point is taken for a finder's error and moved to
#: the bound (`lips_within_thickness`). The reference tracker's lips stay inside it on
#: every shared clip (franck, cap12, cap13, swiz3n: 1st-99th percentiles 0.51-0.80 and
#: 1.16-1.49); ours go 0.22-2.36 (franck 2409: the lower lip 2.7 times as thick, its outer
#: point on the chin's shadow, and the solve opened the mouth 0.06 further to reach it).
#: Off by default (`FrameSolver(lip_thickness=LIP_THICKNESS)` turns it on): on franck's three
#: runs it moved the rendered mouth open r +0.00..+0.01 but its slope -0.01..-0.03 and the
#: corner lift's slope -0.02 (franck-self 0.61 -> 0.59), docs/fidelity.md "Solve branch,
#: session 12".
LIP_THICKNESS = (0.5, 1.5)
_LIPS = ((POINT_INDEX["lip_upper_outer"], POINT_INDEX["lip_upper_inner"], 1.0),
         (POINT_INDEX["lip_lower_outer"], POINT_INDEX["lip_lower_inner"], -1.0))


def lips_within_thickness(q: np.ndarray, neutral: np.ndarray, bounds: tuple[float, float] = LIP_THICKNESS) -> None:
    """Each lip's outer point of normalised points q (26, 2), in place, moved up or down
    so that the lip is between bounds[0] and bounds[1] times as thick as in `neutral`
    (26, 2) (the same units); a lip not found, or not thicker than 0 at neutral, as it is."""
    for outer, inner, up in _LIPS:
        rest = up * (neutral[outer, 1] - neutral[inner, 1])
        now = up * (q[outer, 1] - q[inner, 1])
        if rest > 0 and now == now:
            q[outer, 1] = q[inner, 1] + up * min(max(now, bounds[0] * rest), bounds[1] * rest)


def un_nodded(q0: np.ndarray, rotation: np.ndarray, extra: float, far: float = 0.0) -> np.ndarray:
    """Un-rotated points q0 (26, 2) (`unrotate`'s output), in place, with the outer brows'
    height taken back as if they lay `extra` (model units) nearer the camera: the part of
    a point's image motion that the nod (rotation (3, 3)'s [1, 2]) gives the extra depth,
    undone through the same 2x2 map as `unrotate`'s (its inverse times (0, extra r12)).
    far: the same, more, on the middle and outer brow points of the side turned away,
    `far` times the turn's sine (rotation's [0, 2], at most `FAR_TURN_LIMIT`), with the
    chin up only (rotation's [1, 2] > 0; see `FAR_BROW_NOD_DEPTH`). Returns q0."""
    a, b = float(rotation[0, 0]), float(rotation[0, 1])
    det = a * float(rotation[1, 1]) - b * float(rotation[1, 0])
    if (extra == 0.0 and far == 0.0) or abs(det) < 1e-3:
        return q0
    nod = float(rotation[1, 2]) / det
    e = extra * nod
    for i in _OUTER_BROWS:                     # (scalar indexing: a fraction of a fancy index's cost)
        q0[i, 0] += b * e
        q0[i, 1] -= a * e
    turn = float(rotation[0, 2])
    if far != 0.0 and turn != 0.0 and float(rotation[1, 2]) > 0.0:          # the chin up
        e = far * min(abs(turn), FAR_TURN_LIMIT) * nod
        for i in _FAR_BROWS[turn > 0.0]:
            q0[i, 0] += b * e
            q0[i, 1] -= a * e
    return q0


def _no_face() -> SolveResult:
    """The result of a frame without a face: neutral parameters, no confidence."""
    return SolveResult(np.zeros(P.N_CHANNELS), np.zeros(P.N_CHANNELS), "vertical")


class FrameSolver:
    """One subject's frames to muscle parameters, against its neutral.

    Parameters
    ----------
    neutral_points : ndarray, shape (26, 2)
        The subject's neutral face, image pixels (`DegenerateFrame` if the outer eye
        corners are missing or coincide).
    generic : FaceModel or None
        The generic model to fit (default: the shipped one, exclusive zones).
    method : str
        "lsq" (joint bounded least squares, the mouth in its own frame), "lsq-vshift" (only
        the mouth's vertical shift taken out), "lsq-anchored" (the earlier lsq) or "thesis"
        (eq. 4.1-4.4).
    """

    def __init__(self, neutral_points: np.ndarray, generic: FaceModel | None = None,
                 method: str = "lsq", normalise: str = "3d", frame_size: tuple[int, int] | None = None,
                 focal: float | None = None, pose_neutral_points: np.ndarray | None = None,
                 expression_pose: tuple[str, ...] = EXPRESSION_POSE_POINTS, reach: str | None = None,
                 brow_nod_depth: float = BROW_NOD_DEPTH, lip_thickness: tuple[float, float] | None = None,
                 scale: str = SCALE, far_brow_nod_depth: float = FAR_BROW_NOD_DEPTH,
                 brow_pitch_s: float = BROW_PITCH_S, corner_guard: Guard = CORNER_GUARD,
                 guard_solve: bool = GUARD_SOLVE):
        """neutral_points (26, 2) image pixels of the subject's neutral face.

        frame_size (width, height) pixels: the frames' size, for the head pose (see
        `streamface.solve.pose`; None: no pose); focal: the camera's focal length
        in pixels (default: the frame width). normalise: "3d" takes each frame's
        points back into the head's own frame by its pose before fitting, so turns and
        nods are not expression; "2d" is the thesis's §4.3 (translation, roll, scale),
        also used where the pose is not known. expression_pose: the pose points taken
        where the last frame's expression put them (`EXPRESSION_POSE_POINTS`; (): none).
        reach: how the personal model's muscles reach (`fitting.REACHES`; None: `fitting.REACH`).
        brow_nod_depth: how much nearer than the model the outer brows' height is un-nodded
        in the 3-D normalisation (`BROW_NOD_DEPTH`, model units; 0: at the model's depth).
        far_brow_nod_depth: the far side's middle and outer brows' more, per unit of the
        turn's sine (`FAR_BROW_NOD_DEPTH`; 0: none). brow_pitch_s: the brows un-rotated
        with the nod low-passed at this time constant, seconds (`brow_pitch.BROW_PITCH_S`;
        0: by the frame's own nod, the way before). corner_guard: the pose solve's outer eye
        corners' x lowered as their spread shrinks (`solve.corner_guard`; None: never, as before),
        in the drawn pose's solve only unless guard_solve (`corner_guard.GUARD_SOLVE`).
        lip_thickness: the bounds of a lip's thickness over its neutral's (e.g. `LIP_THICKNESS`,
        `lips_within_thickness`); None (the default): the lips as found. scale: the unit each
        frame's points are normalised by (`head_size.SCALES`; "eyes": §4.3's outer eye corners
        alone, the earlier way)."""
        if normalise not in NORMALISATIONS:
            raise ValueError(f"normalise must be one of {NORMALISATIONS}, got {normalise!r}")
        generic = generic or load_generic()
        self.method = method
        self.brow_nod_depth = float(brow_nod_depth)
        self.far_brow_nod_depth = float(far_brow_nod_depth)
        self.brow_pitch = SteadyPitch(brow_pitch_s) if brow_pitch_s > 0 else None
        self.lip_thickness = lip_thickness
        self.neutral_points = normalize_points(neutral_points)        # raises DegenerateFrame
        # the head pose needs the neutral where the camera saw it (its own pixels)
        pose_neutral = neutral_points if pose_neutral_points is None else pose_neutral_points
        self.head = head_tracker(pose_neutral, generic, frame_size, focal, corner_guard=corner_guard)
        if self.head is not None and not guard_solve:      # the drawn pose's estimator alone
            self.head.estimator.guard = None
        self.normalise = normalise if self.head is not None else "2d"
        self.size = HeadSize(pose_neutral, scale, self.head.neutral if self.head is not None else None)
        if self.normalise == "3d":
            self._depth = self.head.model_points[:, 2] - self.head.model_points[R_OUTER, 2]
            self.neutral_points = self._unrotated(self.neutral_points, self.head.neutral.seen.rotation)
        self.neutral: FaceModel = fit_neutral(generic, self.neutral_points, reach)
        self.fitter = ExpressionFitter(self.neutral)
        self.solver = MuscleSolver(self.neutral)
        # the solver reads the feature points' and the muscle points' vertices only: the
        # fit moves those (`ExpressionFitter.fit_rows`, the same numbers), the others are not read
        self._verts = np.array(self.neutral.vertices, np.float64)
        self._read_rows = np.union1d(self.solver.observed, self.neutral.muscle_points)
        self._moved = self._expression_jacobian(expression_pose)
        self.last_fit_s = 0.0
        self.last_pose: HeadPose | None = None       # the last frame's absolute head pose
        self.last_pose_s = 0.0

    def _expression_jacobian(self, names: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """(point indices (K,), their displacement per parameter (K, 2, 22) on the
        personal model, a (26, 2) buffer of zeros for the offsets) of the named pose
        points, or None without a pose or names."""
        if self.head is None or not names:
            return None
        idx = np.array([POINT_INDEX[n] for n in names])
        J = self.solver.jacobian()[self.neutral.feature_points[idx]]
        return idx, np.ascontiguousarray(J), np.zeros((len(self.neutral_points), 2))

    def _expression_offsets(self, params: np.ndarray) -> None:
        """Set the pose model's expression offsets (model units) for the next frame."""
        if self._moved is None:
            return
        idx, J, off = self._moved
        off[idx] = J @ params                      # (the other rows stay 0)
        self.head.set_offsets(off)

    def _normalised(self, points: np.ndarray, pose_points: np.ndarray | None = None,
                    time_s: float | None = None) -> np.ndarray:
        """The frame's points in model units, by its pose (3d) or §4.3 (2d); sets last_pose.
        The brows un-rotated with the nod low-passed (`brow_pitch`) where it is on."""
        t0 = time.perf_counter()
        seen = points if pose_points is None else pose_points
        self.last_pose = self.head.estimate(seen) if self.head is not None else None
        self.last_pose_s = time.perf_counter() - t0
        q = normalize_points(points)
        if self.normalise == "3d" and self.last_pose is not None:
            self.size.apply(q, seen, self.last_pose)      # (seen: the pixels the pose is of)
            rotation = self.last_pose.seen.rotation
            out = self._unrotated(q, rotation)
            if self.brow_pitch is not None:
                steady = self.brow_pitch.rotation(rotation, time_s)
                if steady is not rotation:
                    out[_BROWS] = self._unrotated(q, steady)[_BROWS]
            return out
        return q

    def _unrotated(self, q: np.ndarray, rotation: np.ndarray) -> np.ndarray:
        """§4.3-normalised points q (26, 2) taken into the head's frame (3-D normalisation)."""
        return un_nodded(unrotate(q, rotation, self._depth), rotation, self.brow_nod_depth, self.far_brow_nod_depth)

    def missing_parts(self, q: np.ndarray) -> np.ndarray:
        """Hold each part of normalised points q (26, 2) that was not found (NaN) at
        the neutral, in place; returns the channels' confidence (22,), 0 for those parts'."""
        conf = np.ones(P.N_CHANNELS)
        found = np.isfinite(q).all(axis=1).tolist()        # each point's both coordinates
        for part, idx in _PART_POINTS.items():
            if not all(map(found.__getitem__, idx)):       # a part that was not found stays neutral
                conf[_PART_CHANNELS[part]] = 0.0
                q[idx] = self.neutral_points[idx]
        return conf

    def solve(self, points: np.ndarray | None, pose_points: np.ndarray | None = None,
              correct: Callable[[np.ndarray], np.ndarray] | None = None, time_s: float | None = None) -> SolveResult:
        """The muscle parameters of one frame.

        The time of the expression fit is kept in `last_fit_s` (seconds).

        Parameters
        ----------
        points : ndarray, shape (26, 2), or None
            The frame's feature points, image pixels; NaN = missing; None = no face.
        pose_points : ndarray, shape (26, 2), or None
            The frame's points as the camera saw them, for the head pose, where
            `points` were corrected (by the adaptive neutral); None: `points`.
        correct : callable or None
            Applied to the normalised points (26, 2), model units, the pose taken out
            where it is known, before the fit: returns the points the solver is given
            (the adaptive neutral in the head's frame,
            `NeutralCalibration.correct_head`); None: as they are.
        time_s : float or None
            The frame's time, seconds, for the brows' low-passed nod (None: 1/25 s after
            the last frame).

        Returns
        -------
        SolveResult
            params (22,) in the channel ranges, confidence (22,) in [0, 1] (0 for the
            channels of a missing part, and all of them without a face), the mouth model.
        """
        if points is None:
            return _no_face()
        try:
            q = self._normalised(points, pose_points, time_s)
        except DegenerateFrame:
            return _no_face()
        if correct is not None:
            q = correct(q)
        conf = self.missing_parts(q)
        if self.lip_thickness is not None:
            lips_within_thickness(q, self.neutral_points, self.lip_thickness)
        t0 = time.perf_counter()
        self.fitter.fit_rows(q, self._read_rows, self._verts)
        t1 = time.perf_counter()                    # the caller times the whole call
        mouth = mouth_model(self.neutral_points, q)
        r = self.solver.solve(self._verts, self.method, mouth)
        self._expression_offsets(r.params)
        self.last_fit_s = t1 - t0
        return SolveResult(r.params, conf, mouth)
