"""The brows as one sheet: the frontalis muscles lift the whole brow, not three strips.

With the thesis's zones each frontalis moves only the vertices of its narrow sector
(11-13 degrees about its line), and the brow's vertices between the sectors belong to
other muscles: raising the brows drew an "M" with three peaks, and the observer
(MediaPipe) saw about half the motion of the brow points (franck's neutral photo, all
three frontalis at 0.7: the brow points rose 0.061 eye distances, the rendered brows
0.034 / 0.026). Here the three frontalis of a side (inner, major, outer) share the
brow between them by a partition of unity along the brow (smooth steps between their
brow points, so equal contractions lift the brow evenly); across it, the brow band
moves whole, the forehead above follows and fades out toward the hairline, and the
skin below stretches down to the upper lid, which stays put. The corrugator, the
brow's lowerer here, pulls the same sheet down (and, at the inner brow, in).

`brow_sheet` gives the basis entries that replace those muscles' sector entries in
the "shared" zones (`Deformer`); "exclusive" (the thesis) and "overlap" (Waters) keep
the sectors.
"""
from __future__ import annotations

import numpy as np

from streamface import params as P
from streamface.model.face import FaceModel
from streamface.points import POINT_INDEX

#: The channels of the sheet, per side, from the midline outward.
SHEET = ("frontalis_inner", "frontalis_major", "frontalis_outer")
#: The brow's lowerer: the corrugator pulls the inner brow down and in, and, on the
#: sheet, the rest of the brow down (with the thesis's channels nothing lowered the
#: middle and outer brow: franck's re-projected brows followed the lower half of his
#: brow motion with slope 0.09-0.16, the upper half with 0.71-0.87).
LOWERER = "corrugator"
#: The lowerer's share of its full pull from the middle brow point outward (1 at the
#: inner one).
LOWERER_OUTER = 0.7
#: Half the brow's thickness (eye distances): the band that moves whole about its line.
BAND = 0.04
#: Above the band the forehead follows, fading to nothing this far above the brow line.
FOREHEAD = 0.40
#: Beyond the outer brow point the temple follows, fading out over this distance.
TEMPLE = 0.15


def _smoothstep(t: np.ndarray) -> np.ndarray:
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def _lateral_weights(ax: np.ndarray, xs: np.ndarray) -> np.ndarray:
    """(3, N) partition of unity along |x| between the brow points xs (inner, mid,
    outer): each muscle 1 at its point, 0 at its neighbours'; the inner one to the
    midline, the outer one beyond its point (fading over `TEMPLE`)."""
    s1 = _smoothstep((ax - xs[0]) / (xs[1] - xs[0]))
    s2 = _smoothstep((ax - xs[1]) / (xs[2] - xs[1]))
    temple = 1.0 - _smoothstep((ax - xs[2] - 0.3 * TEMPLE) / TEMPLE)
    return np.stack([1.0 - s1, s1 * (1.0 - s2), s2 * temple])


def _vertical_weights(v: np.ndarray, brow_y: np.ndarray, lid_y: np.ndarray) -> np.ndarray:
    """(N,) across the brow: 1 within `BAND` of the brow line, fading to 0 at
    `FOREHEAD` above it and at the upper lid's margin below it."""
    h = v[:, 1] - brow_y
    above = 1.0 - _smoothstep((h - BAND) / (FOREHEAD - BAND))
    below = _smoothstep((v[:, 1] - lid_y) / np.maximum(brow_y - BAND - lid_y, 1e-6))
    return np.where(h >= 0.0, above, below)


def _upper_lid(v: np.ndarray, model: FaceModel, side: int) -> np.ndarray:
    """(N,) height of the upper lid's margin below each vertex (the eye sphincter's
    inner half-ellipse; its centre line beside the eye)."""
    sp = model.sphincters
    c, (a, b_up, _) = sp.centre[side], sp.inner[side]
    dx = v[:, 0] - c[0]
    q = np.sqrt(np.clip(1.0 - (dx / a) ** 2, 0.0, None))
    return c[1] + sp.slope[side] * dx + b_up * q


def brow_sheet(model: FaceModel) -> list[tuple[int, np.ndarray, np.ndarray]]:
    """The sheet's basis entries of a generic model (model units).

    Parameters
    ----------
    model : FaceModel
        The generic model (its vertices, brow feature points, eye sphincters, and the
        frontalis muscles' direction and `scale`).

    Returns
    -------
    list of (channel, vertices (K,) int, displacement at parameter 1 (K, 3))
        One item per frontalis channel (inner, major, outer, both sides), each moving
        its vertices toward its fixed end (in x, y) by up to its `scale`; and per side
        the lowerer (`LOWERER`), down the whole brow.
    """
    v = np.asarray(model.vertices, float)
    fp = model.feature_points
    out = []
    for side_index, (side, sign) in enumerate((("r", -1.0), ("l", 1.0))):
        pts = np.array([v[fp[POINT_INDEX[f"brow_{side}_{k}"]], :2] for k in ("inner", "mid", "outer")])
        xs = np.abs(pts[:, 0])
        ax = v[:, 0] * sign                    # toward this side's outside; < 0 beyond the midline
        brow_y = np.interp(np.abs(v[:, 0]), xs, pts[:, 1])
        mine = ax >= -1e-9
        mid = np.abs(v[:, 0]) < 1e-9           # the midline moves with both sides, half each
        lateral = _lateral_weights(np.where(mine, ax, 0.0), xs) * np.where(mid, 0.5, 1.0)
        lateral[:, ~mine] = 0.0
        vertical = _vertical_weights(v, brow_y, _upper_lid(v, model, side_index))
        for k, name in enumerate(SHEET):
            ch = P.CHANNEL_INDEX[f"{name}_{side}"]
            out.append(_entries(ch, lateral[k] * vertical, _pull(model, ch)[None, :]))
        ch = P.CHANNEL_INDEX[f"{LOWERER}_{side}"]
        inner = lateral[0] / np.where(mid, 0.5, 1.0)           # 1 to the inner point, 0 from the mid one
        down = np.array([0.0, -model.linear.scale[ch]])
        pull = inner[:, None] * _pull(model, ch) + (1.0 - inner[:, None]) * down
        pull[:, 0] *= _smoothstep(np.abs(v[:, 0]) / xs[0])     # no pull across the midline: the skin there would fold
        share = (LOWERER_OUTER + (1.0 - LOWERER_OUTER) * inner) * lateral.sum(axis=0)
        out.append(_entries(ch, share * vertical, pull))
    return out


def _pull(model: FaceModel, ch: int) -> np.ndarray:
    """(2,) a linear muscle's full pull at its skin end: toward its fixed end, `scale` long."""
    pull = model.linear.fixed[ch, :2] - model.linear.skin[ch, :2]
    return pull / np.linalg.norm(pull) * model.linear.scale[ch]


def _entries(ch: int, w: np.ndarray, pull: np.ndarray) -> tuple[int, np.ndarray, np.ndarray]:
    """One channel's entries: the vertices with weight w (N,) > 1e-4, moved by w times
    pull ((1, 2) or (N, 2)) at parameter 1."""
    ids = np.flatnonzero(w > 1e-4)
    vec = np.zeros((len(ids), 3))
    vec[:, :2] = w[ids, None] * np.broadcast_to(pull, (len(w), 2))[ids]
    return ch, ids, vec


#: The channels `brow_sheet` drives (22,) bool.
SHEET_CHANNELS = np.array([n.rsplit("_", 1)[0] in SHEET + (LOWERER,) for n in P.CHANNELS])
