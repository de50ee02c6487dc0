"""Head pose from the tracked points and the subject's 3-D face shape.

    cam = Camera.for_frame(360, 288)                       # focal length = image width
    est = PoseEstimator(model_points, cam)                 # (26, 3) model units
    pose = est.estimate(points)                            # (26, 2) pixels -> HeadPose | None
    rel = pose.relative_to(neutral_pose)                   # the head's motion since calibration
    q = frontalise(points, pose, model_points, cam)        # (26, 2) model units, pose undone

Conventions (as the model's, see `streamface.model.face`): x toward the subject's
left (image right), y up, z toward the viewer; unit = the outer-eye-corner distance;
origin = the midpoint of the outer eye corners. A `HeadPose` maps model points into
the camera's space expressed in those same axes (x right, y up, z toward the
viewer, so a head in front of the camera has a negative z):

    X_camera = rotation @ X_model + translation

Euler angles (degrees) decompose a rotation as R = Rz(roll) Ry(yaw) Rx(pitch), all
right-handed about the model's axes: yaw > 0 turns the face toward the image's right
(the subject's left), pitch > 0 tilts it down (a nod), roll > 0 tilts the head
counter-clockwise in the image (the subject's left eye goes up).

The pose is found from the points that expressions hardly move (`POSE_POINTS`) as
the least reprojection error (a perspective-n-point problem; each point's sideways
error Cauchy-weighted, `ROBUST_SCALE`, so one misplaced point cannot swing the head) by Gauss-Newton
(`_pose_kernels.refine_pose`, numba): from the head facing the camera on a first
frame, from the previous frame's pose after it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from streamface.points import POINT_INDEX
from streamface.solve._pose_kernels import all_finite, found_rows, refine_pose
from streamface.solve.corner_guard import CORNER_GUARD, Guard, guard_for, span_ratio
from streamface.solve.eye_roll import EyeLineRoll
from streamface.solve.unrotate import frontalise

#: Points the pose is solved from: the eye corners and nostrils, rigid on the skull,
#: the mouth corners (measured on franck against the observer: with them the yaw's
#: slope rises from 0.63 to 0.92 at the same r), and the brows across only (their
#: height is expression; `POINT_WEIGHTS`).
BROWS = tuple(POINT_INDEX[f"brow_{s}_{p}"] for s in "rl" for p in ("inner", "mid", "outer"))
POSE_POINTS: tuple[int, ...] = tuple(POINT_INDEX[n] for n in (
    "eye_r_outer", "eye_r_inner", "eye_l_inner", "eye_l_outer", "nostril_r", "nostril_l",
    "mouth_r_corner", "mouth_l_corner")) + BROWS
#: Per point, the weights of its x and y errors in the pose solve (points not named: 1, 1).
#: The outer eye corners and the nostrils carry the pose: alone, each nostril's x (in
#: eye distances from the eye midpoint) follows the observer's yaw with r 0.82-0.94 on
#: franck, cap12 and cap13, the inner eye corners' 0.31-0.62 (found less well than the
#: reference's, 0.57-0.80) and the mouth corners' 0.06-0.70 (a smile moves them), so
#: those two pairs count 0.3. The brows' x is where the tracker's template puts it,
#: not measured (a quarter), their y not at all (a raised brow is no nod). Against the
#: observer, r yaw / pitch / roll: franck 0.85 / 0.88 / 0.98 -> 0.88 / 0.90 / 0.99,
#: cap12 0.82 / 0.80 / 0.79 -> 0.84 / 0.81 / 0.79, cap13 0.93 / 0.82 / 0.88 -> 0.95 /
#: 0.85 / 0.93 (brows 0.5, the rest 1 before).
MINOR_POINTS = tuple(POINT_INDEX[n] for n in ("eye_r_inner", "eye_l_inner", "mouth_r_corner", "mouth_l_corner"))
POINT_WEIGHTS: dict[int, tuple[float, float]] = {**{i: (0.25, 0.0) for i in BROWS},
                                                 **{i: (0.3, 0.3) for i in MINOR_POINTS}}
#: The generic model's depth is shallow at the feature points (the nostrils 0.135 eye
#: distances in front of the outer eye corners; about 0.3 in people): the pose is
#: solved with its z times this (franck against the observer, yaw r 0.38 -> 0.74 and
#: pitch r 0.21 -> 0.78 from 1 to 2; 3 gives no more), and the target is turned with it.
POSE_RELIEF = 2.0
#: ... and with the nostrils this much further forward (eye distances): the generic
#: nose is flat there (nostrils at the cheeks' depth); with it the pitch's slope on
#: franck falls from 1.69 to 1.23 and on cap12 from 1.32 to 0.95, yaw r 0.82 -> 0.84
#: and 0.63 -> 0.72.
NOSTRIL_FORWARD = 0.15
#: The brows keep the generic depth (not doubled: deeper, they shrink the yaw further).
BROW_RELIEF = 1.0
#: The pose points' depth (eye distances in front of the outer eye corners' midpoint),
#: measured: the reference tracker's 3-D landmarks (MediaPipe's face mesh, `z` in the
#: units of `x`) of the neutral frames of franck and of the webcam subject (cap12,
#: cap13), mirrored pairs averaged, the two subjects averaged (they differ by 0.03 at
#: most, the mouth corners 0.09). Against the generic model's doubled depth
#: (`POSE_RELIEF`, `NOSTRIL_FORWARD`) the inner eye corners are 0.064 in front of the
#: outer ones, not level, and the nostrils 0.28 deep, not 0.42: too deep, they read a
#: turn short (yaw slope against the observer 0.72 with the reference's own 2-D points,
#: 1.02 with these; the third subject measured on the other one only).
POSE_DEPTH: dict[str, float] = {
    "eye_r_outer": 0.0, "eye_l_outer": 0.0, "eye_r_inner": 0.064, "eye_l_inner": 0.064,
    "nostril_r": 0.276, "nostril_l": 0.276, "mouth_r_corner": 0.165, "mouth_l_corner": 0.165,
    "brow_r_inner": 0.24, "brow_l_inner": 0.24, "brow_r_mid": 0.15, "brow_l_mid": 0.15,
    "brow_r_outer": 0.01, "brow_l_outer": 0.01,
}
#: What the nostril finder tracks (the dark openings' centre, `vision.parts`) rises and
#: falls with a nod more than the alar base does: 0.0037 eye distances per degree of
#: pitch beyond it (median of both nostrils on franck, cap12 and cap13: 3.1-4.4 x 1e-3,
#: against the reference tracker's alar points), as a point 0.21 deeper would; across
#: it follows a turn as the alar base does (0.2-1.5 x 1e-3 per degree). So the nostrils'
#: height is solved at their depth plus this (`PoseEstimator`'s nod_depth).
NOSTRIL_NOD_DEPTH = 0.21
#: The pose's 3-D model: "measured" (`POSE_DEPTH`, `NOSTRIL_NOD_DEPTH`) or "generic" (the
#: generic model's depth times `POSE_RELIEF`, the nostrils `NOSTRIL_FORWARD` forward, as before).
POSE_MODELS = ("measured", "generic")
#: Weight of the pull toward the neutral's turn and nod, per squared eye distance in
#: pixels (so the same at any face size): a flat face's pose from a few noisy points has
#: a second, flipped solution and slides between them; this keeps it on the near one.
PRIOR_WEIGHT = 0.01
#: The scale (eye distances) of the pose solve's Cauchy weighting of each point's
#: error across (`_pose_kernels.refine_pose`'s robust; 0: plain least squares): a
#: point found this far to one side of where the others' pose puts it counts half (a
#: lone nostril blob between the two, a one-sided smile's corner, a misplaced eye
#: corner swung franck's and cap12's yaw 10-40 degrees over 15-frame runs). Heights
#: stay plain: weighted so too, the mouth and inner eye corners' heights that carry a
#: large nod counted less (cap13's pitch r 0.89 -> 0.85). Scale 0.02 / 0.03 / 0.04 /
#: 0.06: cap12's yaw r 0.81 -> 0.90 / 0.88 / 0.84 / 0.78 (see docs/pose.md).
ROBUST_SCALE = 0.03

# model axes (y up, z toward the viewer) <-> OpenCV's camera axes (y down, z forward)
_FLIP = np.diag([1.0, -1.0, -1.0])


@dataclass(frozen=True)
class Camera:
    """A pinhole camera: focal length and principal point, pixels."""
    focal: float
    cx: float
    cy: float

    @staticmethod
    def for_frame(width: int, height: int, focal: float | None = None) -> "Camera":
        """The camera of a width x height frame; focal length = the width unless given."""
        return Camera(float(focal or width), width / 2.0, height / 2.0)

    def matrix(self) -> np.ndarray:
        """The 3x3 intrinsic matrix K."""
        return np.array([[self.focal, 0.0, self.cx], [0.0, self.focal, self.cy], [0.0, 0.0, 1.0]])

    def project(self, points: np.ndarray) -> np.ndarray:
        """Camera-space points (K, 3), model axes (z toward the viewer) -> pixels (K, 2)."""
        p = np.asarray(points, float)
        z = -p[:, 2]
        return np.c_[self.cx + self.focal * p[:, 0] / z, self.cy - self.focal * p[:, 1] / z]


@dataclass(frozen=True)
class HeadPose:
    """rotation (3, 3) and translation (3,) model units, model axes: X_cam = R X + t."""
    rotation: np.ndarray
    translation: np.ndarray

    def relative_to(self, reference: "HeadPose") -> "HeadPose":
        """The motion from `reference` to this pose: R = R_self R_ref^T, t = t_self - t_ref."""
        return HeadPose(self.rotation @ reference.rotation.T, self.translation - reference.translation)

    def euler_deg(self) -> np.ndarray:
        """(yaw, pitch, roll) degrees, see the module's conventions."""
        return euler_deg(self.rotation)

    @cached_property
    def seen(self) -> "HeadPose":
        """The pose with its rotation as seen along the line of sight: a head off the
        camera's axis that faces the camera is seen frontal, as a viewer (and a 2-D
        tracker) sees it, and as a photo target, drawn without perspective, shows it.
        (On franck against the observer: yaw r 0.74 -> 0.82, pitch 0.80 -> 0.85.)"""
        x, y, z = self.translation.tolist()
        yaw, pitch = math.atan2(x, -z), math.atan2(-y, math.hypot(x, z))
        cy, sy, cp, sp = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch)
        # the line of sight's rotation Ry(-yaw) Rx(-pitch), transposed: Rx(pitch) Ry(yaw)
        ray_t = np.array([[cy, 0.0, sy], [sp * sy, cp, -sp * cy], [-cp * sy, sp, cp * cy]])
        return HeadPose(ray_t @ self.rotation, self.translation)

    def apply(self, points: np.ndarray) -> np.ndarray:
        """Model points (K, 3) -> camera space (K, 3)."""
        return np.asarray(points, float) @ self.rotation.T + self.translation


