"""Frame sources: a video file, a camera, a folder of images or one image, behind one interface.

    with open_source("clip.mp4") as src:
        for frame in src:            # Frame(index, time_s, image BGR uint8 or as stored)
            ...

Timestamps travel with the frames: the container's own (presentation) timestamps
for video files, so a variable-frame-rate file (a phone, a screen recording) keeps
its timing, `i / fps` where the file has none; `i / fps` for image folders; the
capture clock for cameras. A source that stops mid-stream (a camera that stops
delivering, a file cut short of the length its container promises) raises
`SourceFailure`; `frames_until_failure` turns that into the end of the stream.
"""
from __future__ import annotations

import queue
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import cv2
import numpy as np

from streamface.errors import StreamfaceError
from streamface.io.decode_gate import DECODING, DecodeGate

# a file may end this much before the length its container states without counting as cut
CUT_TOLERANCE_S = 0.25
CAMERA_RETRIES = 3                  # failed reads in a row before a camera counts as gone

IMAGE_ENDINGS = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp", ".pgm", ".ppm"}


class SourceFailure(StreamfaceError):
    """A source stopped delivering mid-stream: a camera unplugged, a file cut short."""


@dataclass(frozen=True)
class Frame:
    """One frame: its index in the source, its time in seconds, and the image (H, W[, C])."""
    index: int
    time_s: float
    image: np.ndarray


class FrameSource:
    """An iterable of Frames, closed after use (`with open_source(...) as src`).

    Attributes
    ----------
    name : str
        What the source is, for messages.
    n_frames : int or None
        The frame count if known.
    fps : float
        The nominal frame rate, frames per second.
    skipped : list of str
        Files of a folder that could not be read.
    failure : str
        Why the stream ended early, set by `frames_until_failure` ("" if it did not).
    """
    name: str = ""
    n_frames: int | None = None
    fps: float = 25.0
    skipped: list[str]
    failure: str = ""

    def __iter__(self) -> Iterator[Frame]:
        raise NotImplementedError

    def close(self) -> None:
        """Release the file or device."""

    def __enter__(self) -> "FrameSource":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class VideoFileSource(FrameSource):
    """A video file, frames stamped with the container's timestamps (else `i / fps`).

    Parameters
    ----------
    path : Path
        The file. An empty or undecodable file is a `StreamfaceError` here; a file
        that stops decoding before the length its container states (by more than
        `CUT_TOLERANCE_S`) raises `SourceFailure` at that point of the iteration.
    """

    def __init__(self, path: Path):
        self.name = str(path)
        if path.stat().st_size == 0:
            raise StreamfaceError(f"cannot read {path}: the file is empty")
        self._cap = cv2.VideoCapture(str(path))
        ok = self._cap.isOpened()
        first = self._cap.read() if ok else (False, None)
        if not first[0]:
            self._cap.release()
            raise StreamfaceError(f"cannot read {path} as a video or an image")
        self._first = first[1]
        self._t0 = self._container_time()
        fps = self._cap.get(cv2.CAP_PROP_FPS)
        self.fps = fps if np.isfinite(fps) and 0 < fps < 1000 else 25.0
        n = int(self._cap.get(cv2.CAP_PROP_FRAME_COUNT))
        self.n_frames = n if n > 0 else None
        # the length the container states (its frame count over its mean frame rate)
        self._stated_s = n / fps if n > 0 and np.isfinite(fps) and fps > 0 else None
        self.skipped = []

    def _container_time(self) -> float | None:
        """The last read frame's presentation time in seconds, if the container has one."""
        ms = self._cap.get(cv2.CAP_PROP_POS_MSEC)
        return ms / 1000.0 if np.isfinite(ms) and ms >= 0 else None

    def _frame_time(self, i: int, previous: float) -> float:
        """Frame i's time from the start (s): the container's, if it moves forward, else i / fps."""
        t = self._container_time()
        if t is not None and self._t0 is not None and t - self._t0 > previous:
            return t - self._t0
        return max(i / self.fps, previous + 1.0 / self.fps)

    def __iter__(self) -> Iterator[Frame]:
        i, t, interval = 0, 0.0, 1.0 / self.fps
        img = self._first
        while True:
            yield Frame(i, t, img)
            ok, img = self._cap.read()
            if not ok:
                break
            i += 1
            t_next = self._frame_time(i, t)
            t, interval = t_next, t_next - t
        self._check_complete(t + interval)

    def _check_complete(self, end_s: float) -> None:
        """Raise SourceFailure if decoding stopped well before the stated length."""
        if self._stated_s is not None and end_s < self._stated_s - max(CUT_TOLERANCE_S, 0.02 * self._stated_s):
            raise SourceFailure(f"the file stops decoding at {end_s:.2f} s of the {self._stated_s:.2f} s "
                                f"its container states (cut or damaged)")

    def close(self) -> None:
        """Release the file."""
        self._cap.release()


def read_image(path: Path) -> np.ndarray | None:
    """An image file as stored (8/16-bit, gray/BGR/BGRA), or None if unreadable."""
    data = np.fromfile(str(path), np.uint8) if path.stat().st_size > 0 else None
    if data is None or data.size == 0:
        return None
    return cv2.imdecode(data, cv2.IMREAD_UNCHANGED)


