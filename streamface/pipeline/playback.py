"""Playback: rows of parameters rendered on a target, frame by frame, into a video file."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from streamface.interrupt import StopOnSigint
from streamface.io.video import VideoWriter
from streamface.progress import Progress
from streamface.render.target_renderer import TargetRenderer


def write_video(rows: np.ndarray, out: Path, renderer: TargetRenderer, fps: float, label: str,
                progress: bool | None = None, poses: np.ndarray | None = None) -> int:
    """Render each parameter row into a video file.

    Ctrl-C stops after the current frame; the file stays playable.

    Parameters
    ----------
    rows : ndarray, shape (K, 22)
        One parameter vector per output frame.
    out : Path
        The video to write (.mp4, .avi, .webm).
    renderer : TargetRenderer
        Draws each row; its `size` is the frame size.
    fps : float
        Frame rate of the video, frames per second.
    label : str
        The progress bar's label.
    progress : bool or None
        Show the progress bar (None: when stderr is a terminal).
    poses : ndarray, shape (K, 6), or None
        The head pose of each frame (see `streamface.render.posed`); None: still.

    Returns
    -------
    int
        The frames written.
    """
    w, h = renderer.size
    with VideoWriter(out, w, h, fps) as video, StopOnSigint() as stop, \
            Progress(len(rows), label, enabled=progress) as bar:
        for k, p in enumerate(rows):
            if stop.requested:
                break
            video.write(renderer.render(p, poses[k] if poses is not None else None))
            bar.update()
        return video.frames
