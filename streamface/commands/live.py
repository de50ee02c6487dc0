"""`streamface live`: a camera (or a paced file standing in for one) drives a target in a window."""
from __future__ import annotations

import time
from contextlib import nullcontext
from pathlib import Path

import cv2
import numpy as np

from streamface import params as P
from streamface.io.live import LatestFrameSource
from streamface.io.sources import open_source
from streamface.pipeline.loop import Lane, live_arrivals, run_loop
from streamface.pipeline.recording import ParamsRecorder
from streamface.pipeline.retargeter import Retargeter, Smoothing
from streamface.render.target_renderer import TargetRenderer


def run_live(source: str, target_photo: Path | None = None, *, target_video: Path | None = None,
             size=None, side_by_side: bool = False,
             max_seconds: float | None = None, params_out: Path | None = None, calibration_s: float = 1.0,
             msaa: int = 0, smoothing: Smoothing | None = None, window: bool = True,
             warmup_s: float = 0.0, zones: str = "exclusive", pose: bool = True,
             pose_normalise: str = "3d") -> dict:
    """Keys in the window: space or c recalibrates the neutral, q or Esc quits.

    The latency figures (arrival to display) leave out the first `warmup_s` seconds
    (numba and texture warm-up, the end of the neutral calibration)."""
    from streamface.render.window import Window
    from streamface.target import target_of

    target = target_of(target_photo, target_video, zones)
    w, h = TargetRenderer.output_size(size, target)
    win = Window(w * (2 if side_by_side else 1), h, "streamface live") if window else None
    renderer = TargetRenderer((w, h), target, samples=msaa, ctx=win.ctx if win else None, zones=zones)
    src = open_source(source)
    live = LatestFrameSource(src, pace=not source.isdigit())
    rt = Retargeter(renderer, smoothing=smoothing, calibration_frames=max(1, round(calibration_s * src.fps)),
                    side_by_side=side_by_side, live=True, pose=pose, pose_normalise=pose_normalise)
    neutral_view = renderer.render(P.zeros()).copy()
    shown = 0
    last_show = time.monotonic()
    try:
        with ParamsRecorder(params_out) if params_out else nullcontext() as recorder:
            def show(results, arrival) -> bool:
                nonlocal shown, last_show
                if recorder is not None:
                    for r in results:
                        recorder.write(r)
                image = results[-1].image if results else neutral_view
                latency = time.perf_counter() - arrival.arrived
                now = time.monotonic()
                fps = 1.0 / max(now - last_show, 1e-6)
                last_show = now
                label = "calibrating: look neutral" if rt.solver is None else \
                    f"{fps:4.0f} fps  latency {1000 * latency:4.1f} ms  dropped {live.dropped}"
                view = image.copy()
                cv2.putText(view, label, (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 0), 1, cv2.LINE_AA)
                if win is not None:
                    win.show(view)
                    keys = win.take_keys()
                    if win.should_close or "q" in keys or "escape" in keys:
                        return True
                    if "space" in keys or "c" in keys:
                        rt.recalibrate()
                shown += 1
                return False

            report = run_loop(live_arrivals(live), [Lane(rt, show)], max_seconds=max_seconds, warmup_s=warmup_s)
    finally:
        live.close()
        if win is not None:
            win.close()
    lat = np.array(report.latencies_s) * 1000 if report.latencies_s else np.zeros(1)
    return {"shown": shown, "dropped": live.dropped, "latency_p50_ms": float(np.percentile(lat, 50)),
            "latency_p95_ms": float(np.percentile(lat, 95)), "latency_p99_ms": float(np.percentile(lat, 99)),
            "latency_max_ms": float(lat.max()), "measured": len(report.latencies_s), "seconds": report.wall_s,
            "source_failure": src.failure}
