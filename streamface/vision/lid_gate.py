"""When an open eye's registered lid edges (`lid_register`) are asked for, and what a
frame where they do not stand reads: the window kernel's distance, or, for a few frames
after one where they stood, the kernel's distance offset by that frame's difference."""
from __future__ import annotations

import math

#: An open eye's frame where the registration did not stand reads the window kernel's
#: edges offset by the last standing frame's registered-minus-kernel distance, for up to
#: this many frames after it (0: the kernel's own edges, as before). On franck it moved
#: the false blink at frames 47-48 to the glance down at 59-67 and cost sbia1a
#: (docs/extraction.md), so 0.
OFFSET_HOLD = 0
#: The held offset shrinks by this factor on each frame it is held (1: it stays).
OFFSET_DECAY = 0.5
#: The registration runs on every this many frames of each eye (the others are read as
#: after an unsettled frame; 1: every frame).
REGISTER_EVERY = 1
#: Nor where the face's outer-corner distance is this many image pixels or more (inf: at
#: every size); over the eye window's 100 px per unit the window is sampled down from the
#: image, not magnified.
REGISTER_BELOW = math.inf


class LidGate:
    """Per eye, its frame count and the last standing registered-minus-kernel offset."""

    def __init__(self, below: float = REGISTER_BELOW, every: int = REGISTER_EVERY,
                 hold: int = OFFSET_HOLD) -> None:
        """below: face scale (image px per outer-corner distance) from which the registration
        does not run; every: it runs on every this many frames; hold: frames an offset is held."""
        self.below, self.every, self.hold = below, every, hold
        self._frames = {side: -1 for side in "rl"}          # each eye's frames so far, less one
        self._offset = {side: (0.0, hold) for side in "rl"}  # (window px, frames since it stood)

    def runs(self, side: str, scale: float) -> bool:
        """Whether eye `side`'s registration runs this frame (face `scale` image px per unit);
        counts the frame."""
        self._frames[side] += 1
        return scale < self.below and self._frames[side] % self.every == 0

    def shut(self, side: str) -> None:
        """Eye `side` reads shut this frame: its offset lapses."""
        self._offset[side] = (0.0, self.hold)

    def held(self, side: str, fine: float, kernel: float, agree: float) -> float:
        """The open eye's registered edge distance `fine` (window px) where it stands
        (within `agree` of the kernel's `kernel`), else the kernel's offset by the last
        standing frame's difference (times OFFSET_DECAY per frame held) if `fine` is NaN
        and that was under `hold` frames ago, else NaN (the kernel's reading stands)."""
        offset, since = self._offset[side]
        if math.isfinite(fine) and abs(fine - kernel) < agree:
            self._offset[side] = (fine - kernel, 0)
            return fine
        self._offset[side] = (offset * OFFSET_DECAY, since + 1)
        if math.isfinite(fine) or since >= self.hold:   # settled elsewhere, or too long ago
            return math.nan
        return kernel + offset * OFFSET_DECAY
