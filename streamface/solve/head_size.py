"""The face's size a frame's mouth is measured in (the unit of model units).

    size = HeadSize(neutral_pixels, "pose-mouth", neutral_pose)
    size.apply(q, points, pose)          # §4.3-normalised q (26, 2), in place

§4.3 divides by the outer eye corners' distance, so those two points' errors scale
every measure: on cap12 our outer eye distance over the reference's has sd 0.035 (as
much as the mouth width's own variation) and moves with the nod (r -0.64 with our
pitch). The head pose (`solve.pose`) is solved from all the rigid points, and its
distance from the camera says how large the head is seen: its ratio to our eye distance
follows the reference's (r 0.88 on cap12, its error sd 0.017 against 0.033). `SCALES`:

* "eyes": the outer eye corners' distance (§4.3, the earlier way; nothing changes);
* "pose": every point by the pose's size, the neutral's eye distance times how much
  nearer the head is than at the neutral (the brows then read worse: their tracker finds
  them in the patch the eye corners set, docs/extraction.md);
* "pose-mouth": the mouth's points only by the pose's size, about their own centre.

Only in the 3-D normalisation (`FrameSolver(normalise="3d")`, where the pose is taken out):
"2d" stays §4.3's.
"""
from __future__ import annotations

import math

import numpy as np

from streamface.points import PARTS, POINT_INDEX

SCALES = ("eyes", "pose", "pose-mouth")
#: The default: over the six fidelity runs (benchmarks/fidelity.py, docs/fidelity.md) the
#: observer read the width r +0.005..+0.054 on every run against "eyes", each run's mean
#: r (5) +0.000..+0.003.
SCALE = "pose-mouth"
#: The factor's limits: a pose error must not shrink or swell the mouth. Over whole clips
#: (`streamface solve`, the factor of every frame) it spans 0.75-1.05 on cap12_edit, whose
#: 48 frames under 0.9 fall where our pose reads a false turn (frames 104-114, 566-589,
#: 728-743); 0.89-1.04 on cap13_edit2, 0.78-1.06 on franck (99% of frames over 0.96), 0.97-1.03
#: on GRID's swiz3n.
FACTOR_RANGE = (0.85, 1.15)
_RO, _LO = POINT_INDEX["eye_r_outer"], POINT_INDEX["eye_l_outer"]
_M0, _M1 = min(PARTS["mouth"]), max(PARTS["mouth"]) + 1
assert tuple(PARTS["mouth"]) == tuple(range(_M0, _M1))      # (one slice: a view, no fancy index)


def _eye_distance(p: np.ndarray) -> float:
    """The outer eye corners' distance of points p (26, 2); NaN where one is missing."""
    return math.hypot(p.item(_LO, 0) - p.item(_RO, 0), p.item(_LO, 1) - p.item(_RO, 1))


def _eye_line_scale(rotation: np.ndarray) -> float:
    """How long the unit eye line of a head turned by `rotation` (3, 3) looks in the image."""
    return math.hypot(rotation.item(0, 0), rotation.item(1, 0))


class HeadSize:
    """Per frame, §4.3-normalised points taken to the chosen unit.

    Parameters
    ----------
    neutral_points : (26, 2) float
        The neutral's pixels, where the pose of `neutral_pose` was solved from.
    scale : str
        One of `SCALES`.
    neutral_pose : HeadPose or None
        The neutral's absolute pose (None: nothing changes; the 2-D normalisation).
    factor_range : (float, float)
        The factor's limits (`FACTOR_RANGE`; (0, inf): none, as before).
    """

    def __init__(self, neutral_points: np.ndarray, scale: str = SCALE, neutral_pose=None,
                 factor_range: tuple[float, float] = FACTOR_RANGE):
        if scale not in SCALES:
            raise ValueError(f"scale must be one of {SCALES}, got {scale!r}")
        self.scale, self.factor_range = scale, factor_range
        #: the neutral's eye distance unturned (pixels) times its distance from the camera
        self._unit = float("nan")
        if neutral_pose is not None:
            s = _eye_line_scale(neutral_pose.seen.rotation)
            self._unit = _eye_distance(np.asarray(neutral_points, float)) / max(s, 1e-6) \
                * -float(neutral_pose.translation[2])

    def factor(self, points: np.ndarray, pose=None) -> float:
        """Model units per §4.3 unit of a frame's points (26, 2) pixels at its absolute pose
        (a `HeadPose`): our eye distance over the one the pose's size gives; 1 where either
        is unknown, and with "eyes"."""
        if self.scale == "eyes" or pose is None or not self._unit == self._unit:   # (NaN: no neutral pose)
            return 1.0
        z = -pose.translation.item(2)
        s = _eye_line_scale(pose.seen.rotation)
        k = _eye_distance(points) * z / (s * self._unit) if z > 1e-9 and s > 1e-6 else 1.0
        return min(max(k, self.factor_range[0]), self.factor_range[1]) if k == k else 1.0

    def apply(self, q: np.ndarray, points: np.ndarray, pose=None) -> np.ndarray:
        """§4.3-normalised q (26, 2) of a frame seen at points (26, 2) pixels and pose, in
        place, in the chosen unit ("pose-mouth": the mouth's points about their mean);
        returns q."""
        k = self.factor(points, pose)
        if k == 1.0:
            return q
        if self.scale == "pose":
            q *= k
            return q
        m = q[_M0:_M1]                                   # c + k (m - c), c their mean, in place
        cx, cy = (sum(m[:, 0].tolist()) / len(m), sum(m[:, 1].tolist()) / len(m))
        m *= k
        m[:, 0] += (1.0 - k) * cx
        m[:, 1] += (1.0 - k) * cy
        return q
