"""Where rendered frames go: a video file, a folder of PNGs, a virtual camera, or nowhere.

    with open_sink("out.mp4", fps) as sink:   # or "frames/" (PNG sequence), "vcam" or "null"
        sink.write(rgb)                        # (H, W, 3) uint8; the size is fixed by the first frame

An `--out` without a video ending, a trailing `/` or one of the words is an error
that lists the choices (`OUT_CHOICES`).
"""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from streamface.errors import StreamfaceError
from streamface.io.video import VIDEO_ENDINGS, VideoWriter, check_video_path

OUT_CHOICES = (f"a video file ({', '.join(VIDEO_ENDINGS)}), a folder for PNG frames ending in /, "
               "vcam (a virtual camera) or null")


class Sink:
    """Where rendered frames go; `frames` counts those written."""
    frames = 0

    def write(self, rgb: np.ndarray) -> None:
        """Write one frame.

        Parameters
        ----------
        rgb : ndarray, shape (H, W, 3), uint8
            The frame, RGB; every frame of a sink has the first one's size.
        """
        raise NotImplementedError

    def close(self) -> None:
        """Finish writing (a video file becomes playable); what was written stays."""
        pass

    def __enter__(self) -> "Sink":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class NullSink(Sink):
    """Counts frames and drops them."""

    def write(self, rgb: np.ndarray) -> None:
        """Count the frame and drop it."""
        self.frames += 1


class VideoSink(Sink):
    """A video file opened at the first frame's size, so any frame size works."""

    def __init__(self, path: Path, fps: float):
        self.path, self.fps = path, fps
        check_video_path(path)
        self._w: VideoWriter | None = None

    def write(self, rgb: np.ndarray) -> None:
        """Append a frame; the file is opened at the first frame's size."""
        if self._w is None:
            self._w = VideoWriter(self.path, rgb.shape[1], rgb.shape[0], self.fps)
        self._w.write(rgb)
        self.frames = self._w.frames

    def close(self) -> None:
        """Finalise the video file, if a frame was written."""
        if self._w is not None:
            self._w.close()


class PngSink(Sink):
    """frame_000000.png, frame_000001.png, ... in a folder (created if missing; the folder
    it is in must exist, as for a file output)."""

    def __init__(self, folder: Path):
        self.folder = folder
        if not folder.parent.is_dir():
            raise StreamfaceError(f"cannot write frames into {folder}: folder {folder.parent} does not exist")
        try:
            folder.mkdir(exist_ok=True)
        except OSError as e:
            raise StreamfaceError(f"cannot write frames into {folder}: {e.strerror}") from None

    def write(self, rgb: np.ndarray) -> None:
        """Write the frame as the next frame_NNNNNN.png."""
        path = self.folder / f"frame_{self.frames:06d}.png"
        if not cv2.imwrite(str(path), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)):
            raise StreamfaceError(f"cannot write {path}")
        self.frames += 1


def open_sink(spec: str | Path, fps: float) -> Sink:
    """A sink from a command-line --out.

    Parameters
    ----------
    spec : str or Path
        "null" (count and drop), "vcam" (a virtual camera), a folder (ends with "/",
        or an existing folder: a PNG sequence) or a video file by its ending
        (`VIDEO_ENDINGS`); anything else is a StreamfaceError listing the choices.
    fps : float
        The video's frame rate.

    Returns
    -------
    Sink
    """
    text = str(spec)
    if text == "null":
        return NullSink()
    if text == "vcam":
        from streamface.io.vcam import VirtualCameraSink

        return VirtualCameraSink(fps)
    path = Path(text)
    if text.endswith(("/", "\\")) or path.is_dir():
        return PngSink(path)
    if path.suffix.lower() in VIDEO_ENDINGS:
        return VideoSink(path, fps)
    raise StreamfaceError(f"cannot write {text}: --out takes {OUT_CHOICES}")
