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

import math

import numpy as np

from streamface.io.params_csv import NEUTRAL_POSE, POSE_COLUMNS  # noqa: F401 (re-exported)
from streamface.solve.pose import HeadPose
from streamface.temporal.one_euro import OneEuro, smoothing_factor

#: One Euro settings: min cutoff (Hz) and beta (Hz per unit/s) for the angles
#: (degrees), the shift (eye distances) and the scale. `ANGLE_FILTER` is for a pose
#: solved from the extractor's unfiltered points (`FacePoints.unfiltered`, the
#: default), its beta `ANGLE_NOISE_BETA` over each angle's running noise instead of
#: the 0.05 here: the points' own filter (a 1 Hz low-pass at a head's speeds) and
#: the angles' in series made the pose lag the observer's by 2-3 frames (cap13's roll
#: r 0.921 -> 0.966 with it taken 2 frames earlier). Swept on the whole clips' points
#: against the observer's source angles (docs/pose.md): min cutoff 0.5-1.5 Hz with a
#: fixed beta 0.05-0.2 are within 0.01 on franck, cap12 and cap13 but for cap13's roll
#: (0.944 at 0.05, 0.957 at 0.2), while GRID's small, noisy turns want less (yaw r 0.68
#: at 0.05, 0.54 at 0.2; a plain 1 Hz low-pass: 0.76, but cap13's roll 0.89).
ANGLE_FILTER = (0.35, 0.05)
#: The angles' beta is this over the angle's noise (degrees: the running mean of the
#: unfiltered angle's |second difference|, `AngleNoise`): a speed counts in units of
#: the measurement's own noise, so a noisy angle (GRID's pitch, 2.6 degrees; the
#: webcam clips' rolls 0.5) is smoothed more and a clean one let through sooner. Against
#: a fixed 0.05, r within 0.01 on the three webcam clips, GRID's yaw 0.68 -> 0.71, the
#: angles' rms second difference 16-23% lower (docs/pose.md). None: the fixed beta.
ANGLE_NOISE_BETA = 0.1
#: The angles' speed deadband (`OneEuro`'s deadband), in units of the speed that each
#: angle's noise alone gives: its level (`AngleNoise`) per frame through the derivative's
#: low-pass, level / dt * sqrt(a_d / (2 - a_d)) (a white noise's sd after a first-order
#: low-pass of factor a_d). At rest the One Euro's speed is that noise, which kept the
#: cutoff open (a still head stepped 0.14 degrees a frame, the observer's 0.065); with
#: the band the rest cutoff is min cutoff's. Against the One Euro of 0.7 Hz, beta 0.05
#: over the noise (session 8), on the whole clips' recorded points (docs/pose.md): r
#: within 0.005 on franck, cap12 and cap13, GRID's yaw 0.71 -> 0.73, franck's still-head
#: step 0.144 -> 0.072 degrees. 0: no band.
SPEED_DEADBAND = 0.8
#: ... the noise's running mean's time constant (s) and its value before three frames.
NOISE_TIME_S, NOISE_START = 2.0, 1.0
#: ... and for a pose solved from the filtered points (`Retargeter(pose_points="filtered")`,
#: the way before): its (1.5, 0.2) against (1, 0.05) before it: r against the
#: observer's yaw / pitch / roll on cap13 0.94 / 0.84 / 0.89 -> 0.95 / 0.84 / 0.91,
#: cap12's roll 0.77 -> 0.78, franck's unchanged (a fixed beta).
FILTERED_ANGLE_FILTER = (1.5, 0.2)
SHIFT_FILTER = (1.0, 2.0)

NEUTRAL6 = np.array(NEUTRAL_POSE)