IDENTITY = HeadPose(np.eye(3), np.zeros(3))


def rotation_from_euler(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """R = Rz(roll) Ry(yaw) Rx(pitch) from degrees (3, 3)."""
    y, p, r = np.radians([yaw, pitch, roll])
    rx = np.array([[1, 0, 0], [0, np.cos(p), -np.sin(p)], [0, np.sin(p), np.cos(p)]])
    ry = np.array([[np.cos(y), 0, np.sin(y)], [0, 1, 0], [-np.sin(y), 0, np.cos(y)]])
    rz = np.array([[np.cos(r), -np.sin(r), 0], [np.sin(r), np.cos(r), 0], [0, 0, 1]])
    return rz @ ry @ rx


def euler_deg(rotation: np.ndarray) -> np.ndarray:
    """(yaw, pitch, roll) degrees of R = Rz(roll) Ry(yaw) Rx(pitch)."""
    R = np.asarray(rotation, float)
    s = -R[2, 0]                    # np.clip's value (NaN kept), without its wrapper's cost
    s = -1.0 if s < -1.0 else 1.0 if s > 1.0 else s
    return np.degrees([np.arcsin(s), np.arctan2(R[2, 1], R[2, 2]), np.arctan2(R[1, 0], R[0, 0])])


class PoseEstimator:
    """The head pose of each frame from its points and a fixed 3-D model of the face."""

    def __init__(self, model_points: np.ndarray, camera: Camera, use: tuple[int, ...] = POSE_POINTS,
                 nod_depth: dict[int, float] | None = None, corner_guard: Guard = CORNER_GUARD):
        """model_points (26, 3) model units: the subject's feature points in 3-D (x, y of
        the personal neutral model, z of the generic model); use: which points to solve
        from (each coordinate weighted by `POINT_WEIGHTS`, else 1); nod_depth: per point,
        the depth its height is solved with where that differs from its z (see
        `NOSTRIL_NOD_DEPTH`; None: none); corner_guard: `solve.corner_guard`'s (None: off)."""
        self.camera = camera
        model = np.asarray(model_points, float)
        rows, obj, weight = [], [], []
        for i in (int(i) for i in use):
            wx, wy = POINT_WEIGHTS.get(i, (1.0, 1.0))
            if nod_depth and i in nod_depth:
                # across and up at two depths: two rows, one for each coordinate
                rows += [i, i]
                obj += [model[i], (model[i, 0], model[i, 1], nod_depth[i])]
                weight += [(wx, 0.0), (0.0, wy)]
            else:
                rows.append(i)
                obj.append(model[i])
                weight.append((wx, wy))
        self.use = np.asarray(rows, int)
        self._first = np.r_[True, self.use[1:] != self.use[:-1]]   # a point's first row (a nostril has two)
        self._weight = np.array(weight, float)
        self._obj = np.ascontiguousarray(np.array(obj, float))
        self._rest = self._obj.copy()             # the model's points before `set_offsets`
        self.guard = guard_for(model, self.use, self._weight, corner_guard)
        # `estimate`'s rows of the points found (obj, img, weight), reused each frame
        self._rows = (np.empty_like(self._obj), np.empty((len(rows), 2)), np.empty_like(self._weight))
        self._K = camera.matrix()
        self.reset()                               # _R, _t: the previous frame's pose, OpenCV axes
        self.iterations = 3
        #: The rotation the turn and nod are drawn toward (OpenCV axes; None: facing
        #: the camera), and how hard: PRIOR_WEIGHT per squared eye distance in pixels.
        self.prior_rotation: np.ndarray | None = None
        self.prior_weight = PRIOR_WEIGHT
        #: The Cauchy scale of a point's error, model units (`ROBUST_SCALE`; 0: plain least squares).
        self.robust_scale = ROBUST_SCALE
        self.max_rms_px = 0.1 * camera.focal

    def _prior(self, t: np.ndarray) -> tuple[np.ndarray, float]:
        """The prior rotation and its weight (pixels^2 per radian^2) at distance t[2]."""
        prior = self.prior_rotation if self.prior_rotation is not None else _FLIP
        px_per_unit = self.camera.focal / max(float(t[2]), 1e-9)
        return prior, self.prior_weight * px_per_unit ** 2

    def reset(self) -> None:
        """Forget the previous frame's pose (the next one is solved from scratch)."""
        self._R = self._t = None

    def set_offsets(self, offsets: np.ndarray | None) -> None:
        """Move the model's points across and up by offsets (26, 2) model units (NaN
        rows: 0) for the next solves, e.g. where the face's expression has taken them;
        None: back to the model's own."""
        self._obj[:, :2] = self._rest[:, :2]
        if offsets is not None:
            d = np.asarray(offsets, float)[self.use]
            self._obj[:, :2] += np.where(np.isfinite(d), d, 0.0)

    def estimate(self, points: np.ndarray) -> HeadPose | None:
        """The pose of points (26, 2) pixels, or None when fewer than 4 pose points
        are found or the solution is implausible (behind the camera, far off the points)."""
        weight = self._weight if self.guard is None else self.guard.weights(points)
        k, found = found_rows(np.asarray(points, float), self.use, self._first, self._obj, weight, *self._rows)
        if found < 4:                                              # fewer than 4 points found
            self.reset()
            return None
        obj, img, w = self._rows[0][:k], self._rows[1][:k], self._rows[2][:k]
        iterations = self.iterations
        if self._R is None:
            self._R, self._t = facing_pose(obj, img, self.camera)
            iterations = 4 * self.iterations
        R, t = self._R.copy(), self._t.copy()
        c = self.camera
        prior, weight = self._prior(t)
        robust = self.robust_scale * c.focal / max(float(t[2]), 1e-9)
        rms = refine_pose(obj, img, w, c.focal, c.cx, c.cy, R, t, iterations, 1e-9, prior, weight, robust)
        if not (all_finite(R, t) and t[2] > 0 and rms < self.max_rms_px):
            self.reset()
            return None
        self._R, self._t = R, t
        return HeadPose(_FLIP @ R, _FLIP @ t)


def facing_pose(obj: np.ndarray, img: np.ndarray, camera: Camera) -> tuple[np.ndarray, np.ndarray]:
    """A first guess (R, t), OpenCV's axes, for points obj (K, 3) seen at img (K, 2):
    the head facing the camera, its roll, distance and place from the 2-D similarity
    of the model's x, y onto the image (so the refinement starts on the right side of
    the near-planar face's two-fold ambiguity)."""
    a = obj[:, :2] - obj[:, :2].mean(axis=0)
    b = np.c_[img[:, 0], -img[:, 1]]
    b = b - b.mean(axis=0)
    num = (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]).sum()
    den = (a * b).sum()
    roll = np.arctan2(num, den)
    s = np.hypot(num, den) / max((a ** 2).sum(), 1e-12)            # pixels per model unit
    z = camera.focal / max(s, 1e-9)
    c, sn = np.cos(roll), np.sin(roll)
    R = _FLIP @ np.array([[c, -sn, 0.0], [sn, c, 0.0], [0.0, 0.0, 1.0]])
    centre = img.mean(axis=0)                                       # the image of the points' mean
    mean_cam = np.array([(centre[0] - camera.cx) * z / camera.focal, (centre[1] - camera.cy) * z / camera.focal, z])
    t = mean_cam - R @ obj.mean(axis=0)
    return R, t


