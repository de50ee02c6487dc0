"""Playback: rows of parameters rendered on a target, frame by frame, into a sink."""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from streamface.interrupt import StopOnSigint
from streamface.io.sinks import open_sink
from streamface.progress import Progress
from streamface.render.target_renderer import TargetRenderer
from streamface.solve.pose import rotation_from_euler


@dataclass(frozen=True)
class PlaybackReport:
    """frames: frames written; interrupted: Ctrl-C ended the playback."""
    frames: int
    interrupted: bool


def write_video(rows: np.ndarray, out: str | Path, renderer: TargetRenderer, fps: float, label: str,
                progress: bool | None = None, vmc=None, poses: np.ndarray | None = None) -> PlaybackReport:
    """Render each parameter row into a sink (a video file, PNG folder, vcam or null).

    Ctrl-C stops after the current frame; the file stays playable.

    Parameters
    ----------
    rows : ndarray, shape (K, 22)
        One parameter vector per output frame.
    out : str or Path
        Where the frames go (see `open_sink`).
    renderer : TargetRenderer
        Draws each row; its `size` is the frame size.
    fps : float
        Frame rate of the output, frames per second.
    label : str
        The progress bar's label.
    progress : bool or None
        Show the progress bar (None: when stderr is a terminal).
    vmc : VmcSender or None
        Also send each row to an avatar app; the playback is then paced at `fps`.
    poses : ndarray, shape (K, 6), or None
        The head pose of each frame (see `streamface.render.posed`); None: still.

    Returns
    -------
    PlaybackReport
    """
    clock0 = time.monotonic()
    with open_sink(out, fps) as sink, StopOnSigint() as stop, \
            Progress(len(rows), label, enabled=progress) as bar:
        for k, p in enumerate(rows):
            if stop.requested:
                break
            if vmc is not None:
                wait = k / fps - (time.monotonic() - clock0)
                if wait > 0:
                    time.sleep(wait)
                turn = None if poses is None else rotation_from_euler(*poses[k][:3])
                vmc.send(k / fps, p, head_rotation=turn)
            sink.write(renderer.render(p, poses[k] if poses is not None else None))
            bar.update()
        return PlaybackReport(sink.frames, stop.requested)
