"""The head's roll read off the line through the two eyes, fused with the pose solve's.

    roll = EyeLineRoll(model_points)                        # (26, 3) the pose model's points
    rotation = roll.correct(rotation, translation, points, camera)   # (3, 3), roll fused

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

import numpy as np

from streamface.points import POINT_NAMES

#: Each eye's points (right, left): corners and lids.
EYE_POINTS = tuple(tuple(i for i, n in enumerate(POINT_NAMES) if n.startswith(f"eye_{s}_")) for s in "rl")
#: The noise levels' running mean, in frames (2 s at 25 fps), and their start (degrees).
NOISE_FRAMES, NOISE_START = 50, 1.0


def line_angle(a: np.ndarray, b: np.ndarray) -> float:
    """The image angle (radians, counter-clockwise as seen, image y down) of the line from
    pixel a (2,) to pixel b (2,)."""
    return math.atan2(-(b[1] - a[1]), b[0] - a[0])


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
        self._eyes = np.asarray(model_points, float)[list(EYE_POINTS[0] + EYE_POINTS[1])]   # (12, 3)
        self.noise = np.full(2, NOISE_START)        # (solve's roll, eye line), degrees
        self._last: list[np.ndarray] = []

    def reset(self) -> None:
        """Forget the last frames (a frame without a pose); the noise levels stay."""
        self._last = []

    def weight(self) -> float:
        """The eye line's share of the roll: the solve's noise variance over both's."""
        v = self.noise ** 2
        return float(v[0] / (v[0] + v[1]))

    def correct(self, rotation: np.ndarray, translation: np.ndarray, points: np.ndarray, camera) -> np.ndarray:
        """The pose's rotation (3, 3) (camera = R X + t, translation (3,)) with its roll
        turned toward the eye line of points (26, 2) pixels by `weight`; `camera`
        projects camera-space points (K, 3) to pixels (`pose.Camera`). Unchanged (and
        the history reset) without both eyes' points."""
        p = np.asarray(points, float)
        seen = [p[list(idx)] for idx in EYE_POINTS]
        if not all(np.isfinite(s).all() for s in seen):
            self.reset()
            return rotation
        drawn = camera.project(self._eyes @ np.asarray(rotation).T + translation).reshape(2, -1, 2).mean(axis=1)
        angles = np.degrees([line_angle(drawn[0], drawn[1]), line_angle(seen[0].mean(axis=0), seen[1].mean(axis=0))])
        self._last = (self._last + [angles])[-3:]
        if len(self._last) == 3:
            d2 = np.abs(self._last[2] - 2.0 * self._last[1] + self._last[0])
            self.noise += (d2 - self.noise) / NOISE_FRAMES
        delta = (angles[1] - angles[0] + 180.0) % 360.0 - 180.0
        return roll_about_view(rotation, math.radians(self.weight() * delta))
