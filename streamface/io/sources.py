"""Frame sources: a video file, a camera, a folder of images or one image, behind one interface.

    with open_source("clip.mp4") as src:
        for frame in src:            # Frame(index, time_s, image BGR uint8 or as stored)
            ...

Timestamps travel with the frames: the container's frame rate for video files,
`fps` for image folders, the capture clock for cameras.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import cv2
import numpy as np

from streamface.errors import StreamfaceError

IMAGE_ENDINGS = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp", ".pgm", ".ppm"}


@dataclass(frozen=True)
class Frame:
    """One frame: its index in the source, its time in seconds, and the image (H, W[, C])."""
    index: int
    time_s: float
    image: np.ndarray


class FrameSource:
    """Iterable of Frames; `n_frames` is the count if known, else None."""
    name: str = ""
    n_frames: int | None = None
    fps: float = 25.0
    skipped: list[str]
    failure: str = ""

    def __iter__(self) -> Iterator[Frame]:
        raise NotImplementedError

    def close(self) -> None:
        pass

    def __enter__(self) -> "FrameSource":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class VideoFileSource(FrameSource):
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
        fps = self._cap.get(cv2.CAP_PROP_FPS)
        self.fps = fps if np.isfinite(fps) and 0 < fps < 1000 else 25.0
        n = int(self._cap.get(cv2.CAP_PROP_FRAME_COUNT))
        self.n_frames = n if n > 0 else None
        self.skipped = []

    def __iter__(self) -> Iterator[Frame]:
        i = 0
        img = self._first
        while img is not None:
            yield Frame(i, i / self.fps, img)
            i += 1
            ok, img = self._cap.read()
            if not ok:
                img = None

    def close(self) -> None:
        self._cap.release()


def read_image(path: Path) -> np.ndarray | None:
    """An image file as stored (8/16-bit, gray/BGR/BGRA), or None if unreadable."""
    data = np.fromfile(str(path), np.uint8) if path.stat().st_size > 0 else None
    if data is None or data.size == 0:
        return None
    return cv2.imdecode(data, cv2.IMREAD_UNCHANGED)


class ImageSource(FrameSource):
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
            ok, img = self._cap.read()
            if not ok:
                return
            yield Frame(i, time.monotonic() - t0, img)
            i += 1

    def close(self) -> None:
        self._cap.release()


def open_source(spec: str, fps: float | None = None) -> FrameSource:
    """A source from a command-line SOURCE: camera index, folder, image or video file."""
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
    """The source's frames until it ends or fails; a failure (a camera unplugged, a
    file that breaks mid-way) ends the iteration and is kept in `source.failure`."""
    source.failure = ""
    it = iter(source)
    while True:
        try:
            frame = next(it)
        except StopIteration:
            return
        except Exception as e:  # the stream ends; what was written stays
            source.failure = f"{type(e).__name__}: {e}"
            return
        yield frame
