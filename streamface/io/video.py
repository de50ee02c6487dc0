"""Writing frames to a video file through PyAV (FFmpeg): H.264 in .mp4, VP9 in .webm.

| ending | codec | pixel format | notes |
|---|---|---|---|
| .mp4, .m4v | H.264 (libx264, preset `superfast`, CRF 20, no B-frames) | yuv420p | plays in browsers; index first (`faststart`) |
| .webm | VP9 (libvpx-vp9, realtime deadline, cpu-used 8) | yuv420p | plays in browsers |
| .avi | Motion JPEG | yuvj420p | every frame a still; large |

The conversion to YUV (OpenCV) and the encoding run in a writer thread behind a
short queue, so the frame loop only pays for a copy of the frame; a full queue makes
`write` wait (the memory stays bounded). 4:2:0 needs even sides: an odd width or
height is padded by one repeated edge row or column.

Without B-frames every frame is coded at a steady quality: a synthetic clip written
and read back gives the extractor no frame-to-frame quality swings to mistake for
motion (with them, a still neutral read back showed spikes of 0.35 in one channel).
"""
from __future__ import annotations

import queue
import threading
from fractions import Fraction
from pathlib import Path

import cv2
import numpy as np

from streamface.errors import StreamfaceError

#: codec, pixel format and codec options by file ending
ENCODERS = {
    ".mp4": ("libx264", "yuv420p", {"preset": "superfast", "crf": "20", "bf": "0"}),
    ".m4v": ("libx264", "yuv420p", {"preset": "superfast", "crf": "20", "bf": "0"}),
    ".webm": ("libvpx-vp9", "yuv420p", {"deadline": "realtime", "cpu-used": "8", "row-mt": "1",
                                         "crf": "32", "b": "0"}),
    ".avi": ("mjpeg", "yuvj420p", {"q:v": "3"}),
}
VIDEO_ENDINGS = tuple(ENCODERS)
QUEUE_FRAMES = 8
_DONE = object()


def import_av():
    """PyAV, or a one-line StreamfaceError saying how to get it."""
    try:
        import av
    except ImportError:
        raise StreamfaceError("writing video needs PyAV (FFmpeg with libx264): pip install av") from None
    return av


def check_video_path(path: Path) -> None:
    """Raise a one-line StreamfaceError if `path` cannot take a video (ending, folder)."""
    if path.suffix.lower() not in ENCODERS:
        raise StreamfaceError(f"cannot write {path}: video endings are {', '.join(VIDEO_ENDINGS)}")
    if not path.parent.exists():
        raise StreamfaceError(f"cannot write {path}: folder {path.parent} does not exist")


class VideoWriter:
    """An RGB frame sink writing a video file; use as a context manager so that the
    file is finalised (playable) however the writing ends.

    Parameters
    ----------
    path : video file; its ending picks the codec (see the module table)
    width, height : frame size in pixels (every frame written must have it)
    fps : frame rate, frames per second (> 0)
    threaded : encode in a writer thread (default) or in `write` itself
    """

    def __init__(self, path: str | Path, width: int, height: int, fps: float, threaded: bool = True):
        self.path = Path(path)
        check_video_path(self.path)
        if not (fps > 0):
            raise StreamfaceError(f"frame rate must be positive, got {fps}")
        av = import_av()
        self._av = av
        self.size = (int(width), int(height))
        codec, self._pix_fmt, options = ENCODERS[self.path.suffix.lower()]
        try:
            self._box = av.open(str(self.path), mode="w",
                                options={"movflags": "+faststart"} if codec == "libx264" else {})
            self._stream = self._box.add_stream(codec, rate=Fraction(round(fps * 1000), 1000), options=options)
        except (av.FFmpegError, ValueError) as e:
            raise StreamfaceError(f"cannot write {self.path}: {e}") from None
        self._stream.width = self.size[0] + self.size[0] % 2
        self._stream.height = self.size[1] + self.size[1] % 2
        self._stream.pix_fmt = self._pix_fmt
        self.frames = 0
        self._error: BaseException | None = None
        self._queue: queue.Queue | None = None
        self._thread = None
        if threaded:
            self._queue = queue.Queue(QUEUE_FRAMES)
            self._thread = threading.Thread(target=self._drain, name="video-writer", daemon=True)
            self._thread.start()

    @property
    def codec(self) -> str:
        """The FFmpeg name of the codec written (e.g. 'h264', 'vp9', 'mjpeg')."""
        return self._stream.codec_context.codec.canonical_name

    def write(self, rgb: np.ndarray) -> None:
        """Append one (H, W, 3) uint8 RGB frame of the writer's size."""
        if rgb.shape[1::-1] != self.size:
            raise ValueError(f"frame is {rgb.shape[1]}x{rgb.shape[0]}, writer is {self.size[0]}x{self.size[1]}")
        self._raise_pending()
        if self._stream.width != self.size[0] or self._stream.height != self.size[1]:
            rgb = np.pad(rgb, ((0, self._stream.height - self.size[1]), (0, self._stream.width - self.size[0]),
                               (0, 0)), mode="edge")
        item = (self.frames, rgb)
        self.frames += 1
        if self._queue is None:
            self._encode(item)
        else:
            self._queue.put((item[0], np.array(rgb, np.uint8)))     # a copy: the caller may reuse rgb

    def _encode(self, item) -> None:
        """Encode one (index, RGB frame) pair and mux its packets."""
        index, rgb = item
        rgb = np.ascontiguousarray(rgb, np.uint8)
        if self._pix_fmt == "yuv420p":            # OpenCV's I420 is BT.601 limited range, as yuv420p
            frame = self._av.VideoFrame.from_ndarray(cv2.cvtColor(rgb, cv2.COLOR_RGB2YUV_I420), format="yuv420p")
        else:                                      # full-range JPEG YUV: FFmpeg converts
            frame = self._av.VideoFrame.from_ndarray(rgb, format="rgb24").reformat(format=self._pix_fmt)
        frame.pts = index
        for packet in self._stream.encode(frame):
            self._box.mux(packet)

    def _drain(self) -> None:
        """The writer thread: encode queued frames until the end marker."""
        while (item := self._queue.get()) is not _DONE:
            if self._error is None:
                try:
                    self._encode(item)
                except BaseException as e:   # reported by the next write or by close
                    self._error = e

    def _raise_pending(self) -> None:
        if self._error is not None:
            e, self._error = self._error, None
            raise StreamfaceError(f"cannot write {self.path}: {e}")

    def close(self) -> None:
        """Encode what is queued, flush the encoder and finalise the file (idempotent)."""
        if self._box is None:
            return
        if self._thread is not None:
            self._queue.put(_DONE)
            self._thread.join()
        try:
            if self._error is None:
                for packet in self._stream.encode(None):
                    self._box.mux(packet)
        finally:
            self._box.close()
            self._box = None
        self._raise_pending()

    def __enter__(self) -> "VideoWriter":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
