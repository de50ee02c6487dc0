"""The lips' rising and falling smoothed along each lip where a target is drawn.

The muscles open the mouth column by column: where the jaw drops the lower lip, its
inner row's second column from each corner stays by the corner while the third drops
with the rest (cap12's widest opening onto the astronaut: the gap between the inner
rows 0.005 eye distances at the second column, 0.186 at the third, 0.055 further in),
so the drawn opening ends in a tall dark wall beside each corner. The observer
(MediaPipe on the rendered photo) then places the corners down that wall: on
cap12's stored parameters drawn unposed onto the astronaut (every 2nd frame) it read
the corners dropping 1.41 times as far as drawn (the lips' middle 0.88), the corners'
lift error -0.12 eye distances per unit of the model's opening (half its variance).
Here each lip row's vertical displacement (inner,
middle and outer rows of both lips) is smoothed along the row, `PASSES` times with
the weights 1/4, 1/2, 1/4, its ends (the corners) and the model's feature points
held: the opening tapers into the corners as a real one does, the lips keep their
thickness, and across nothing moves. The same frames with it and `render.mouth_skin`,
the corners' lift r / gain against the model: 0.71 / 0.73 -> 0.80 / 0.79 (cap12 onto the
astronaut), 0.95 / 0.84 -> 0.96 / 0.86 (franck's every 8th frame onto her), 0.81 / 0.74
-> 0.77 / 0.71 (cap13 onto obama.jpg; with this alone 0.82 / 0.77).

    smooth = LipSmooth(model)
    smooth.apply(deformed)             # (N, 3) in place, each frame after the lips are carried
"""
from __future__ import annotations

import numpy as np

from streamface.model.face import FaceModel
from streamface.render._lip_kernels import smooth_rows

#: The rows smoothed: both lips' inner, middle and outer rows.
SMOOTHED_ROWS = ("lip_upper_inner", "lip_upper_mid", "lip_upper_outer",
                 "lip_lower_inner", "lip_lower_mid", "lip_lower_outer")
#: Smoothing passes per frame.
PASSES = 3


class LipSmooth:
    """Smooths a model's lip rows' vertical motion along each row (see the module's docstring).

    Parameters
    ----------
    model : FaceModel
        The model drawn, at rest; needs the rows `SMOOTHED_ROWS`.
    passes : int
        Smoothing passes per frame (`PASSES`).
    """

    def __init__(self, model: FaceModel, passes: int = PASSES):
        self.passes = int(passes)
        rows = [np.asarray(model.rows[n]) for n in SMOOTHED_ROWS]
        points = np.asarray(model.feature_points)
        self._groups = []                  # rows of one length as one (R, C) block
        for n in sorted({len(r) for r in rows}):
            idx = np.stack([r for r in rows if len(r) == n])
            free = ~np.isin(idx, points)
            free[:, [0, -1]] = False                                    # the rows' ends: the corners
            self._groups.append((np.ascontiguousarray(idx, np.int64), np.ascontiguousarray(model.vertices[idx, 1], float),
                                 np.ascontiguousarray(free[:, 1:-1])))
        self._scratch = [(np.empty(idx.shape), np.empty(idx.shape)) for idx, _, _ in self._groups]   # the kernel's

    def apply(self, deformed: np.ndarray) -> np.ndarray:
        """Smooth the lip rows of `deformed` (N, 3), model units, in place; returns it.
        (`apply_reference` in one kernel per block of rows.)"""
        if deformed.dtype != np.float64:
            return self.apply_reference(deformed)
        for (idx, rest, free), (d, tmp) in zip(self._groups, self._scratch):
            smooth_rows(deformed, idx, rest, free, self.passes, d, tmp)
        return deformed

    def apply_reference(self, deformed: np.ndarray) -> np.ndarray:
        """`apply` in NumPy expressions: the kernel's oracle."""
        for idx, rest, free in self._groups:
            d = deformed[idx, 1] - rest
            for _ in range(self.passes):
                d[:, 1:-1] = np.where(free, 0.25 * d[:, :-2] + 0.5 * d[:, 1:-1] + 0.25 * d[:, 2:], d[:, 1:-1])
            deformed[idx, 1] = rest + d
        return deformed
