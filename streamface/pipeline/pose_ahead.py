"""Solved frames held until the drawn head pose a few frames later is known.

    ahead = PoseAhead(1)
    for item, pose in ahead.push(item, its_pose): draw(item, pose)   # the frame before, with this pose
    for item, pose in ahead.drain(): draw(item, pose)                 # at the end of the source

The drawn pose is One Euro filtered as it arrives (`temporal.head_motion`), and a causal
filter lags: against the observer's source angles our filtered pose correlates best
taken 1-2 frames earlier, the unfiltered one at 0 (franck, cap12_edit, cap13_edit2;
docs/pose.md, session 12). A file can look ahead: each frame is drawn with the filtered
pose of the frame `frames` later, the filter itself unchanged, so a still head is as
still as before and a turn is drawn on time. A camera cannot wait (`Retargeter`'s
pose_ahead is 0 when live): there the lag stays.
"""
from __future__ import annotations

from collections import deque

import numpy as np

#: Frames a file's drawn pose is taken ahead (`Retargeter(pose_ahead=...)`; 0: none, the
#: way before). Our filtered pose's r against the observer's source angles taken 0 -> 1
#: frame ahead (whole clips, yaw / pitch / roll): franck 0.950 / 0.911 / 0.991 -> 0.953 /
#: 0.919 / 0.994, cap12_edit 0.887 / 0.886 / 0.861 -> 0.894 / 0.890 / 0.866, cap13_edit2
#: 0.957 / 0.896 / 0.947 -> 0.970 / 0.903 / 0.961; 2 frames within 0.003 of 1 on those
#: (better on some, worse on others); the unfiltered pose is best at 0 on every one.
POSE_AHEAD_FRAMES = 1


class PoseAhead:
    """A queue of frames (any item, with its own (6,) pose) released `frames` behind the
    newest, each with the newest pose then known: the pose `frames` frames later (0:
    every frame at once with its own)."""

    def __init__(self, frames: int = POSE_AHEAD_FRAMES):
        if frames < 0:
            raise ValueError(f"pose look-ahead must be 0 or more frames, got {frames}")
        self.frames = int(frames)
        self._held: deque = deque()

    def __len__(self) -> int:
        return len(self._held)

    def push(self, item, pose: np.ndarray) -> list[tuple[object, np.ndarray]]:
        """Add a frame's item and pose; returns the (item, pose to draw it with) pairs
        now ready, oldest first (one once `frames` are held, none before)."""
        pose = np.asarray(pose, float)
        self._held.append((item, pose))
        if len(self._held) <= self.frames:
            return []
        return [(self._held.popleft()[0], pose)]           # the newest pose is this one

    def drain(self) -> list[tuple[object, np.ndarray]]:
        """Every held frame, each with the pose `frames` later or the last one known."""
        held = list(self._held)
        self._held.clear()
        return [(item, held[min(k + self.frames, len(held) - 1)][1]) for k, (item, _) in enumerate(held)]
