"""`streamface extract`: feature points of every frame of a source into a CSV."""
from __future__ import annotations

from pathlib import Path

from streamface.interrupt import StopOnSigint
from streamface.io.points_csv import PointsCsvWriter
from streamface.io.sources import frames_until_failure, open_source
from streamface.io.video import VideoWriter
from streamface.progress import Progress
from streamface.vision.extract import Extractor, as_bgr
from streamface.vision.overlay import draw_points


def run_extract(source: str, out: Path, overlay: Path | None = None, fps: float | None = None,
                max_frames: int | None = None, progress: bool | None = None) -> dict:
    """The 26 feature points and both EARs of every frame of a source, into a CSV.

    Parameters
    ----------
    source : str
        A video file, folder of frames, image or camera index.
    out : Path
        The points CSV to write (one flushed row per frame).
    overlay : Path or None
        Also write the frames with the points drawn (a video).
    fps : float or None
        Frame rate of a folder of frames (default 25).
    max_frames : int or None
        Stop after this many frames.
    progress : bool or None
        Show a progress bar (None: when stderr is a terminal).

    Returns
    -------
    dict
        frames (rows written), found (with a face), skipped (unreadable files of a
        folder), interrupted (Ctrl-C), source_failure ("" or why it ended early).
    """
    ex = Extractor()
    found = 0
    with open_source(source, fps) as src, PointsCsvWriter(out) as csv, StopOnSigint() as stop:
        total = src.n_frames if max_frames is None else min(src.n_frames or max_frames, max_frames)
        video = None
        try:
            with Progress(total, "extract", enabled=progress) as bar:
                for frame in frames_until_failure(src):
                    if stop.requested or (max_frames is not None and frame.index >= max_frames):
                        break
                    fp = ex.process(frame.image, frame.time_s)
                    csv.write(frame.index, frame.time_s, fp)
                    found += fp.found
                    if overlay is not None:
                        bgr = as_bgr(frame.image)
                        if bgr is not None:
                            if video is None:
                                video = VideoWriter(overlay, bgr.shape[1], bgr.shape[0], src.fps)
                            if bgr.shape[1::-1] == video.size:
                                video.write(draw_points(bgr, fp)[:, :, ::-1])
                    bar.update()
        finally:
            if video is not None:
                video.close()
        return {"frames": csv.rows, "found": found, "skipped": list(src.skipped),
                "interrupted": stop.requested, "source_failure": src.failure}
