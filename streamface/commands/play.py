"""`streamface play`: a parameter recording (one, the average of several, a blend of two) onto any face."""
from __future__ import annotations

from contextlib import nullcontext
from pathlib import Path

from streamface import params as P
from streamface.io.params_csv import read_params_csv
from streamface.io.vmc import VmcSender, vmc_summary
from streamface.pipeline.playback import write_video
from streamface.render.target_renderer import TargetRenderer
from streamface.temporal.tracks import combine


def run_play(recordings: list[Path], out: str | Path, target_photo: Path | None = None, size=None,
             fps: float = 30.0, mode: str = "first", blend: float = 0.5, gain: float = 1.0,
             progress: bool | None = None, zones: str = "shared", framing: str = "photo", mouth: str = "teeth", lids: str = "shut",
             vmc: str | None = None, pose: bool = True) -> dict:
    """Render one recording, the average of several, or a blend of two, resampled to fps.

    Parameters
    ----------
    recordings : list of Path
        Parameter CSVs (from retarget --params-out, solve, or elsewhere).
    out : str or Path
        Where the frames go: a video, a PNG folder, "vcam" or "null" (`open_sink`).
    target_photo : Path or None
        The face to drive (None: the generic model).
    size : (int, int) or None
        Frame size (default: the photo's with photo framing, else 512x512).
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
        "shared", "exclusive" or "overlap".
    framing : str
        "photo" (the whole photo) or "face" (a steady head-and-shoulders crop).
    mouth : str
        How a photo target's open mouth is drawn: "teeth", "lit-upper-teeth", "drawn-teeth", "photo-teeth",
        "upper-teeth" or "squeezed" (the earlier way; see `streamface.target.MOUTH_MODES`).
    lids : str
        How a photo target's eyes shut: "shut" (fading to the photo's eyes shut) or
        "stretched" (its lids stretched over them, the earlier way).
    vmc : str or None
        HOST:PORT of an avatar app: each frame is sent there too (VMC protocol),
        and the playback is paced at fps.
    pose : bool
        Render the recorded head pose (where every recording has one; else still).

    Returns
    -------
    dict
        frames, interrupted, problems (skipped lines, per file), fps, size, vmc
        (the sender's counts, or None).
    """
    from streamface.target import load_target

    tracks = [read_params_csv(p) for p in recordings]
    rows = P.clamp(combine(tracks, fps, mode, blend) * gain)
    target = load_target(target_photo, zones, mouth) if target_photo else None
    renderer = TargetRenderer(size, target, zones=zones, framing=framing, shut_eyes=lids == "shut")
    poses = combine(tracks, fps, mode, blend, "pose") if pose and all(tr.pose is not None for tr in tracks) \
        else None
    with VmcSender(vmc) if vmc else nullcontext() as sender:
        played = write_video(rows, out, renderer, fps, "play", progress, vmc=sender, poses=poses)
    problems = [f"{r}: {line}" for r, tr in zip(recordings, tracks) for line in tr.problems]
    return {"frames": played.frames, "interrupted": played.interrupted, "problems": problems, "fps": fps,
            "size": renderer.size, "vmc": vmc_summary(sender)}
