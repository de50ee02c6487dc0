"""The head's motion since calibration, per frame, filtered: what the target is posed with.

    motion = HeadMotion(neutral_pose)
    pose6 = motion.update(pose, time_s)      # HeadPose | None -> (6,)

pose6 = (yaw, pitch, roll) degrees (`streamface.solve.pose` conventions; the rotation
as seen along the line of sight, `HeadPose.seen`), (x, y) the
eye midpoint's shift in eye distances (x right, y up), and the apparent scale (the
calibration's distance over the frame's: above 1 when the head comes closer). A One
Euro filter per component keeps a still head still and lets a turn through without
lag; a frame without a pose holds the last one.
"""
from __future__ import annotations

import numpy as np

from streamface.io.params_csv import NEUTRAL_POSE, POSE_COLUMNS  # noqa: F401 (re-exported)
from streamface.solve.pose import HeadPose
from streamface.temporal.one_euro import OneEuro

#: One Euro settings: min cutoff (Hz) and beta (Hz per unit/s) for the angles
#: (degrees), the shift (eye distances) and the scale. The angles' (1.5, 0.2), against
#: (1, 0.05) before: r against the observer's yaw / pitch / roll on cap13 0.94 / 0.84 /
#: 0.89 -> 0.95 / 0.84 / 0.91 (unfiltered 0.95 / 0.85 / 0.93), cap12's roll 0.77 ->
#: 0.78, franck's unchanged; a still head's median step on franck 0.047 -> 0.062 degrees.
ANGLE_FILTER = (1.5, 0.2)
SHIFT_FILTER = (1.0, 2.0)

NEUTRAL6 = np.array(NEUTRAL_POSE)


def pose6(pose: HeadPose, neutral: HeadPose) -> np.ndarray:
    """(6,) of a frame's absolute pose relative to the neutral (calibration) pose."""
    rel = pose.seen.relative_to(neutral.seen)
    d0, d = -neutral.translation[2], -pose.translation[2]
    return np.r_[rel.euler_deg(), rel.translation[:2], d0 / d if d > 1e-9 else 1.0]


class HeadMotion:
    def __init__(self, neutral: HeadPose, smooth: bool = True):
        self.neutral = neutral
        mc = np.array([ANGLE_FILTER[0]] * 3 + [SHIFT_FILTER[0]] * 3)
        beta = np.array([ANGLE_FILTER[1]] * 3 + [SHIFT_FILTER[1]] * 3)
        self._filter = OneEuro(mc, beta) if smooth else None
        self.last = NEUTRAL6.copy()

    def update(self, pose: HeadPose | None, time_s: float) -> np.ndarray:
        """The filtered (6,) pose of a frame; the last one if `pose` is None."""
        if pose is not None:
            p = pose6(pose, self.neutral)
            self.last = self._filter(p, time_s) if self._filter is not None else p
        return self.last.copy()
