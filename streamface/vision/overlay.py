"""Drawing feature points on a frame (for `--overlay` videos)."""
from __future__ import annotations

import cv2
import numpy as np

from streamface.points import FacePoints, PARTS

COLOURS = {"brows": (60, 200, 255), "eyes": (80, 255, 80), "nose": (255, 160, 60), "mouth": (90, 90, 255)}


def draw_points(bgr: np.ndarray, fp: FacePoints, radius: int | None = None) -> np.ndarray:
    """A copy of the frame (uint8 BGR) with the found points drawn by part."""
    out = bgr.copy()
    r = radius or max(1, round(min(out.shape[:2]) / 180))
    for part, idx in PARTS.items():
        for i in idx:
            x, y = fp.points[i]
            if np.isfinite(x) and np.isfinite(y):
                cv2.circle(out, (int(round(x)), int(round(y))), r, COLOURS[part], -1, cv2.LINE_AA)
    if not fp.found:
        cv2.putText(out, "no face", (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 255), 1, cv2.LINE_AA)
    return out
