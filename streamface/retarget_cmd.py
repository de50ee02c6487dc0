"""`streamface retarget`: a source's expressions onto a target face, into a video."""
from __future__ import annotations

import time
from pathlib import Path

from streamface.extract_cmd import points_of_image
from streamface.interrupt import StopOnSigint
from streamface.io.params_csv import ParamsCsvWriter
from streamface.io.sources import frames_until_failure, open_source
from streamface.io.sinks import open_sink
from streamface.pipeline import Retargeter, Smoothing
from streamface.progress import Progress
from streamface.synth_cmd import SynthRenderer
from streamface.temporal.head_motion import POSE_COLUMNS

PARAMS_EXTRA = ("ear_r", "ear_l", "blink_r", "blink_l", *POSE_COLUMNS)


def newest_frames(src):
    """A camera's frames through a newest-frame grabber: stale frames are dropped,
    not queued, so a slow frame cannot build up a backlog."""
    from streamface.io.live import LatestFrameSource

    live = LatestFrameSource(src)
    try:
        while (item := live.read()) is not None:
            yield item.frame
    finally:
        live.close()


def run_retarget(source: str, out: str | Path, target_photo: Path | None = None, *,
                 target_video: Path | None = None, neutral: Path | None = None,
                 params_out: Path | None = None, side_by_side: bool = False, size=None, method: str = "lsq",
                 gain: float = 1.0, calibration_s: float = 1.0, fps: float | None = None,
                 smoothing: Smoothing | None = None, progress: bool | None = None, msaa: int = 4,
                 realtime: bool = False, zones: str = "exclusive", pose: bool = True,
                 pose_normalise: str = "3d") -> dict:
    """out: a video file, a folder for PNG frames, or "null". realtime: pace a file
    source by its timestamps instead of reading it as fast as possible. zones: the
    model variant of the target and of the subject's solver (see `load_generic`)."""
    from streamface.target import target_of

    target = target_of(target_photo, target_video, zones)
    renderer = SynthRenderer(size, target, samples=msaa, zones=zones)
    neutral_pts = points_of_image(neutral) if neutral is not None else None
    csv = None
    found = 0
    t_start = time.perf_counter()
    with open_source(source, fps) as src, open_sink(out, src.fps) as sink, StopOnSigint() as stop:
        rt = Retargeter(renderer, method, smoothing, neutral_pts, max(1, round(calibration_s * src.fps)),
                        gain, side_by_side, pose=pose, pose_normalise=pose_normalise)
        csv = ParamsCsvWriter(params_out, PARAMS_EXTRA) if params_out else None
        try:
            with Progress(src.n_frames, "retarget", enabled=progress) as bar:
                def emit(results):
                    nonlocal found
                    for r in results:
                        t0 = time.perf_counter()
                        sink.write(r.image)
                        rt.timings.add("encode", time.perf_counter() - t0)
                        found += r.found
                        if csv is not None:
                            csv.write(r.index, r.time_s, r.found, r.params, (*r.ear, *r.blink, *r.pose))
                        bar.update()

                clock0 = time.monotonic()
                frames = newest_frames(src) if source.isdigit() else frames_until_failure(src)
                t_arrival = time.perf_counter()
                for frame in frames:
                    t_decoded = time.perf_counter()
                    if stop.requested:
                        break
                    if realtime:
                        wait = frame.time_s - (time.monotonic() - clock0)
                        if wait > 0:
                            time.sleep(wait)
                            t_arrival = t_decoded = time.perf_counter()
                    rt.timings.add("decode", t_decoded - t_arrival)
                    emit(rt.push(frame.index, frame.time_s, frame.image))
                    rt.timings.add("end_to_end", time.perf_counter() - t_arrival)
                    t_arrival = time.perf_counter()
                emit(rt.flush())
        finally:
            if csv is not None:
                csv.close()
        wall = time.perf_counter() - t_start
        return {"frames": sink.frames, "found": found, "interrupted": stop.requested,
                "timings_ms": rt.timings.medians_ms(), "wall_s": wall, "source_failure": src.failure,
                "frame_errors": rt.errors, "last_error": rt.last_error}
