"""Parameter CSVs: `frame,time_s,found,` then the 22 channels (more columns may follow).

The writer flushes every row, so an interrupted run keeps every finished frame. The
reader takes what is valid from files written elsewhere: columns in any order and
extra columns are fine, a missing channel column counts as 0 (neutral); a row with
text, NaN or inf in a number cell, a truncated last line or a time going backwards
is skipped and reported with its line number.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from streamface import params as P
from streamface.errors import StreamfaceError
from streamface.io.csv_rows import RowWriter

HEADER = ["frame", "time_s", "found", *P.CHANNELS]
#: The head pose columns of a recording (see `streamface.temporal.head_motion`): degrees,
#: eye distances and the apparent scale; recordings without them play with a still head.
POSE_COLUMNS = ("yaw_deg", "pitch_deg", "roll_deg", "head_x", "head_y", "head_scale")
NEUTRAL_POSE = (0.0, 0.0, 0.0, 0.0, 0.0, 1.0)


def _extra_cell(v) -> str:
    """Flags as 0/1, whole numbers as they are, other numbers with 4 decimals, NaN empty."""
    if isinstance(v, (bool, np.bool_, int, np.integer)):
        return str(int(v))
    return "" if not math.isfinite(float(v)) else f"{float(v):.4f}"


class ParamsCsvWriter(RowWriter):
    """A parameter CSV: `frame,time_s,found`, the 22 channels, then `extra_columns`.

    Parameters
    ----------
    path : str or Path
        The file to write; every row is flushed as it is written.
    extra_columns : tuple of str
        Names of the columns after the channels (e.g. the EAR and blink flags).
    """

    def __init__(self, path: str | Path, extra_columns: tuple[str, ...] = ()):
        self.extra = tuple(extra_columns)
        super().__init__(path, HEADER + list(self.extra))

    def write(self, frame: int, time_s: float, found: bool, params: np.ndarray, extra=()) -> None:
        """Write one frame's row.

        Parameters
        ----------
        frame : int
            The frame's index in its source.
        time_s : float
            Its time, seconds (4 decimals).
        found : bool
            Whether a face was found and solved.
        params : ndarray, shape (22,)
            The parameter vector (5 decimals).
        extra : sequence
            One value per extra column: flags as 0/1, whole numbers as they are, other
            numbers with 4 decimals, NaN as an empty cell.
        """
        cells = [str(frame), f"{time_s:.4f}", "1" if found else "0"]
        cells += [f"{float(v):.5f}" for v in params]
        cells += [_extra_cell(v) for v in extra]
        self.write_cells(cells)


@dataclass
class ParamsTrack:
    """A read parameter stream: frame (T,), time_s (T,), found (T,), params (T, 22)."""
    frame: np.ndarray
    time_s: np.ndarray
    found: np.ndarray
    params: np.ndarray
    problems: list[str] = field(default_factory=list)
    missing_channels: list[str] = field(default_factory=list)
    pose: np.ndarray | None = None        # (T, 6) POSE_COLUMNS, or None when not recorded


def read_params_csv(path: str | Path) -> ParamsTrack:
    """Read a parameter CSV; raises StreamfaceError only if nothing usable is in it."""
    path = Path(path)
    if not path.exists():
        raise StreamfaceError(f"no such recording: {path}")
    try:
        text = path.read_text(errors="replace")
    except OSError as e:
        raise StreamfaceError(f"cannot read {path}: {e.strerror}") from None
    rows = list(csv.reader(text.splitlines()))
    if not rows:
        raise StreamfaceError(f"{path} is empty")
    header = [h.strip() for h in rows[0]]
    col = {name: i for i, name in enumerate(header)}
    if "time_s" not in col and "frame" not in col:
        raise StreamfaceError(f"{path}: no 'time_s' or 'frame' column; is it a parameter CSV?")
    missing = [c for c in P.CHANNELS if c not in col]
    if len(missing) == P.N_CHANNELS:
        raise StreamfaceError(f"{path}: none of the 22 channel columns is present")
    has_pose = all(c in col for c in POSE_COLUMNS)
    frames, times, found, params, poses, problems = [], [], [], [], [], []
    last_t = -math.inf
    for n, row in enumerate(rows[1:], start=2):
        if not row or all(not c.strip() for c in row):
            continue
        try:
            if len(row) < len(header):
                raise ValueError("the line is cut short")
            vals = np.zeros(P.N_CHANNELS)
            for k, name in enumerate(P.CHANNELS):
                if name in col:
                    v = float(row[col[name]])
                    if not math.isfinite(v):
                        raise ValueError(f"{name} is {row[col[name]].strip()}")
                    vals[k] = v
            fr = int(float(row[col["frame"]])) if "frame" in col else len(frames)
            t = float(row[col["time_s"]]) if "time_s" in col else fr / 25.0
            if not math.isfinite(t):
                raise ValueError("time_s is not a number")
            if t < last_t:
                raise ValueError(f"time goes back ({t:g} s after {last_t:g} s)")
            ok = row[col["found"]].strip() not in ("0", "false", "False") if "found" in col else True
            pose = _pose_cells(row, col) if has_pose else None
        except (ValueError, IndexError) as e:
            problems.append(f"line {n}: {e}")
            continue
        poses.append(pose)
        last_t = t
        frames.append(fr)
        times.append(t)
        found.append(ok)
        params.append(vals)
    if not params:
        raise StreamfaceError(f"{path}: no valid row" + (f" ({problems[0]})" if problems else ""))
    p = np.array(params)
    clamped = P.clamp(p)
    if not np.array_equal(clamped, p):
        problems.append("values outside the channel ranges were clamped")
    return ParamsTrack(np.array(frames), np.array(times), np.array(found), clamped, problems, missing,
                       np.array(poses) if has_pose else None)


def _pose_cells(row: list[str], col: dict[str, int]) -> list[float]:
    """A row's pose; empty cells (a frame without a pose) are the neutral pose."""
    out = []
    for name, neutral in zip(POSE_COLUMNS, NEUTRAL_POSE):
        cell = row[col[name]].strip()
        v = float(cell) if cell else neutral
        if not math.isfinite(v):
            raise ValueError(f"{name} is {cell}")
        out.append(v)
    return out
