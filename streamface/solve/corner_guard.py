"""The outer eye corners' x counted less in the pose solve when their spread has shrunk.

    guard = CornerGuard(model, use, weight)        # model (26, 3), the solve's rows, their (R, 2) weights
    w = guard.weights(points)                      # points (26, 2) pixels -> (R, 2) weights this frame

A turn shortens the outer eye corners' span and the nostrils' alike (both across the
face), so their ratio, over the neutral frame's, stays near 1 (1st percentile 0.92 on
franck, 0.93 on cap13_edit2). Under a nod down the corner finder's dark eye region
shortens (`vision.eyes.find_eye`: the blob's end columns) and the corners come inward:
on cap12_edit's frames 565-590, nodded down 12-15 degrees at a yaw of 1-2, the ratio is
0.75-0.84 and the solve read the lost spread as a turn of 11-18 degrees (docs/pose.md,
session 16). There the corners' x is counted less, their height as before.
"""
from __future__ import annotations

import math

import numpy as np

from streamface.points import POINT_INDEX

#: (lo, hi) of the ratio (the outer corners' span over the nostrils', in the image, over
#: the same in the neutral frame, `HeadTracker`'s): at hi and above the corners' x weights
#: as given, falling linearly to 0 at lo. On our pose replayed from a pipeline pass's
#: points (docs/pose.md, session 16) against the observer's source, cap12_edit's yaw r
#: 0.897 -> 0.948, cap13_edit2's and franck's within 0.001; (0.80-0.85, 0.90-0.95) within
#: 0.01 of it. `PoseEstimator(corner_guard=None)`: off, the way before.
CORNER_GUARD: tuple[float, float] = (0.82, 0.92)
#: Whether the solve's own pose (what the expression is measured in) is guarded too, not
#: only the drawn one (`FrameSolver(guard_solve=)`). On cap12-astronaut (docs/pose.md,
#: session 16) guarded too, the solve's brows and width against the reference lose
#: 0.006-0.011 and the drawn right brow 0.011 (0.750 -> 0.739), at the same drawn yaw;
#: the drawn pose's alone: the solve as before, the right brow 0.750 (the left 0.790 ->
#: 0.780 either way).
GUARD_SOLVE = False
#: A guard's (lo, hi), or (lo, hi, the span ratio it is measured against: the neutral
#: frame's in the image, `HeadTracker`'s; without it the model's), or None: none.
Guard = tuple[float, ...] | None

ENDS = tuple(POINT_INDEX[n] for n in ("eye_r_outer", "eye_l_outer", "nostril_r", "nostril_l"))


def span_ratio(points: np.ndarray, model_ratio: float = 1.0) -> float:
    """The outer eye corners' span over the nostrils' in points (26, 2) (any units),
    over model_ratio; NaN where one is not found or the nostrils coincide."""
    ro, lo, nr, nl = ENDS
    p = points
    nostrils = math.hypot(p[nl, 0] - p[nr, 0], p[nl, 1] - p[nr, 1])
    outer = math.hypot(p[lo, 0] - p[ro, 0], p[lo, 1] - p[ro, 1])
    if not (math.isfinite(outer) and math.isfinite(nostrils)) or nostrils <= 0.0:
        return math.nan
    return outer / nostrils / model_ratio


class CornerGuard:
    """Per frame, the pose solve's weights with the outer corners' x lowered (see module)."""

    def __init__(self, model: np.ndarray, use: np.ndarray, weight: np.ndarray,
                 guard: tuple[float, ...] = CORNER_GUARD):
        """model (26, 3) (or (26, 2)) model units: the pose's model points; use (R,):
        the solve's rows (point indices); weight (R, 2): their x, y weights; guard: (lo,
        hi[, reference ratio]), see `Guard` (the model's ratio is 7-10% above the image's
        on our clips: the nostrils, nearer the camera, are seen larger). Raises
        ValueError when an outer eye corner or a nostril is not among `use`."""
        if not all(i in use for i in ENDS):
            raise ValueError("the corner guard needs both outer eye corners and both nostrils")
        self.lo, self.hi = float(guard[0]), float(guard[1])
        if not self.lo < self.hi:
            raise ValueError(f"corner guard needs lo < hi, got {guard}")
        self.model_ratio = float(guard[2]) if len(guard) > 2 else span_ratio(np.asarray(model, float)[:, :2])
        self._rows = np.flatnonzero(np.isin(use, ENDS[:2]))
        self._weight = np.array(weight, float)
        self._base = self._weight[self._rows, 0].copy()
        self._out = self._weight.copy()

    def share(self, points: np.ndarray) -> float:
        """The outer corners' share (0-1) of their x weight in a frame's points (26, 2)
        pixels: 1 at a span ratio of hi and above (or not measurable), 0 at lo and under."""
        ratio = span_ratio(points, self.model_ratio)
        if not ratio < self.hi:                    # (NaN included)
            return 1.0
        return max(0.0, (ratio - self.lo) / (self.hi - self.lo))

    def weights(self, points: np.ndarray) -> np.ndarray:
        """The (R, 2) weights for a frame's points (26, 2) pixels (a buffer reused each frame)."""
        self._out[self._rows, 0] = self._base * self.share(points)
        return self._out


def guard_for(model: np.ndarray, use: np.ndarray, weight: np.ndarray, guard: Guard) -> CornerGuard | None:
    """`CornerGuard(model, use, weight, guard)`, or None when guard is None or an outer
    eye corner or a nostril is not among `use` (nothing to guard, or no span to tell by)."""
    if guard is None or not all(i in use for i in ENDS):
        return None
    return CornerGuard(model, use, weight, guard)
