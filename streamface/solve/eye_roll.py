"""The head's roll read off the line through the two eyes, fused with the pose solve's.

    roll = EyeLineRoll(model_points)                        # (26, 3) the pose model's points
    rotation = roll.correct(rotation, translation, points)  # (3, 3), roll fused; points (26, 2) px

The pose solve (`streamface.solve.pose`) takes its roll mostly from the outer eye
corners' heights (the longest lever across the face). Each eye's centre, the mean of
its six points (corners and lids), is found more steadily than its outer corner alone:
as an in-image angle the line through the two centres follows the observer's roll at r
0.99 / 0.89 / 0.93 on franck, cap12 and cap13 against the outer corners' 0.99 / 0.75 /
0.94 (a frown moves what the finder takes for cap12's outer corner). The lids' heights
cannot simply join the solve: both eyes' lids move together with a blink or the gaze,
which the solve reads as a nod (franck's pitch r 0.91 -> 0.78). Their difference
across is roll only, so the roll alone is turned toward that line, by the two
measurements' inverse noise variances (each one's running |second difference|): where
the eye line is noisier than the solve's roll (GRID's low-resolution eyes) it counts less.
On the whole clips' points, the drawn roll against the observer's, r / slope: franck
0.986 / 1.11 -> 0.991 / 1.11, cap12 0.780 / 1.22 -> 0.862 / 1.11, cap13 0.945 / 0.93 ->
0.947 / 0.94, GRID 0.762 / 1.04 -> 0.765 / 0.83; yaw and pitch within 0.003
(docs/pose.md). Its cost: a wink lowers one eye's centre (two of its six points; the
generic face's eye line tilts 2.3 degrees) and reads as about a degree of roll.
`HeadTracker.eye_roll = False` leaves the roll to the solve.
"""
from __future__ import annotations

import math
from collections import deque

import numpy as np

from streamface.points import EYE_L, EYE_R
from streamface.solve._eye_roll_kernel import eye_line_angles

#: Each eye's points (right, left): corners and lids.
EYE_POINTS = (EYE_R, EYE_L)
#: The noise levels' running mean, in frames (2 s at 25 fps), and their start (degrees).
NOISE_FRAMES, NOISE_START = 50, 1.0


def roll_about_view(rotation: np.ndarray, angle: float) -> np.ndarray:
    """rotation (3, 3) turned by `angle` radians about the camera's axis (z, model axes):
    Rz(angle) @ rotation, a head tilted in the image about its own origin."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ rotation


class EyeLineRoll:
    """The fusion of one pose stream's roll with its frames' eye line (see the module).

    Parameters
    ----------
    model_points : ndarray, shape (26, 3)
        The subject's 3-D points, model units (x, y the neutral's, z the depth): each
        eye's centre as the pose draws it is the mean of its `EYE_POINTS` projected.
    """

    def __init__(self, model_points: np.ndarray):
        self._idx = np.array(EYE_POINTS[0] + EYE_POINTS[1], np.int64)
        self._eyes = np.ascontiguousarray(np.asarray(model_points, float)[self._idx].T)   # (3, 12)
        self.noise = [NOISE_START, NOISE_START]     # (solve's roll, eye line), degrees
        self._last: deque[tuple[float, float]] = deque(maxlen=3)     # the last (drawn, eye line) angles

    def reset(self) -> None:
        """Forget the last frames (a frame without a pose); the noise levels stay."""
        self._last.clear()

    def weight(self) -> float:
        """The eye line's share of the roll: the solve's noise variance over both's."""
        a, b = self.noise[0] ** 2, self.noise[1] ** 2
        return a / (a + b)

    def correct(self, rotation: np.ndarray, translation: np.ndarray, points: np.ndarray) -> np.ndarray:
        """The pose's rotation (3, 3) (camera = R X + t, translation (3,), model axes,
        a pinhole camera of square pixels) with its roll turned toward the eye line of
        points (26, 2) pixels by `weight`. Unchanged (and the history reset) without
        all of both eyes' points."""
        drawn, eyes = eye_line_angles(np.ascontiguousarray(rotation, np.float64),
                                      np.ascontiguousarray(translation, np.float64),
                                      np.ascontiguousarray(points, np.float64), self._idx, self._eyes)
        if not math.isfinite(eyes):
            self.reset()
            return rotation
        self._last.append((drawn, eyes))
        if len(self._last) == 3:
            (a0, b0), (a1, b1), (a2, b2) = self._last
            self.noise[0] += (abs(a2 - 2.0 * a1 + a0) - self.noise[0]) / NOISE_FRAMES
            self.noise[1] += (abs(b2 - 2.0 * b1 + b0) - self.noise[1]) / NOISE_FRAMES
        delta = (eyes - drawn + 180.0) % 360.0 - 180.0
        return roll_about_view(rotation, math.radians(self.weight() * delta))
