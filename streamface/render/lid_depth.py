"""The upper lids drawn ahead of the lower ones on a posed photo target (issue 12).

A photo target is drawn turned and nodded at a real head's depth (`render.head_depth`),
and there the upper and the lower lid lay about as deep as each other (0.0075 eye
distances apart). An observer that knows real heads (MediaPipe,
`../shared/tools/fidelity.py`) takes each frame's nod back out at the depths it
expects there, and read the drawn eyes opening as the head nodded: per 10 degrees of
a still photo's nod (`benchmarks/pose_sweep.py render`, then `observe --leak`) +0.020 /
+0.034 (right / left) on astronaut.png, +0.029 / +0.020 on franck_neutral.png,
+0.015 / +0.008 on obama.jpg, +0.034 / +0.029 on sbia1a_neutral.png, where a real head's
nod reads -0.021 to +0.020 over franck's, cap12's and cap13's clips.

Here the skin above each eye's corners is drawn UPPER_LID_AHEAD eye distances further
toward the camera, rising smoothly over the upper lid (LID_RISE above the eye line) and
fading out beyond the eye (`EYE_REGION`, short of the brows); the corners and everything
at or below the eye line keep their depth. The same sweeps then read +0.005 / +0.010,
+0.020 / +0.012, +0.003 / +0.006 and +0.023 / +0.015 (the brows within 0.004 of before).
The constants were chosen on those sweeps and on franck -> astronaut (the region 0.20
high instead of 0.12 cost its brows' r 0.03-0.04), not on anatomy: see
docs/extraction.md. Frontal frames are drawn exactly as before (depth only shows when
the head turns).
"""
from __future__ import annotations

import numpy as np

from streamface.expressions import smoothstep

#: How far ahead (eye distances, toward the camera) the upper lid's skin is drawn.
UPPER_LID_AHEAD = 0.05
#: Height above the eye line (eye distances) over which it rises from 0 to full.
LID_RISE = 0.06
#: Each eye's region: centre x (mirrored), half width, half height (eye distances, about
#: the eye line); full inside FULL_WITHIN of its radius, fading to 0 at its edge.
EYE_REGION = (0.346, 0.25, 0.12)
FULL_WITHIN = 0.75


def upper_lid_ahead(xy: np.ndarray) -> np.ndarray:
    """(K,) depth offsets (eye distances, toward the camera) at points (K, 2) of the
    generic model's eye frame (eye distances, y up, the outer eye corners at (+-0.5, 0)):
    UPPER_LID_AHEAD over each upper lid, 0 at and below the eye line and away from the eyes."""
    x, y = xy[:, 0], xy[:, 1]
    cx, ax, ay = EYE_REGION
    radius = np.hypot((np.abs(x) - cx) / ax, y / ay)
    inside = np.clip((1.0 - radius) / (1.0 - FULL_WITHIN), 0.0, 1.0)
    rise = smoothstep(np.clip(y / LID_RISE, 0.0, 1.0))
    return UPPER_LID_AHEAD * rise * inside
