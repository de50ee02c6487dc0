"""`streamface solve`: raw (unsmoothed) muscle parameters of every frame of a source."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from streamface.interrupt import StopOnSigint
from streamface.io.params_csv import ParamsCsvWriter
from streamface.io.sources import frames_until_failure, open_source
from streamface.model.face import load_generic
from streamface.progress import Progress
from streamface.solve.frame import FrameSolver
from streamface.solve.normalize import DegenerateFrame
from streamface.vision.extract import Extractor
from streamface.vision.image_points import points_of_image


def run_solve(source: str, out: Path, neutral_image: Path | None = None, method: str = "lsq",
              fps: float | None = None, progress: bool | None = None, zones: str = "shared") -> dict:
    """Raw (unsmoothed) muscle parameters of every frame of a source, into a CSV.

    Parameters
    ----------
    source : str
        A video file, folder of frames, image or camera index.
    out : Path
        The parameter CSV to write (one flushed row per frame).
    neutral_image : Path or None
        The subject's neutral face; default: the first frame with a face.
    method : str
        "lsq" or "thesis".
    fps : float or None
        Frame rate of a folder of frames (default 25).
    progress : bool or None
        Show a progress bar (None: when stderr is a terminal).
    zones : str
        The model variant solved for, "shared", "exclusive" or "overlap" (see `load_generic`).

    Returns
    -------
    dict
        frames, found (frames with parameters), interrupted, source_failure.
    """
    generic = load_generic(zones)
    fs = FrameSolver(points_of_image(neutral_image), generic, method) if neutral_image is not None else None
    ex = Extractor()
    found = 0
    with open_source(source, fps) as src, ParamsCsvWriter(out) as csv, StopOnSigint() as stop, \
            Progress(src.n_frames, "solve", enabled=progress) as bar:
        for frame in frames_until_failure(src):
            if stop.requested:
                break
            fp = ex.process(frame.image, frame.time_s)
            if fs is None and fp.found:
                try:
                    fs = FrameSolver(fp.points, generic, method)
                except DegenerateFrame:
                    fs = None
            r = fs.solve(fp.points if fp.found else None) if fs is not None else None
            ok = fp.found and r is not None and bool(r.confidence.any())
            csv.write(frame.index, frame.time_s, ok, r.params if r is not None else np.zeros(22))
            found += ok
            bar.update()
        return {"frames": csv.rows, "found": found, "interrupted": stop.requested, "source_failure": src.failure}
