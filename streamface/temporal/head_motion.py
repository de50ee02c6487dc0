"""The head's motion since calibration, per frame, filtered: what the target is posed with.

    motion = HeadMotion(neutral_pose)
    pose6 = motion.update(pose, time_s)      # HeadPose | None -> (6,)

pose6 = (yaw, pitch, roll) degrees (`streamface.solve.pose` conventions; the rotation
as seen along the line of sight, `HeadPose.seen`), (x, y) the
eye midpoint's shift in eye distances (x right, y up), and the apparent scale (the
calibration's distance over the frame's: above 1 when the head comes closer). A One
Euro filter per component keeps a still head still and lets a turn through without
lag; a frame without a pose holds the last one. The pose is best solved from the
extractor's unfiltered points (this filter is then the only one: `ANGLE_FILTER`).
"""
from __future__ import annotations

import numpy as np

from streamface.io.params_csv import NEUTRAL_POSE, POSE_COLUMNS  # noqa: F401 (re-exported)
from streamface.solve.pose import HeadPose
from streamface.temporal.one_euro import OneEuro

#: One Euro settings: min cutoff (Hz) and beta (Hz per unit/s) for the angles
#: (degrees), the shift (eye distances) and the scale. `ANGLE_FILTER` is for a pose
#: solved from the extractor's unfiltered points (`FacePoints.unfiltered`, the
#: default): the points' own filter (a 1 Hz low-pass for a head's speeds) and this
#: one in series made the pose lag the observer's by 2-3 frames (cap13's roll r 0.921
#: -> 0.966 with it taken 2 frames earlier). Swept on the whole clips' points against
#: the observer's source angles (docs/pose.md): min cutoff 0.5-1.5 Hz with beta
#: 0.05-0.2 are within 0.01 on franck, cap12 and cap13 but for cap13's roll (0.944 at
#: 0.05, 0.957 at 0.2), while GRID's small, noisy turns want the lower beta (yaw r 0.68
#: at 0.05, 0.54 at 0.2; a plain 1 Hz low-pass, beta 0: 0.76, but cap13's roll 0.89).
ANGLE_FILTER = (0.7, 0.05)
#: ... and for a pose solved from the filtered points (`Retargeter(pose_points="filtered")`,
#: the way before): its (1.5, 0.2) against (1, 0.05) before it: r against the
#: observer's yaw / pitch / roll on cap13 0.94 / 0.84 / 0.89 -> 0.95 / 0.84 / 0.91,
#: cap12's roll 0.77 -> 0.78, franck's unchanged.
FILTERED_ANGLE_FILTER = (1.5, 0.2)
SHIFT_FILTER = (1.0, 2.0)

NEUTRAL6 = np.array(NEUTRAL_POSE)


def pose6(pose: HeadPose, neutral: HeadPose) -> np.ndarray:
    """(6,) of a frame's absolute pose relative to the neutral (calibration) pose."""
    rel = pose.seen.relative_to(neutral.seen)
    d0, d = -neutral.translation[2], -pose.translation[2]
    return np.r_[rel.euler_deg(), rel.translation[:2], d0 / d if d > 1e-9 else 1.0]


class HeadMotion:
    """A stream of head poses as the filtered (6,) motion since calibration.

    Parameters
    ----------
    neutral : HeadPose
        The calibration's pose: motion is measured from it.
    smooth : bool
        One Euro filter each component (`angle_filter`, `SHIFT_FILTER`); False: raw.
    angle_filter : tuple of float
        The angles' One Euro min cutoff (Hz) and beta (Hz per degree/s): `ANGLE_FILTER`
        for poses of unfiltered points, `FILTERED_ANGLE_FILTER` for filtered ones.
    """

    def __init__(self, neutral: HeadPose, smooth: bool = True, angle_filter: tuple[float, float] | None = None):
        self.neutral = neutral
        angle_filter = ANGLE_FILTER if angle_filter is None else angle_filter
        mc = np.array([angle_filter[0]] * 3 + [SHIFT_FILTER[0]] * 3)
        beta = np.array([angle_filter[1]] * 3 + [SHIFT_FILTER[1]] * 3)
        self._filter = OneEuro(mc, beta) if smooth else None
        self.last = NEUTRAL6.copy()

    def update(self, pose: HeadPose | None, time_s: float) -> np.ndarray:
        """The filtered (6,) pose of a frame; the last one if `pose` is None."""
        if pose is not None:
            p = pose6(pose, self.neutral)
            self.last = self._filter(p, time_s) if self._filter is not None else p
        return self.last.copy()
