"""Parameter tracks over time: resampling to a frame rate, averaging and blending recordings."""
from __future__ import annotations

import numpy as np

from streamface.errors import StreamfaceError


def resample(time_s: np.ndarray, params: np.ndarray, fps: float) -> np.ndarray:
    """A parameter track at a fixed frame rate, by linear interpolation of each channel.

    Parameters
    ----------
    time_s : ndarray, shape (T,)
        The track's times, seconds, increasing.
    params : ndarray, shape (T, C)
        Its values.
    fps : float
        The output frame rate: times first, first + 1/fps, ... up to the last.

    Returns
    -------
    ndarray, shape (K, C)
    """
    t = np.arange(time_s[0], time_s[-1] + 0.5 / fps, 1.0 / fps)
    return np.stack([np.interp(t, time_s, params[:, c]) for c in range(params.shape[1])], axis=1)


def combine(tracks, fps: float, mode: str = "first", blend: float = 0.5, attr: str = "params") -> np.ndarray:
    """The applications of thesis ch. 6 on recordings, resampled to `fps`.

    Parameters
    ----------
    tracks : list of ParamsTrack
        The recordings (`io.params_csv.read_params_csv`).
    fps : float
        The output frame rate.
    mode : str
        "first" (the first recording as it is), "average" (the mean expression of
        several people) or "blend" ((1 - blend) A + blend B, in-between expressions
        of two); the last two over the recordings' common time span.
    blend : float
        The weight of the second recording in "blend".
    attr : str
        The tracks' rows to combine: "params", or "pose" (where every track has one).

    Returns
    -------
    ndarray, shape (K, 22) (or (K, 6) for "pose")

    Raises
    ------
    StreamfaceError
        The recordings share no time span, or "blend" was given other than two.
    """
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
