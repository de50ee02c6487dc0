"""Recording a retargeted stream: each FrameResult as a row of a parameter CSV."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from streamface import params as P
from streamface.io.params_csv import POSE_COLUMNS, ParamsCsvWriter
from streamface.pipeline.retargeter import FrameResult

# the columns a recording has after the 22 channels: both eye aspect ratios and blink
# flags, and the head pose (see `streamface.temporal.head_motion`)
RECORDING_EXTRA = ("ear_r", "ear_l", "blink_r", "blink_l", *POSE_COLUMNS)


class ParamsRecorder:
    """`with ParamsRecorder(path) as rec: rec.write(result)`: one flushed CSV row per frame.

    Parameters
    ----------
    path : str or Path
        The CSV to write: `frame,time_s,found`, the 22 channels, then `RECORDING_EXTRA`.
    raw : bool
        Write the solver's own output (`FrameResult.solved`: no gain, no smoothing, the
        lids as solved; `found` only where it solved) instead of the parameters shown.
    """

    def __init__(self, path: str | Path, raw: bool = False):
        self.csv = ParamsCsvWriter(path, RECORDING_EXTRA)
        self.raw = raw

    @property
    def rows(self) -> int:
        """Rows written so far."""
        return self.csv.rows

    def write(self, r: FrameResult) -> bool:
        """Append one frame's row (its parameters, EAR, blink flags and head pose);
        returns its `found`."""
        found, params = r.found, r.params
        if self.raw:
            found = r.found and r.solved is not None
            params = r.solved if found else np.zeros(P.N_CHANNELS)
        self.csv.write(r.index, r.time_s, found, params, (*r.ear, *r.blink, *r.pose))
        return found

    def close(self) -> None:
        """Close the file (every row is already on disk)."""
        self.csv.close()

    def __enter__(self) -> "ParamsRecorder":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
