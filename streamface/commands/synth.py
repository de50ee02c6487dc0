"""`streamface synth`: render a parameter stream as an actor video (ground truth for the solvers)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from streamface.io.params_csv import read_params_csv
from streamface.pipeline.playback import write_video
from streamface.render.target_renderer import TargetRenderer


def run_synth(params_csv: Path, out: str | Path, target_photo: Path | None = None,
              size: tuple[int, int] | None = None, fps: float | None = None,
              progress: bool | None = None, zones: str = "shared", framing: str = "photo", mouth: str = "teeth", lids: str = "shut",
              pose: bool = True) -> dict:
    """Render a parameter CSV, one frame per row (with its head pose, if recorded), into a video.

    Parameters
    ----------
    params_csv : Path
        frame, time_s and the 22 channels (other columns ignored; bad rows skipped).
    out : str or Path
        Where the frames go: a video, a PNG folder, "vcam" or "null" (`open_sink`).
    target_photo : Path or None
        The face to animate (None: the shaded generic model).
    size : (int, int) or None
        Frame size (default: the photo's with photo framing, else 512x512).
    fps : float or None
        Frame rate (default: from the median step of time_s, else 25).
    progress : bool or None
        Show a progress bar.
    zones : str
        "shared", "exclusive" or "overlap".
    framing : str
        "photo" (the whole photo) or "face" (a steady head-and-shoulders crop).
    mouth : str
        How a photo target's open mouth is drawn: "teeth", "lit-upper-teeth", "drawn-teeth", "photo-teeth",
        "upper-teeth" or "squeezed" (the earlier way; see `streamface.target.MOUTH_MODES`).
    lids : str
        How a photo target's eyes shut: "shut" (fading to the photo's eyes shut) or
        "stretched" (its lids stretched over them, the earlier way).

    Returns
    -------
    dict
        frames (written), interrupted, problems (the CSV's skipped lines), fps, size.
    """
    from streamface.target import load_target

    track = read_params_csv(params_csv)
    target = load_target(target_photo, zones, mouth) if target_photo else None
    renderer = TargetRenderer(size, target, zones=zones, framing=framing, shut_eyes=lids == "shut")
    if fps is None:
        dt = np.diff(track.time_s)
        fps = float(1.0 / np.median(dt)) if dt.size and np.median(dt) > 0 else 25.0
    played = write_video(track.params, out, renderer, fps, "synth", progress, poses=track.pose if pose else None)
    return {"frames": played.frames, "interrupted": played.interrupted, "problems": track.problems, "fps": fps,
            "size": renderer.size}
