"""`streamface play`: a parameter recording (one, the average of several, a blend of two) onto any face."""
from __future__ import annotations

from pathlib import Path

from streamface import params as P
from streamface.io.params_csv import read_params_csv
from streamface.pipeline.playback import write_video
from streamface.render.target_renderer import TargetRenderer
from streamface.temporal.tracks import combine


def run_play(recordings: list[Path], out: Path, target_photo: Path | None = None, size=None,
             fps: float = 30.0, mode: str = "first", blend: float = 0.5, gain: float = 1.0,
             progress: bool | None = None, zones: str = "exclusive", pose: bool = True) -> dict:
    """Render one recording, the average of several, or a blend of two, resampled to fps.

    Parameters
    ----------
    recordings : list of Path
        Parameter CSVs (from retarget --params-out, solve, or elsewhere).
    out : Path
        The video to write.
    target_photo : Path or None
        The face to drive (None: the generic model).
    size : (int, int) or None
        Frame size (default: the photo's, or 512x512).
    fps : float
        Output frame rate; the recordings are resampled by their time_s.
    mode : str
        "first" (one recording), "average" or "blend" (see `temporal.tracks.combine`).
    blend : float
        The blend's weight of the second recording.
    gain : float
        Scale of the expressions (then clamped to the channel ranges).
    progress : bool or None
        Show a progress bar.
    zones : str
        "exclusive" or "overlap".
    pose : bool
        Render the recorded head pose (where every recording has one; else still).

    Returns
    -------
    dict
        frames, problems (skipped lines, per file), fps, size.
    """
    from streamface.target import load_target

    tracks = [read_params_csv(p) for p in recordings]
    rows = P.clamp(combine(tracks, fps, mode, blend) * gain)
    target = load_target(target_photo, zones) if target_photo else None
    renderer = TargetRenderer(size, target, zones=zones)
    poses = combine(tracks, fps, mode, blend, "pose") if pose and all(tr.pose is not None for tr in tracks) \
        else None
    frames = write_video(rows, out, renderer, fps, "play", progress, poses)
    problems = [f"{r}: {line}" for r, tr in zip(recordings, tracks) for line in tr.problems]
    return {"frames": frames, "problems": problems, "fps": fps, "size": renderer.size}