def pose6(pose: HeadPose, neutral: HeadPose) -> np.ndarray:
    """(6,) of a frame's absolute pose relative to the neutral (calibration) pose."""
    rel = pose.seen.relative_to(neutral.seen)
    d0, d = -neutral.translation[2], -pose.translation[2]
    out = np.empty(6)               # np.r_'s array, at a fraction of its cost
    out[:3] = rel.euler_deg()
    out[3:5] = rel.translation[:2]
    out[5] = d0 / d if d > 1e-9 else 1.0
    return out


class AngleNoise:
    """The running noise level of the three angles: the exponential mean (time constant
    `NOISE_TIME_S`) of each one's |second difference| over three consecutive frames,
    degrees (`NOISE_START` until there are three)."""

    def __init__(self):
        self.level = np.full(3, NOISE_START)
        self._last: list[list[float]] = []
        self._t = None

    def reset(self) -> None:
        """Forget the last frames (after a gap); the level stays."""
        self._last, self._t = [], None

    def update(self, angles: np.ndarray, time_s: float) -> np.ndarray:
        """Add a frame's (3,) unfiltered angles (degrees) at time_s; returns the (3,) level."""
        dt = 0.04 if self._t is None else max(time_s - self._t, 1e-6)
        self._t = time_s
        # in plain floats: NumPy's element-wise numbers, without its per-call cost
        self._last = (self._last + [np.asarray(angles, float)[:3].tolist()])[-3:]
        if len(self._last) == 3:
            (a0, b0, c0), (a1, b1, c1), (a2, b2, c2) = self._last
            d2 = (abs(a2 - 2.0 * a1 + a0), abs(b2 - 2.0 * b1 + b0), abs(c2 - 2.0 * c1 + c0))
            if all(map(math.isfinite, d2)):
                k, level = min(1.0, dt / NOISE_TIME_S), self.level.tolist()
                self.level[:] = [v + k * (d - v) for v, d in zip(level, d2)]
        return self.level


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
    noise_beta : float or None
        The angles' beta as this over their running noise (`AngleNoise`), in place of
        angle_filter's; None: angle_filter's, fixed.
    deadband : float
        The angles' speed deadband in units of their noise's speed (`SPEED_DEADBAND`;
        0: none); with noise_beta only.
    """

    def __init__(self, neutral: HeadPose, smooth: bool = True, angle_filter: tuple[float, float] | None = None,
                 noise_beta: float | None = ANGLE_NOISE_BETA, deadband: float = SPEED_DEADBAND):
        self.neutral = neutral
        angle_filter = ANGLE_FILTER if angle_filter is None else angle_filter
        mc = np.array([angle_filter[0]] * 3 + [SHIFT_FILTER[0]] * 3)
        self._beta = np.array([angle_filter[1]] * 3 + [SHIFT_FILTER[1]] * 3)
        self._band = np.zeros(6)
        # the filter holds _beta and _band themselves: updated in place as the noise is
        self._filter = OneEuro(mc, self._beta, deadband=self._band) if smooth else None
        self._noise = AngleNoise() if smooth and noise_beta is not None else None
        self.noise_beta = noise_beta
        self.deadband = deadband
        self.last = NEUTRAL6.copy()

    def update(self, pose: HeadPose | None, time_s: float) -> np.ndarray:
        """The filtered (6,) pose of a frame; the last one if `pose` is None."""
        if pose is None:
            if self._noise is not None:
                self._noise.reset()
            return self.last.copy()
        p = pose6(pose, self.neutral)
        if self._filter is None:
            self.last = p
            return p.copy()
        if self._noise is not None:
            level = np.maximum(self._noise.update(p[:3], time_s), 1e-3)
            self._beta[:3] = self.noise_beta / level
            fed_s = self._filter.last_time
            if self.deadband and fed_s is not None and time_s > fed_s:
                dt = time_s - fed_s
                a_d = float(smoothing_factor(self._filter.d_cutoff, dt))
                self._band[:3] = self.deadband * level / dt * math.sqrt(a_d / (2.0 - a_d))
        self.last = self._filter(p, time_s)
        return self.last.copy()
