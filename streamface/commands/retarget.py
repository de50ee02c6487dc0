"""`streamface retarget`: a source's expressions onto a target face, into a video."""
from __future__ import annotations

from contextlib import nullcontext
from pathlib import Path

from streamface.interrupt import say_finishing
from streamface.io.live import LatestFrameSource
from streamface.io.sinks import open_sink
from streamface.io.sources import open_source
from streamface.io.vmc import VmcSender, send_result, vmc_summary
from streamface.pipeline.loop import READ_AHEAD, Lane, file_arrivals, live_arrivals, run_loop
from streamface.pipeline.recording import ParamsRecorder
from streamface.pipeline.retargeter import Retargeter, Smoothing
from streamface.progress import Progress
from streamface.published import RENDERER, published_target, retargeter_options
from streamface.render.target_renderer import TargetRenderer
from streamface.temporal.calibrate import first_window_s
from streamface.vision.image_points import points_of_image


def run_retarget(source: str, out: str | Path, target_photo: Path | None = None, *,
                 target_video: Path | None = None, neutral: Path | None = None,
                 params_out: Path | None = None, side_by_side: bool = False, size=None, method: str = "lsq",
                 gain: float = 1.0, calibration_s: float | None = None, fps: float | None = None,
                 smoothing: Smoothing | None = None, progress: bool | None = None, msaa: int = 4,
                 realtime: bool = False, zones: str = "shared", framing: str = "photo", mouth: str = "teeth", lids: str = "shut",
                 vmc: str | None = None, fixed_neutral: bool = False, pose: bool = True, pose_normalise: str = "3d",
                 pose_points: str = "unfiltered", published=False, neutral_frame="head", rest_gate=False, pose_ahead=None) -> dict:
    """A source's expressions onto a target, one output frame per input frame.

    A camera is read through a newest-frame grabber: stale frames are dropped, not queued.

    Parameters
    ----------
    source : str
        A video file, folder of frames, image or camera index.
    out : str or Path
        A video file, a folder for PNG frames (ending in /), "vcam" or "null".
    target_photo, target_video : Path or None
        The target: a frontal photo, or a clip (its first second's neutral);
        neither: the generic model.
    neutral : Path or None
        An image of the subject's neutral; default: estimated (`temporal.calibrate`).
    params_out : Path or None
        Also record the parameter stream (with EARs and blinks) to this CSV.
    side_by_side : bool
        The source with its points beside the target.
    size : (int, int) or None
        Target frame size (default: the photo's with photo framing, else 512x512).
    method : str
        One of solve.solvers.METHODS ("lsq", "lsq-vshift", "lsq-anchored", "thesis").
    gain, calibration_s : float
        Scale of the expressions; the first neutral estimate's window, seconds
        (default: `first_window_s`).
    fps : float or None; smoothing : Smoothing or None; progress : bool or None; msaa : int
        Frame rate of a folder of frames; One Euro settings per channel group (None: the
        defaults); show a progress bar; multisampling of the render.
    realtime : bool
        Pace a file source by its timestamps instead of reading it as fast as possible.
    zones : str
        The model variant of the target and of the subject's solver (see `load_generic`).
    framing, mouth, lids : str
        "photo" or "face" (a steady head-and-shoulders crop); a photo target's open mouth
        (`target.MOUTH_MODES`); its eyes shut: "shut" (`render.closed_lids`) or "stretched".
    vmc : str or None
        HOST:PORT of an avatar app to send each frame's expression to (VMC protocol, `io.vmc`).
    fixed_neutral : bool
        The plain median of the first `calibration_s` seconds, never re-estimated.
    pose, pose_normalise, pose_points, neutral_frame, rest_gate, pose_ahead : bool, str ("3d" or "2d"), str
        ("unfiltered" or "filtered"), str ("head" or "image"), bool, int or None (0 for a camera or `realtime`):
        the head pose on the target, the neutral; see `Retargeter`.
    published : bool
        The published method's extractor, reach and drawing too (`streamface.published`).

    Returns
    -------
    dict
        frames (written), found, interrupted, timings_ms (median per stage), wall_s,
        source_failure ("" or why the source ended early), frame_errors, last_error,
        vmc (the sender's counts, or None).
    """
    renderer = _renderer(target_photo, target_video, size, msaa, zones, framing, mouth, lids, published)
    neutral_pts = points_of_image(neutral) if neutral is not None else None
    camera = source.isdigit()
    calibration_s = first_window_s(calibration_s, camera, fixed_neutral)
    with (VmcSender(vmc) if vmc else nullcontext()) as sender, open_source(source, fps) as src, \
            open_sink(out, src.fps) as sink, (ParamsRecorder(params_out) if params_out else nullcontext()) as recorder, \
            Progress(src.n_frames, "retarget", enabled=progress) as bar:     # (VMC first: a bad address empties nothing)
        rt = Retargeter(renderer, method, smoothing, neutral_pts, max(1, round(calibration_s * src.fps)),
                        gain, side_by_side, adaptive_neutral=not fixed_neutral, pose=pose,
                        pose_normalise=pose_normalise, pose_points=pose_points, neutral_frame=neutral_frame,
                        rest_gate=rest_gate, pose_ahead=0 if camera or realtime else pose_ahead, **retargeter_options(published))
        write = ResultWriter(sink, recorder, sender, bar)
        arrivals = live_arrivals(LatestFrameSource(src)) if camera else file_arrivals(src, realtime, READ_AHEAD)
        report = run_loop(arrivals, [Lane(rt, write)], flush=True, on_interrupt=say_finishing)
        return {"frames": sink.frames, "found": write.found, "interrupted": report.interrupted,
                "timings_ms": rt.timings.medians_ms(), "wall_s": report.wall_s, "source_failure": src.failure,
                "frame_errors": rt.errors + report.frame_errors,
                "last_error": report.last_error or rt.last_error, "vmc": vmc_summary(sender)}


def _renderer(target_photo, target_video, size, msaa, zones, framing, mouth, lids, published) -> TargetRenderer:
    """run_retarget's TargetRenderer of its target options (the generic model without a target)."""
    from streamface.target import target_of

    target = target_of(target_photo, target_video, zones, mouth)
    target = published_target(target) if published else target
    return TargetRenderer(size, target, samples=msaa, zones=zones, framing=framing, shut_eyes=lids == "shut",
                          **(RENDERER if published else {}))


class ResultWriter:
    """retarget's sink in the frame loop: each result's image into the sink, its row into
    the recording, its expression over VMC; counts the frames with a face (`found`).

    Parameters
    ----------
    sink : Sink
        Where the images go (`open_sink`).
    recorder : ParamsRecorder or None
    sender : VmcSender or None
    bar : Progress
    """

    def __init__(self, sink, recorder, sender, bar):
        self.sink, self.recorder, self.sender, self.bar = sink, recorder, sender, bar
        self.found = 0

    def __call__(self, results, arrival) -> None:
        """Take one pushed frame's results (`arrival` unused: files are not paced here)."""
        for r in results:
            self.sink.write(r.image)
            self.found += r.found
            if self.recorder is not None:
                self.recorder.write(r)
            if self.sender is not None:
                send_result(self.sender, r)
            self.bar.update()
