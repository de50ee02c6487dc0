"""Parameter tracks over time: resampling to a frame rate, averaging and blending recordings."""
from __future__ import annotations

import numpy as np

from streamface.errors import StreamfaceError


def resample(time_s: np.ndarray, params: np.ndarray, fps: float) -> np.ndarray:
    """Parameters at the output frame times first..last time_s step 1/fps, by linear
    interpolation of each channel: (K, 22)."""
    t = np.arange(time_s[0], time_s[-1] + 0.5 / fps, 1.0 / fps)
    return np.stack([np.interp(t, time_s, params[:, c]) for c in range(params.shape[1])], axis=1)


def combine(tracks, fps: float, mode: str = "first", blend: float = 0.5, attr: str = "params") -> np.ndarray:
    """The applications of thesis ch. 6 on recordings resampled to `fps` over their common
    time span: "average" (the mean expression of several people), "blend" ((1 - b) A + b B,
    in-between expressions of two), or "first" (one recording as it is). attr: the
    tracks' rows to combine ("params", or "pose" where every track has one)."""
    if mode == "first":
        return resample(tracks[0].time_s, getattr(tracks[0], attr), fps)
    start = max(tr.time_s[0] for tr in tracks)
    end = min(tr.time_s[-1] for tr in tracks)
    if end < start:
        raise StreamfaceError("the recordings share no time span to combine")
    t = np.arange(start, end + 0.5 / fps, 1.0 / fps)
    rows = [np.stack([np.interp(t, tr.time_s, getattr(tr, attr)[:, c]) for c in range(getattr(tr, attr).shape[1])],
                     axis=1) for tr in tracks]
    if mode == "average":
        return np.mean(rows, axis=0)
    if mode == "blend":
        if len(rows) != 2:
            raise StreamfaceError("--blend takes exactly two recordings")
        return (1.0 - blend) * rows[0] + blend * rows[1]
    return rows[0]
