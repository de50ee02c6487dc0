"""A photo target's eye opened wider than the photo's: the photo's eye stretched into it.

A photo shows its eyes as wide as they were taken. When the model's lids open wider
than that, the opening between them shows more of the eyeball, whose texture is the
photo where the eyeball lies: the photo's lid skin and lashes above its eye, so the
opening grew but did not look wider (the observer read a still astronaut's eyes
1.03-1.06 of open at the channel's -0.15 to -0.3, where the model's lids stood
1.17-1.33 of their gap apart). Here each eyeball is stretched up and down about the
middle of its photo opening by the lids' gap over the photo's (the middle columns of
the lid rows), so the photo's own iris and sclera fill the wider opening. A closing
eye leaves its eyeball as it is: the lids cover it, as real lids do.

    stretch = EyeStretch(target.model)                 # once per photo target
    for name, verts in stretch.parts(deformed_skin):   # each frame, before the skin's depth
        renderer.move_part(name, verts)
"""
from __future__ import annotations

import numpy as np

from streamface.model.face import FaceModel

#: The lid columns whose gap sets the stretch: the middle of each lid row (the rows
#: run corner to corner; their ends meet at the corners, where the gap is no measure).
MIDDLE = slice(2, -2)
#: The most an eyeball is stretched (a gap this many times the photo's; the model's
#: lids stand 2.1 times apart at the channel's -1).
MOST = 2.0


def _gap(vertices: np.ndarray, up: np.ndarray, lo: np.ndarray) -> float:
    """The mean height of the upper lid columns `up` over the lower ones `lo` (model units)."""
    return float(vertices[up, 1].sum() - vertices[lo, 1].sum()) / len(up)


class EyeStretch:
    """Each eyeball of a photo target stretched with its lids' widening; see the module.

    Parameters
    ----------
    model : FaceModel
        The target's personal model, with parts "eyeball_r", "eyeball_l" and rows
        "lid_upper_r", "lid_lower_r", "lid_upper_l", "lid_lower_l".
    """

    def __init__(self, model: FaceModel):
        self._eyes = []
        for side in ("r", "l"):
            up = np.asarray(model.rows[f"lid_upper_{side}"])[MIDDLE]
            lo = np.asarray(model.rows[f"lid_lower_{side}"])[MIDDLE]
            rest = model.parts[f"eyeball_{side}"].vertices.astype(float)
            gap = _gap(model.vertices, up, lo)
            middle = float(np.mean(model.vertices[up, 1] + model.vertices[lo, 1])) / 2
            self._eyes.append((f"eyeball_{side}", up, lo, rest, gap, middle, rest[:, 1] - middle))
        self.scales = np.ones(2)

    def scale(self, k: int, vertices: np.ndarray) -> float:
        """Eye k's stretch (0 right, 1 left) for the deformed skin `vertices` (N, 3):
        the lids' middle gap over the photo's, at least 1, at most MOST."""
        _, up, lo, _, gap, _, _ = self._eyes[k]
        now = _gap(vertices, up, lo)
        return float(min(max(now / max(gap, 1e-9), 1.0), MOST))

    def parts(self, vertices: np.ndarray, changed_only: bool = False) -> list[tuple[str, np.ndarray]]:
        """(part name, its vertices (K, 3) model units, at the model's depth) for each
        eyeball, stretched in y about the photo opening's middle by `scale`; the scales
        are kept in `scales` (2,). changed_only: only the eyeballs drawn stretched now
        or last time (the others are as they were)."""
        out = []
        for k, (name, _, _, rest, _, middle, above) in enumerate(self._eyes):
            was, s = self.scales[k], self.scale(k, vertices)
            self.scales[k] = s
            if changed_only and was == 1.0 and s == 1.0:
                continue
            v = rest.copy()
            v[:, 1] = middle + above * s
            out.append((name, v))
        return out
