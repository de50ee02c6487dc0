"""`streamface solve`: raw (unsmoothed) muscle parameters of every frame of a source."""
from __future__ import annotations

from pathlib import Path

from streamface.interrupt import say_finishing
from streamface.io.live import LatestFrameSource
from streamface.io.sources import open_source
from streamface.pipeline.loop import READ_AHEAD, Lane, file_arrivals, live_arrivals, run_loop
from streamface.pipeline.recording import ParamsRecorder
from streamface.pipeline.retargeter import Retargeter, Smoothing
from streamface.progress import Progress
from streamface.published import retargeter_options
from streamface.temporal.calibrate import first_window_s
from streamface.vision.image_points import points_of_image


def run_solve(source: str, out: Path, neutral_image: Path | None = None, method: str = "lsq",
              fps: float | None = None, progress: bool | None = None, zones: str = "shared",
              calibration_s: float | None = None, fixed_neutral: bool = False,
              pose_normalise: str = "3d", pose_points: str = "unfiltered", published: bool = False,
              neutral_frame: str = "head", rest_gate: bool = False) -> dict:
    """Raw (unsmoothed) muscle parameters of every frame of a source, into a CSV.

    The subject's neutral is found as in `streamface retarget` (the least expressive
    frames, kept up to date; see `temporal.calibrate`) unless `neutral_image` is given;
    expression is measured in the head's own frame. Rows are a recording's columns
    (`pipeline.recording.RECORDING_EXTRA`: EAR, blink flags, head pose) with the
    solver's own 22 channels: no gain, no smoothing, the lids as solved.

    Parameters
    ----------
    source : str
        A video file, folder of frames, image or camera index.
    out : Path
        The parameter CSV to write (one flushed row per frame).
    neutral_image : Path or None
        The subject's neutral face; default: estimated from the stream.
    method : str
        One of solve.solvers.METHODS ("lsq", "lsq-vshift", "lsq-anchored", "thesis").
    fps : float or None
        Frame rate of a folder of frames (default 25).
    progress : bool or None
        Show a progress bar (None: when stderr is a terminal).
    zones : str
        The model variant solved for, "shared", "exclusive" or "overlap" (see `load_generic`).
    calibration_s : float or None
        Window of the first neutral estimate, seconds (default: `first_window_s`).
    fixed_neutral : bool
        The plain median of the first second as the neutral, never re-estimated.
    pose_normalise : str
        "3d" (the head's turn and nod undone) or "2d" (the thesis's roll and scale only).
    pose_points : str
        The points the recorded head pose is solved from, "unfiltered" or "filtered" (see `Retargeter`).
    neutral_frame : str
        Where the adaptive neutral is re-estimated, "head" or "image" (see `Retargeter`).
    rest_gate : bool
        Hold a face part at rest within the rest frames' scatter (see `Retargeter`).
    published : bool
        The published method's extractor and reach too (`streamface.published`; the
        command line sets its other options).

    Returns
    -------
    dict
        frames, found (frames with parameters), interrupted, source_failure.
    """
    neutral = points_of_image(neutral_image) if neutral_image is not None else None
    camera = source.isdigit()
    with open_source(source, fps) as src, ParamsRecorder(out, raw=True) as rec, \
            Progress(src.n_frames, "solve", enabled=progress) as bar:
        calibration_s = first_window_s(calibration_s, camera, fixed_neutral)
        rt = Retargeter(None, method, Smoothing(None, None, None), neutral,
                        max(1, round(calibration_s * src.fps)),
                        adaptive_neutral=not fixed_neutral, pose_normalise=pose_normalise, zones=zones,
                        pose_points=pose_points, neutral_frame=neutral_frame, rest_gate=rest_gate,
                        pose_ahead=0 if camera else None,          # a camera's rows never wait
                        **{**retargeter_options(published), "eyes_from_ear": False})
        write = _RowWriter(rec, bar)
        arrivals = live_arrivals(LatestFrameSource(src)) if camera else file_arrivals(src, ahead=READ_AHEAD)
        report = run_loop(arrivals, [Lane(rt, write)], flush=True, on_interrupt=say_finishing)
        return {"frames": rec.rows, "found": write.found, "interrupted": report.interrupted,
                "source_failure": src.failure}


class _RowWriter:
    """solve's sink in the frame loop: each result's raw parameters as a recording row."""

    def __init__(self, recorder: ParamsRecorder, bar: Progress):
        self.recorder, self.bar, self.found = recorder, bar, 0

    def __call__(self, results, arrival) -> None:
        for r in results:
            self.found += self.recorder.write(r)
            self.bar.update()
