"""Writing frames to a video file through OpenCV."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from streamface.errors import StreamfaceError

#: FourCC by file ending; OpenCV's pip wheels carry no H.264 encoder.
FOURCC = {".mp4": "mp4v", ".m4v": "mp4v", ".avi": "MJPG", ".webm": "VP90"}


class VideoWriter:
    """An RGB frame sink writing a video file; use as a context manager so that the
    file is finalised (playable) however the writing ends."""

    def __init__(self, path: str | Path, width: int, height: int, fps: float):
        self.path = Path(path)
        ext = self.path.suffix.lower()
        if ext not in FOURCC:
            raise StreamfaceError(f"cannot write {self.path}: video endings are {', '.join(FOURCC)}")
        if not self.path.parent.exists():
            raise StreamfaceError(f"cannot write {self.path}: folder {self.path.parent} does not exist")
        if not (fps > 0):
            raise StreamfaceError(f"frame rate must be positive, got {fps}")
        self.size = (int(width), int(height))
        self._w = cv2.VideoWriter(str(self.path), cv2.VideoWriter_fourcc(*FOURCC[ext]), float(fps), self.size)
        if not self._w.isOpened():
            raise StreamfaceError(f"cannot write {self.path}: OpenCV could not open a {FOURCC[ext]} writer")
        self.frames = 0

    def write(self, rgb: np.ndarray) -> None:
        """Append one (H, W, 3) uint8 RGB frame of the writer's size."""
        if rgb.shape[1::-1] != self.size:
            raise ValueError(f"frame is {rgb.shape[1]}x{rgb.shape[0]}, writer is {self.size[0]}x{self.size[1]}")
        self._w.write(cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
        self.frames += 1

    def close(self) -> None:
        """Finalise the file (playable from here on); closing twice is harmless."""
        if self._w is not None:
            self._w.release()
            self._w = None

    def __enter__(self) -> "VideoWriter":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
