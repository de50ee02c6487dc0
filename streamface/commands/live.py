"""`streamface live`: a camera (or a paced file standing in for one) drives a target in a window."""
from __future__ import annotations

from collections import deque

import time
from contextlib import nullcontext
from pathlib import Path

import cv2
import numpy as np

from streamface import params as P
from streamface.io.live import LatestFrameSource
from streamface.io.sources import open_source
from streamface.io.vmc import VmcSender, send_result, vmc_summary
from streamface.pipeline.loop import Lane, live_arrivals, run_loop
from streamface.pipeline.recording import ParamsRecorder
from streamface.pipeline.retargeter import Retargeter, Smoothing
from streamface.render.target_renderer import TargetRenderer


def run_live(source: str, target_photo: Path | None = None, *, target_video: Path | None = None,
             size=None, side_by_side: bool = False,
             max_seconds: float | None = None, params_out: Path | None = None, calibration_s: float = 1.0,
             msaa: int = 0, smoothing: Smoothing | None = None, window: bool = True,
             warmup_s: float = 0.0, zones: str = "shared", framing: str = "photo", mouth: str = "teeth", lids: str = "shut",
             vmc: str | None = None, pose: bool = True, pose_normalise: str = "3d",
             pose_points: str = "unfiltered", neutral_frame: str = "head", rest_gate: bool = False) -> dict:
    """A camera (or a file paced at its frame rate) drives the target in a window.

    Keys in the window: space or c recalibrates the neutral, q or Esc quits.

    Parameters
    ----------
    source : str
        A camera index, or a video file standing in for a camera.
    target_photo, target_video, size, side_by_side, msaa, smoothing, zones, framing, mouth, lids, vmc, pose, pose_normalise, pose_points, neutral_frame, rest_gate
        As for `run_retarget`.
    max_seconds : float or None
        Stop after this long.
    params_out : Path or None
        Also record every frame read (those still calibrating at the end too).
    calibration_s : float
        Length of the neutral calibration, seconds.
    window : bool
        Show the window (False: the same work without a display, for benchmarks).
    warmup_s : float
        Seconds left out of the latency figures (numba and texture warm-up, the
        end of the neutral calibration).

    Returns
    -------
    dict
        shown, dropped, latency_p50_ms / p95 / p99 / max (arrival to display),
        measured (frames in the latency figures), seconds, source_failure, interrupted
        (Ctrl-C), vmc (the sender's counts, or None).
    """
    from streamface.render.window import Window
    from streamface.target import target_of

    target = target_of(target_photo, target_video, zones, mouth)
    w, h = TargetRenderer.output_size(size, target, framing)
    win = Window(w * (2 if side_by_side else 1), h, "streamface live") if window else None
    renderer = TargetRenderer((w, h), target, samples=msaa, ctx=win.ctx if win else None, zones=zones,
                              framing=framing, shut_eyes=lids == "shut")
    src = open_source(source)
    live = LatestFrameSource(src, pace=not source.isdigit())
    rt = Retargeter(renderer, smoothing=smoothing, calibration_frames=max(1, round(calibration_s * src.fps)),
                    side_by_side=side_by_side, live=True, pose=pose, pose_normalise=pose_normalise,
                    pose_points=pose_points, neutral_frame=neutral_frame, rest_gate=rest_gate)
    view = LiveView(rt, renderer.render(P.zeros()).copy(), win, live)
    try:
        with VmcSender(vmc) if vmc else nullcontext() as view.sender, \
                ParamsRecorder(params_out) if params_out else nullcontext() as view.recorder:
            report = run_loop(live_arrivals(live), [Lane(rt, view)], max_seconds=max_seconds, warmup_s=warmup_s,
                              flush=params_out is not None)
    finally:
        live.close()
        if win is not None:
            win.close()
    lat = np.array(report.latencies_s) * 1000 if report.latencies_s else np.zeros(1)
    return {"shown": view.shown, "dropped": live.dropped, "latency_p50_ms": float(np.percentile(lat, 50)),
            "latency_p95_ms": float(np.percentile(lat, 95)), "latency_p99_ms": float(np.percentile(lat, 99)),
            "latency_max_ms": float(lat.max()), "measured": len(report.latencies_s), "seconds": report.wall_s,
            "source_failure": src.failure, "interrupted": report.interrupted, "vmc": vmc_summary(view.sender)}


class LiveView:
    """The live command's sink: records the results (and sends them over VMC), shows the
    newest with a readout, reads keys.

    Parameters
    ----------
    retargeter : Retargeter
        Recalibrated on space or c.
    neutral_view : ndarray, shape (H, W, 3), uint8
        What is shown while the neutral is being calibrated.
    window : Window or None
        Where to show it (None: count only).
    live : LatestFrameSource
        For the dropped-frames readout.
    """

    def __init__(self, retargeter, neutral_view, window, live):
        self.retargeter, self.neutral_view, self.window, self.live = retargeter, neutral_view, window, live
        self.recorder = None
        self.sender = None                         # a VmcSender, or None
        self.shown = 0
        self._shows: deque[float] = deque()           # the last second's show times (monotonic s)

    def _rate(self, now: float) -> float:
        """Frames shown per second over the last second, this one included (one frame's gap
        alone swung the readout: 38 fps on a 24 fps source)."""
        self._shows.append(now)
        while now - self._shows[0] > 1.0:
            self._shows.popleft()
        span = now - self._shows[0]
        return (len(self._shows) - 1) / span if span > 0 else 0.0

    def __call__(self, results, arrival) -> bool:
        """Take one pushed frame's results; True when the user asks to quit."""
        for r in results:
            if self.recorder is not None:
                self.recorder.write(r)
            if self.sender is not None:
                send_result(self.sender, r)
        if arrival is None:                        # the end: frames still calibrating, recorded
            return False
        image = results[-1].image if results else self.neutral_view
        latency = time.perf_counter() - arrival.arrived
        fps = self._rate(time.monotonic())
        label = "calibrating: look neutral" if self.retargeter.solver is None else \
            f"{fps:4.0f} fps  latency {1000 * latency:4.1f} ms  dropped {self.live.dropped}"
        view = image.copy()
        cv2.putText(view, label, (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 0), 1, cv2.LINE_AA)
        self.shown += 1
        if self.window is None:
            return False
        self.window.show(view)
        keys = self.window.take_keys()
        if "space" in keys or "c" in keys:
            self.retargeter.recalibrate()
        return self.window.should_close or "q" in keys or "escape" in keys
