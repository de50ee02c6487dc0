"""A photo target's eye opened wider than the photo's: the photo's eye stretched into it.

A photo shows its eyes as wide as they were taken. When the model's lids open wider
than that, the opening between them shows more of the eyeball, whose texture is the
photo where the eyeball lies: the photo's lid skin and lashes above its eye, so the
opening grew but did not look wider (the observer read a still astronaut's eyes
1.03-1.06 of open at the channel's -0.15 to -0.3, where the model's lids stood
1.17-1.33 of their gap apart). Here each eyeball is stretched up and down about the
middle of its photo opening by the lids' gap over the photo's (the middle columns of
the lid rows), so the photo's own iris and sclera fill the wider opening. A closing
eye's lids cover its eyeball, as real lids do; and once they have (nearly) met, the
eyeball sinks back (SINK at shut, from SINK_FROM of the gap closed) behind them: at the
drawn depth an eyeball stood up to 0.007 eye distances in front of a shut lid's skin
near the corners (obama.jpg, astronaut.png), where the photo's eye corners showed
through as dark hooks at the ends of the lash line.

A closing eye's eyeball is squeezed alike (`squeeze`, down to LEAST): the photo's lower
lid margin lies inside the fitted lower lid row (0.8-1.5 px: obama.jpg, astronaut.png),
so it is drawn by the eyeball, and the rising lid first slid skin over the eyeball's
strip of photo skin: the visible opening (the middle column's half-way grey crossings,
lash line to lower margin) was 0.79-0.83 of open at the channel's 0.3 and 0.47-0.53 at
0.6, where the model's lids stood 0.67-0.69 / 0.34-0.37 apart. Squeezed, the photo's
margins inside the eyeball move with the lids: 0.70-0.77 / 0.35-0.46.

    stretch = EyeStretch(target.model)                 # once per photo target
    for name, verts in stretch.parts(deformed_skin):   # each frame, before the skin's depth
        renderer.move_part(name, verts)
"""
from __future__ import annotations

import numpy as np

from streamface.expressions import smoothstep
from streamface.model.face import FaceModel

#: The lid columns whose gap sets the stretch: the middle of each lid row (the rows
#: run corner to corner; their ends meet at the corners, where the gap is no measure).
MIDDLE = slice(2, -2)
#: The most an eyeball is stretched (a gap this many times the photo's; the model's
#: lids stand 2.1 times apart at the channel's -1).
MOST = 2.0
#: How far an eyeball sinks back at shut (model units, eye distances; `EyeStretch.sink`),
#: rising smoothly from none at SINK_FROM of its lids' middle gap closed: sunk at every
#: partial closure too, it moved what the observer read of GRID's still face (its mouth
#: width r 0.11 -> 0.04, brows 0.21 / 0.21 -> 0.18 / 0.12).
SINK = 0.02
SINK_FROM = 0.9
#: The least a closing eye's eyeball is squeezed to (`EyeStretch` squeeze), at this share
#: of the photo's gap; below it the lids bound what shows, and the eyeball grows back to
#: its own size at shut, where it is drawn fading to the shut image under the lids'
#: folds (`render.shut_layer`; squeezed there, pixel-wide cracks showed around it).
LEAST = 0.2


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

    def __init__(self, model: FaceModel, sink: bool = True, squeeze: bool = True):
        """sink: a closing eye's eyeball sinks back behind its lids (False: it stays, as before);
        squeeze: a closing eye's eyeball squeezed with its lids' gap, to LEAST (False:
        only stretched, never squeezed, as before)."""
        self._eyes = []
        for side in ("r", "l"):
            up = np.asarray(model.rows[f"lid_upper_{side}"])[MIDDLE]
            lo = np.asarray(model.rows[f"lid_lower_{side}"])[MIDDLE]
            rest = model.parts[f"eyeball_{side}"].vertices.astype(float)
            gap = _gap(model.vertices, up, lo)
            middle = float(np.mean(model.vertices[up, 1] + model.vertices[lo, 1])) / 2
            self._eyes.append((f"eyeball_{side}", up, lo, rest, gap, middle, rest[:, 1] - middle))
        self.scales = np.ones(2)
        self.sinks = np.zeros(2)
        self.sink = sink
        self.squeeze = squeeze

    def scale(self, k: int, vertices: np.ndarray) -> float:
        """Eye k's stretch (0 right, 1 left) for the deformed skin `vertices` (N, 3):
        the lids' middle gap over the photo's, at most MOST; at least 1 without
        `squeeze`, else down to LEAST, and from there back up to 1 as the gap shuts."""
        opening = self._opening(k, vertices)
        if not self.squeeze:
            return float(min(max(opening, 1.0), MOST))
        if opening >= LEAST:
            return float(min(opening, MOST))
        return float(LEAST + (1.0 - LEAST) * (1.0 - max(opening, 0.0) / LEAST))

    def depth_back(self, k: int, vertices: np.ndarray) -> float:
        """How far eye k's eyeball sinks back (model units) for the deformed skin
        `vertices` (N, 3): 0 until its lids' middle gap has closed SINK_FROM of the
        photo's, rising smoothly (smoothstep) to SINK shut; 0 with `sink` off."""
        if not self.sink:
            return 0.0
        closed = 1.0 - self._opening(k, vertices)
        return float(SINK * smoothstep((closed - SINK_FROM) / (1.0 - SINK_FROM)))

    def _opening(self, k: int, vertices: np.ndarray) -> float:
        """Eye k's lids' middle gap in the deformed skin `vertices` (N, 3) over the photo's."""
        _, up, lo, _, gap, _, _ = self._eyes[k]
        return _gap(vertices, up, lo) / max(gap, 1e-9)

    def parts(self, vertices: np.ndarray, changed_only: bool = False) -> list[tuple[str, np.ndarray]]:
        """(part name, its vertices (K, 3) model units, at the model's depth) for each
        eyeball, stretched in y about the photo opening's middle by `scale` and sunk back
        by `depth_back`; the scales and sinks are kept in `scales`, `sinks` (2,).
        changed_only: only the eyeballs drawn stretched or sunk now or last time (the
        others are as they were)."""
        out = []
        for k, (name, _, _, rest, _, middle, above) in enumerate(self._eyes):
            was = (self.scales[k], self.sinks[k])
            s, back = self.scale(k, vertices), self.depth_back(k, vertices)
            self.scales[k], self.sinks[k] = s, back
            if changed_only and was == (1.0, 0.0) and (s, back) == (1.0, 0.0):
                continue
            v = rest.copy()
            v[:, 1] = middle + above * s
            v[:, 2] -= back
            out.append((name, v))
        return out
