"""`streamface live`: a camera (or a paced file standing in for one) drives a target in a window."""
from __future__ import annotations

import time
from pathlib import Path

import cv2
import numpy as np

from streamface import params as P
from streamface.interrupt import StopOnSigint
from streamface.io.live import LatestFrameSource
from streamface.io.params_csv import ParamsCsvWriter
from streamface.io.sources import open_source
from streamface.pipeline import Retargeter, Smoothing
from streamface.retarget_cmd import PARAMS_EXTRA
from streamface.synth_cmd import SynthRenderer


def run_live(source: str, target_photo: Path | None = None, *, target_video: Path | None = None,
             size=None, side_by_side: bool = False,
             max_seconds: float | None = None, params_out: Path | None = None, calibration_s: float = 1.0,
             msaa: int = 0, smoothing: Smoothing | None = None, window: bool = True,
             warmup_s: float = 0.0, zones: str = "exclusive", pose: bool = True,
             pose_normalise: str = "3d") -> dict:
    """Keys in the window: space or c recalibrates the neutral, q or Esc quits.

    The latency figures leave out the first `warmup_s` seconds (numba and texture
    warm-up, the end of the neutral calibration)."""
    from streamface.render.window import Window
    from streamface.target import target_of

    target = target_of(target_photo, target_video, zones)
    w, h = SynthRenderer.output_size(size, target)
    win = Window(w * (2 if side_by_side else 1), h, "streamface live") if window else None
    renderer = SynthRenderer((w, h), target, samples=msaa, ctx=win.ctx if win else None, zones=zones)
    src = open_source(source)
    is_file = not source.isdigit()
    live = LatestFrameSource(src, pace=is_file)
    rt = Retargeter(renderer, smoothing=smoothing, calibration_frames=max(1, round(calibration_s * src.fps)),
                    side_by_side=side_by_side, live=True, pose=pose, pose_normalise=pose_normalise)
    neutral_view = renderer.render(P.zeros()).copy()
    csv = ParamsCsvWriter(params_out, PARAMS_EXTRA) if params_out else None
    latencies, shown, t_start = [], 0, time.monotonic()
    last_show = t_start
    try:
        with StopOnSigint() as stop:
            while not stop.requested:
                if max_seconds is not None and time.monotonic() - t_start > max_seconds:
                    break
                item = live.read()
                if item is None:
                    break                                   # the source ended or stalled
                results = rt.push(item.frame.index, item.frame.time_s, item.frame.image)
                if csv is not None:
                    for r in results:
                        csv.write(r.index, r.time_s, r.found, r.params, (*r.ear, *r.blink, *r.pose))
                image = results[-1].image if results else neutral_view
                latency = time.monotonic() - item.arrived
                if time.monotonic() - t_start >= warmup_s:
                    latencies.append(latency)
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
                        break
                    if "space" in keys or "c" in keys:
                        rt.recalibrate()
                shown += 1
    finally:
        live.close()
        if win is not None:
            win.close()
        if csv is not None:
            csv.close()
    lat = np.array(latencies) * 1000 if latencies else np.zeros(1)
    return {"shown": shown, "dropped": live.dropped, "latency_p50_ms": float(np.percentile(lat, 50)),
            "latency_p95_ms": float(np.percentile(lat, 95)), "latency_p99_ms": float(np.percentile(lat, 99)),
            "latency_max_ms": float(lat.max()), "measured": len(latencies), "seconds": time.monotonic() - t_start}