class HeadTracker:
    """The head pose of a subject relative to a neutral (calibration) frame, and the
    frame's points with that pose undone.

    The subject's 3-D points are the neutral frame's normalised points (§4.3) with the
    generic model's depth; the neutral's own pose is solved once, and the neutral's
    points frontalised with it become the model's x, y, so a frame identical to the
    neutral frontalises exactly onto the model.
    """

    def __init__(self, neutral_points: np.ndarray, depth: np.ndarray, camera: Camera,
                 pose_depth: np.ndarray | None = None, nod_depth: dict[int, float] | None = None,
                 corner_guard: Guard = CORNER_GUARD):
        """neutral_points (26, 2) pixels; depth (26,) model units (z of the feature
        points, what the points are frontalised at); camera: of the frames; pose_depth
        (26,) model units: the z the pose is solved with (None: depth); nod_depth: see
        `PoseEstimator`, and corner_guard. Raises DegenerateFrame without eye corners, ValueError if the
        neutral's pose cannot be solved."""
        from streamface.solve.normalize import normalize_points

        self.camera = camera
        self._pose_depth = np.asarray(depth if pose_depth is None else pose_depth, float)
        self._options = (nod_depth, corner_guard and (*corner_guard[:2], span_ratio(neutral_points)))  # the neutral's
        model = np.c_[normalize_points(neutral_points), depth]
        known = np.isfinite(model).all(axis=1)
        model[~known, :2] = 0.0
        # a point the neutral lacks has no place on the model: never solved from
        self.use = tuple(i for i in POSE_POINTS if known[i])
        self.estimator = self._estimator(model)
        neutral = self.estimator.estimate(neutral_points)
        if neutral is None:
            raise ValueError("the neutral frame's head pose could not be solved")
        front = frontalise(neutral_points, neutral, model, camera)
        model[:, :2] = np.where(np.isfinite(front), front, model[:, :2])
        self.model_points = model
        self.estimator = self._estimator(model)
        self.neutral = self.estimator.estimate(neutral_points)
        for _ in range(8):        # drawn toward the neutral: its pose, the fixed point of that pull
            self.estimator.prior_rotation = _FLIP @ self.neutral.rotation
            self.neutral = self.estimator.estimate(neutral_points)
        self.motion_estimator = self._estimator(model)         # `estimate_motion`'s
        self.motion_estimator.prior_rotation = self.estimator.prior_rotation
        self.eye_roll = True                                    # see `estimate`
        self._rolls = (EyeLineRoll(model), EyeLineRoll(model))  # the solve's, the drawn pose's

    def _estimator(self, model: np.ndarray) -> PoseEstimator:
        """The pose solver of the model's x, y at the pose's depth."""
        return PoseEstimator(np.c_[model[:, :2], self._pose_depth], self.camera, self.use, *self._options)

    def estimate(self, points: np.ndarray) -> HeadPose | None:
        """The frame's absolute pose (see `PoseEstimator.estimate`), its roll fused with
        the eye line's (`solve.eye_roll`; `eye_roll` False: the solve's alone)."""
        return self._rolled(self.estimator.estimate(points), points, self._rolls[0])

    def estimate_motion(self, points: np.ndarray) -> HeadPose | None:
        """`estimate` of a frame's unfiltered points (26, 2) pixels by a second estimator (its
        own previous frame): the drawn head's pose (the points' filter lags, `temporal.head_motion`)."""
        return self._rolled(self.motion_estimator.estimate(points), points, self._rolls[1])

    def _rolled(self, pose: HeadPose | None, points: np.ndarray, roll: EyeLineRoll) -> HeadPose | None:
        if pose is None or not self.eye_roll:
            roll.reset()
            return pose
        return HeadPose(roll.correct(pose.rotation, pose.translation, points), pose.translation)

    def set_offsets(self, offsets: np.ndarray | None) -> None:
        """Both estimators' `PoseEstimator.set_offsets`."""
        self.estimator.set_offsets(offsets)
        self.motion_estimator.set_offsets(offsets)

    def frontalise(self, points: np.ndarray, pose: HeadPose) -> np.ndarray:
        """The frame's points (26, 2) in the head's frame, model units."""
        return frontalise(points, pose, self.model_points, self.camera)


