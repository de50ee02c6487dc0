"""Face acquisition with OpenCV's Haar cascade (used on the first frame and after a loss only)."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from streamface.errors import StreamfaceError

CASCADE = "haarcascade_frontalface_alt2.xml"
#: Where the midpoint of the outer eye corners lies in a Haar box, and the eye
#: distance as a fraction of the box width (measured on the shared clips: the
#: spread of the scale is about 5%).
EYE_MID_IN_BOX = (0.495, 0.40)
EYE_DIST_PER_WIDTH = 0.495


class FaceDetector:
    """Largest frontal face in a grayscale image, as a box (x, y, w, h) in pixels."""

    def __init__(self, max_side: int = 400):
        path = Path(cv2.data.haarcascades) / CASCADE
        self._cascade = cv2.CascadeClassifier(str(path))
        if self._cascade.empty():
            raise StreamfaceError(f"cannot load the Haar cascade {path} (is opencv-contrib-python-headless installed?)")
        self.max_side = max_side

    def detect(self, gray: np.ndarray, near: tuple[float, float] | None = None):
        """The largest face box, or the one nearest `near` (x, y) if given; None if no face."""
        h, w = gray.shape
        f = min(1.0, self.max_side / max(h, w))
        small = gray if f == 1.0 else cv2.resize(gray, (int(w * f), int(h * f)), interpolation=cv2.INTER_AREA)
        min_side = max(24, int(0.12 * min(small.shape)))
        boxes = self._cascade.detectMultiScale(small, 1.1, 4, minSize=(min_side, min_side))
        if len(boxes) == 0:
            return None
        boxes = np.asarray(boxes, float) / f
        if near is not None:
            centres = boxes[:, :2] + boxes[:, 2:] / 2
            return tuple(boxes[np.argmin(np.linalg.norm(centres - near, axis=1))])
        return tuple(boxes[np.argmax(boxes[:, 2] * boxes[:, 3])])