class ImageSource(FrameSource):
    """One image file as a source of one frame at time 0.

    Parameters
    ----------
    path : Path
        The image (8/16-bit, gray, BGR or BGRA); unreadable is a `StreamfaceError`.
    """

    def __init__(self, path: Path):
        self.name = str(path)
        img = read_image(path)
        if img is None:
            raise StreamfaceError(f"cannot read {path} as an image")
        self._img = img
        self.n_frames = 1
        self.skipped = []

    def __iter__(self) -> Iterator[Frame]:
        yield Frame(0, 0.0, self._img)


class DirectorySource(FrameSource):
    """Image files of a folder in name order; unreadable files are skipped and listed."""

    def __init__(self, path: Path, fps: float = 25.0):
        self.name = str(path)
        self._files = sorted(p for p in path.iterdir() if p.suffix.lower() in IMAGE_ENDINGS and p.is_file())
        if not self._files:
            raise StreamfaceError(f"no images in folder {path} (looked for {', '.join(sorted(IMAGE_ENDINGS))})")
        self.fps = fps
        self.n_frames = len(self._files)
        self.skipped = []

    def __iter__(self) -> Iterator[Frame]:
        i = 0
        for p in self._files:
            img = read_image(p)
            if img is None:
                self.skipped.append(p.name)
                continue
            yield Frame(i, i / self.fps, img)
            i += 1


class CameraSource(FrameSource):
    """A camera by index; frames are stamped with the capture clock."""

    def __init__(self, index: int):
        self.name = f"camera {index}"
        self._cap = cv2.VideoCapture(index)
        if not self._cap.isOpened():
            raise StreamfaceError(f"camera {index} is not available")
        fps = self._cap.get(cv2.CAP_PROP_FPS)
        self.fps = fps if np.isfinite(fps) and 0 < fps < 1000 else 30.0
        self.skipped = []

    def __iter__(self) -> Iterator[Frame]:
        t0 = time.monotonic()
        i = 0
        while True:
            for _ in range(CAMERA_RETRIES):
                ok, img = self._cap.read()
                if ok:
                    break
            else:
                raise SourceFailure(f"{self.name} stopped delivering frames")
            yield Frame(i, time.monotonic() - t0, img)
            i += 1

    def close(self) -> None:
        """Release the camera."""
        self._cap.release()


def open_source(spec: str, fps: float | None = None) -> FrameSource:
    """A source from a command-line SOURCE.

    Parameters
    ----------
    spec : str
        A camera index ("0"), a folder of images, an image file or a video file.
    fps : float or None
        The frame rate of a folder of images (default 25).

    Returns
    -------
    FrameSource

    Raises
    ------
    StreamfaceError
        The path does not exist, or cannot be read as what it looks like.
    """
    if spec.isdigit():
        return CameraSource(int(spec))
    path = Path(spec)
    if not path.exists():
        raise StreamfaceError(f"no such file or folder: {spec}")
    if path.is_dir():
        return DirectorySource(path, fps or 25.0)
    if path.suffix.lower() in IMAGE_ENDINGS:
        return ImageSource(path)
    return VideoFileSource(path)


def frames_until_failure(source: FrameSource) -> Iterator[Frame]:
    """The source's frames until it ends or fails.

    A failure (a camera unplugged, a file cut short: `SourceFailure`, or any other
    exception of the source) ends the iteration; why is kept in `source.failure`.

    Parameters
    ----------
    source : FrameSource

    Yields
    ------
    Frame
    """
    source.failure = ""
    it = iter(source)
    while True:
        try:
            frame = next(it)
        except StopIteration:
            return
        except Exception as e:  # the stream ends; what was written stays
            source.failure = str(e) if isinstance(e, SourceFailure) else f"{type(e).__name__}: {e}"
            return
        yield frame


_END = object()


def read_ahead(source: FrameSource, depth: int = 2, gate: DecodeGate = DECODING) -> Iterator[Frame]:
    """`frames_until_failure(source)`, decoded up to `depth` frames ahead in a thread
    of its own: a file's decoding overlaps the work on the frames before it (while
    `gate` lets it: see `io.decode_gate`).

    Closing the iterator (or leaving a loop over it) stops the thread; a failure ends
    the frames and stays in `source.failure`, as there.

    Parameters
    ----------
    source : FrameSource
        Read only by the thread from now on.
    depth : int
        Frames decoded and waiting at most.
    gate : DecodeGate
        Waited on before each frame is decoded.

    Yields
    ------
    Frame
    """
    waiting: queue.Queue = queue.Queue()
    room = threading.Semaphore(max(1, int(depth)))    # frames decoded, or being decoded, not yet taken
    stop = threading.Event()

    def read() -> None:
        try:
            frames = frames_until_failure(source)
            while room.acquire() and not stop.is_set():
                gate.wait()                            # room first: no frame is decoded to wait
                frame = next(frames, _END)
                if frame is _END:
                    return
                waiting.put(frame)
        finally:
            waiting.put(_END)

    reader = threading.Thread(target=read, name="streamface-read-ahead", daemon=True)
    reader.start()
    try:
        while (frame := waiting.get()) is not _END:
            room.release()
            yield frame
    finally:
        stop.set()
        room.release()                     # a reader waiting for room wakes and sees stop
        reader.join()