def head_tracker(neutral_points: np.ndarray, generic, frame_size: tuple[int, int] | None,
                 focal: float | None = None, relief: float = POSE_RELIEF,
                 pose_model: str = "measured", corner_guard: Guard = CORNER_GUARD) -> HeadTracker | None:
    """The HeadTracker of a subject (neutral points (26, 2) pixels, frontalised at the
    generic `FaceModel`'s depth times `relief`, the pose solved on `pose_model`'s
    depth, see `POSE_MODELS`; corner_guard: `PoseEstimator`'s) in frames of frame_size
    (width, height) seen with a focal length `focal` pixels (default: the width), or
    None without a frame size or when the neutral's pose cannot be solved."""
    if pose_model not in POSE_MODELS:
        raise ValueError(f"pose_model must be one of {POSE_MODELS}, got {pose_model!r}")
    if frame_size is None:
        return None
    z = generic.vertices[generic.feature_points, 2] * relief
    z[[POINT_INDEX["nostril_r"], POINT_INDEX["nostril_l"]]] += NOSTRIL_FORWARD
    z[list(BROWS)] *= BROW_RELIEF / relief
    pose_z, nod = z, None
    if pose_model == "measured":
        pose_z = z.copy()
        for name, depth in POSE_DEPTH.items():
            pose_z[POINT_INDEX[name]] = depth
        nod = {POINT_INDEX[n]: POSE_DEPTH[n] + NOSTRIL_NOD_DEPTH for n in ("nostril_r", "nostril_l")}
    try:
        return HeadTracker(neutral_points, z, Camera.for_frame(*frame_size, focal), pose_z, nod, corner_guard)
    except ValueError:            # DegenerateFrame included
        return None
