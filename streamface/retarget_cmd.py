"""`streamface retarget`: a source's expressions onto a target face, into a video."""
from __future__ import annotations

from pathlib import Path

from streamface.extract_cmd import points_of_image
from streamface.interrupt import StopOnSigint
from streamface.io.params_csv import ParamsCsvWriter
from streamface.io.sources import open_source
from streamface.io.video import VideoWriter
from streamface.pipeline import Retargeter, Smoothing
from streamface.progress import Progress
from streamface.synth_cmd import SynthRenderer

PARAMS_EXTRA = ("ear_r", "ear_l", "blink_r", "blink_l")


def run_retarget(source: str, out: Path, target_photo: Path | None = None, *, neutral: Path | None = None,
                 params_out: Path | None = None, side_by_side: bool = False, size=None, method: str = "lsq",
                 gain: float = 1.0, calibration_s: float = 1.0, fps: float | None = None,
                 smoothing: Smoothing | None = None, progress: bool | None = None) -> dict:
    from streamface.target import load_target

    target = load_target(target_photo) if target_photo else None
    renderer = SynthRenderer(size, target)
    neutral_pts = points_of_image(neutral) if neutral is not None else None
    video = None
    csv = None
    found = 0
    with open_source(source, fps) as src, StopOnSigint() as stop:
        rt = Retargeter(renderer, method, smoothing, neutral_pts, max(1, round(calibration_s * src.fps)),
                        gain, side_by_side)
        csv = ParamsCsvWriter(params_out, PARAMS_EXTRA) if params_out else None
        try:
            with Progress(src.n_frames, "retarget", enabled=progress) as bar:
                def emit(results):
                    nonlocal video, found
                    for r in results:
                        if video is None:
                            video = VideoWriter(out, r.image.shape[1], r.image.shape[0], src.fps)
                        video.write(r.image)
                        found += r.found
                        if csv is not None:
                            csv.write(r.index, r.time_s, r.found, r.params, (*r.ear, *r.blink))
                        bar.update()

                for frame in src:
                    if stop.requested:
                        break
                    emit(rt.push(frame.index, frame.time_s, frame.image))
                emit(rt.flush())
        finally:
            if video is not None:
                video.close()
            if csv is not None:
                csv.close()
        return {"frames": video.frames if video else 0, "found": found, "interrupted": stop.requested,
                "timings_ms": rt.timings.medians_ms(), "size": video.size if video else None}
