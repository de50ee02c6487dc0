"""A virtual camera sink (pyvirtualcam, the optional `vcam` extra): the rendered target
appears as a webcam in video calls or OBS.

pyvirtualcam needs a device: v4l2loopback on Linux, OBS's virtual camera on Windows
and macOS. Without the package or a device, opening the sink (at the first frame,
when the size is known) is a one-line StreamfaceError.
"""
from __future__ import annotations

import numpy as np

from streamface.errors import StreamfaceError


def import_pyvirtualcam():
    """pyvirtualcam, or a one-line StreamfaceError saying how to get it."""
    try:
        import pyvirtualcam
    except ImportError:
        raise StreamfaceError("--out vcam needs pyvirtualcam: pip install 'streamface[vcam]'") from None
    return pyvirtualcam


class VirtualCameraSink:
    """Sends (H, W, 3) uint8 RGB frames to a virtual camera at `fps`."""

    def __init__(self, fps: float):
        self._pvc = import_pyvirtualcam()
        self.fps = float(fps)
        self.frames = 0
        self._cam = None

    def _open(self, width: int, height: int) -> None:
        try:
            self._cam = self._pvc.Camera(width, height, self.fps, fmt=self._pvc.PixelFormat.RGB)
        except Exception as e:          # pyvirtualcam raises RuntimeError (no device) and others
            reason = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
            raise StreamfaceError(f"--out vcam: no virtual camera device: {reason}") from None

    def write(self, rgb: np.ndarray) -> None:
        """Send one (H, W, 3) uint8 RGB frame; the first opens the camera at its size."""
        if self._cam is None:
            self._open(rgb.shape[1], rgb.shape[0])
        self._cam.send(np.ascontiguousarray(rgb, np.uint8))
        self.frames += 1

    @property
    def device(self) -> str | None:
        """The device the frames go to (e.g. /dev/video2), once open."""
        return None if self._cam is None else self._cam.device

    def close(self) -> None:
        """Release the camera device (idempotent)."""
        if self._cam is not None:
            self._cam.close()
            self._cam = None

    def __enter__(self) -> "VirtualCameraSink":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
