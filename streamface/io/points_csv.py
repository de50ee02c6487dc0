"""The per-frame feature-point CSV: frame, time_s, found, x/y of the 26 points, ear_r, ear_l.

Cells of points that were not found are empty (not zero). Every row is flushed as
it is written, so an interrupted run keeps every frame it finished.
"""
from __future__ import annotations

import math
from pathlib import Path

from streamface.errors import StreamfaceError
from streamface.points import FacePoints, csv_columns

HEADER = ["frame", "time_s", "found", *csv_columns(), "ear_r", "ear_l"]


def _cell(v: float, digits: int) -> str:
    return "" if not math.isfinite(v) else f"{v:.{digits}f}"


class PointsCsvWriter:
    def __init__(self, path: str | Path):
        self.path = Path(path)
        try:
            self._f = open(self.path, "w", newline="", buffering=1)
        except OSError as e:
            raise StreamfaceError(f"cannot write {self.path}: {e.strerror}") from None
        self._f.write(",".join(HEADER) + "\n")
        self.rows = 0

    def write(self, frame: int, time_s: float, fp: FacePoints) -> None:
        cells = [str(frame), f"{time_s:.4f}", "1" if fp.found else "0"]
        cells += [_cell(float(v), 2) for v in fp.points.reshape(-1)]
        cells += [_cell(float(v), 4) for v in fp.ear]
        self._f.write(",".join(cells) + "\n")
        self._f.flush()
        self.rows += 1

    def close(self) -> None:
        if not self._f.closed:
            self._f.close()

    def __enter__(self) -> "PointsCsvWriter":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
