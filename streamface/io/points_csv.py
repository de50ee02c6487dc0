"""The per-frame feature-point CSV: frame, time_s, found, x/y of the 26 points, ear_r, ear_l.

Cells of points that were not found are empty (not zero). Every row is flushed as
it is written, so an interrupted run keeps every frame it finished.
"""
from __future__ import annotations

import math
from pathlib import Path

from streamface.io.csv_rows import RowWriter
from streamface.points import FacePoints, csv_columns

HEADER = ["frame", "time_s", "found", *csv_columns(), "ear_r", "ear_l"]


def _cell(v: float, digits: int) -> str:
    return "" if not math.isfinite(v) else f"{v:.{digits}f}"


class PointsCsvWriter(RowWriter):
    """A points CSV: `frame,time_s,found`, x and y of the 26 points, then both EARs.

    Parameters
    ----------
    path : str or Path
        The file to write; every row is flushed as it is written.
    """

    def __init__(self, path: str | Path):
        super().__init__(path, HEADER)

    def write(self, frame: int, time_s: float, fp: FacePoints) -> None:
        """Write one frame's row: the points in pixels (2 decimals), the EARs (4).

        Parameters
        ----------
        frame : int
            The frame's index in its source.
        time_s : float
            Its time, seconds.
        fp : FacePoints
            The frame's points; NaN coordinates are written as empty cells.
        """
        cells = [str(frame), f"{time_s:.4f}", "1" if fp.found else "0"]
        cells += [_cell(float(v), 2) for v in fp.points.reshape(-1)]
        cells += [_cell(float(v), 4) for v in fp.ear]
        self.write_cells(cells)
