"""The nod the brows are un-rotated by, low-passed: the pose's frame-to-frame jitter kept
out of the brows' heights.

    steady = SteadyPitch(BROW_PITCH_S)
    rb = steady.rotation(rotation, time_s)        # (3, 3) -> (3, 3): the nod low-passed

In the 3-D normalisation every point is un-rotated by the frame's head pose; a point
in front of the outer eye corners (the brows: 0.15-0.24 eye distances, inner and
middle) moves across the eye line with the nod, so what the pose's nod gets wrong
moves the brows' height. Our pitch jumps 0.3-0.9 degrees from frame to frame (sd:
GRID's swiz3n 0.68, franck 0.59, cap12 0.94, cap13 0.32), about 0.003 eye distances
at the inner brow point: on a still head with small brow motion (swiz3n: the observer
sees its head move under a degree and its brows 0.0033 eye distances, sd) that is the
brows' own size, and the solver input's brows followed the pose's jitter (r against
the observer 0.13 / -0.26; with the nod held at its median 0.54 / 0.22). So the brows
alone are un-rotated with the nod through a first-order low-pass of time constant
`BROW_PITCH_S` (the turn and the tilt as measured, every other point as before); a
real nod, slower than the jitter, still passes.
"""
from __future__ import annotations

import math

import numpy as np

#: The brows' nod low-pass, seconds (0: the nod as measured, the way before). Against the
#: observer, brow r right / left, on the lead's `fid_m1` streams (docs/fidelity.md, "The brows'
#: nod low-passed"): the solver input (`benchmarks/solver_stages.py --brow-pitch-s 0 / 0.12`)
#: swiz3n 0.134 / -0.263 -> 0.240 / -0.163, franck 0.732 / 0.637 -> 0.732 / 0.636, cap12 0.782 /
#: 0.594 -> 0.788 / 0.600, cap13 0.911 / 0.899 -> 0.913 / 0.906 (0.2 s: swiz3n 0.278 / -0.093 but
#: franck 0.726 / 0.629); the rendered targets (`benchmarks/fidelity.py`, all six runs) franck-self
#: 0.748 / 0.593 -> 0.750 / 0.600, franck-astronaut 0.643 / 0.557 -> 0.656 / 0.572, franck-sbia1a
#: 0.677 / 0.670 -> 0.686 / 0.672, cap12 0.727 / 0.765 -> 0.750 / 0.772, cap13 0.829 / 0.729 ->
#: 0.825 / 0.722, GRID -0.205 / -0.480 -> -0.110 / -0.448.
BROW_PITCH_S = 0.12
#: The step taken for a frame whose time is not given, seconds (25 fps).
FRAME_S = 0.04


class SteadyPitch:
    """A head rotation with its nod (pitch, R = Rz(roll) Ry(yaw) Rx(pitch)) low-passed.

    Parameters
    ----------
    time_constant_s : float
        The low-pass's time constant, seconds (> 0).
    """

    def __init__(self, time_constant_s: float = BROW_PITCH_S):
        self.tau = float(time_constant_s)
        self.pitch: float | None = None           # the low-passed nod, radians
        self.time_s: float | None = None
        self._rx = np.eye(3)

    def reset(self) -> None:
        """Forget the past: the next rotation passes as it is."""
        self.pitch = self.time_s = None

    def rotation(self, rotation: np.ndarray, time_s: float | None = None) -> np.ndarray:
        """The rotation (3, 3) with its nod replaced by the low-passed one: R Rx(steady -
        pitch). time_s: the frame's time, seconds (None: `FRAME_S` after the last)."""
        pitch = math.atan2(float(rotation[2, 1]), float(rotation[2, 2]))
        t = (self.time_s + FRAME_S if self.time_s is not None else 0.0) if time_s is None else float(time_s)
        if self.pitch is None or self.time_s is None:
            self.pitch = pitch
        else:
            dt = max(t - self.time_s, 0.0)
            self.pitch += (1.0 - math.exp(-dt / self.tau)) * (pitch - self.pitch)
        self.time_s = t
        d = self.pitch - pitch
        if d == 0.0:
            return rotation
        c, s = math.cos(d), math.sin(d)
        rx = self._rx
        rx[1, 1], rx[1, 2], rx[2, 1], rx[2, 2] = c, -s, s, c
        return rotation @ rx
