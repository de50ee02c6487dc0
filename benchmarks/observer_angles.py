"""The observer's head rotation per frame, as `../shared/tools/fidelity.py` reads it.

NumPy only, so it runs in the observer's venv too: each frame's rigid MediaPipe points
aligned (Umeyama) onto the median of the first `k` frames', the rotation as yaw,
pitch, roll in streamface's signs (the observer's image axes are y down and z away,
so its yaw and roll have the opposite sign of ours).
"""
from __future__ import annotations

import numpy as np

#: The observer's rigid points (MediaPipe indices) and its signs against ours.
RIGID = [10, 151, 9, 8, 168, 6, 197, 195, 5, 4, 1, 133, 362, 33, 263, 234, 454, 127, 356]
OBSERVER_SIGN = np.array([-1.0, 1.0, -1.0])


def _umeyama_rotation(src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    a, b = src - src.mean(0), dst - dst.mean(0)
    U, _, Vt = np.linalg.svd(b.T @ a / len(src))
    return U @ np.diag([1, 1, np.sign(np.linalg.det(U @ Vt))]) @ Vt


def observer_angles(rows: list, k: int) -> np.ndarray:
    """(n_frames, 3) yaw, pitch, roll (degrees, our signs; NaN without a face) of the
    observer's landmark rows (per frame (478, 3) or None), away from the first k frames."""
    ref = np.median(np.array([r for r in rows[:k] if r is not None]), 0)
    out = np.full((len(rows), 3), np.nan)
    for i, r in enumerate(rows):
        if r is not None:
            R = _umeyama_rotation(r[RIGID], ref[RIGID]).T
            out[i] = np.degrees([np.arcsin(np.clip(-R[2, 0], -1, 1)), np.arctan2(R[2, 1], R[2, 2]),
                                 np.arctan2(R[1, 0], R[0, 0])]) * OBSERVER_SIGN
    return out
