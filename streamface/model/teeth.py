"""A photo's open mouth as two bands hanging from the lips (its teeth and what lies between).

A photo that shows its teeth (lips parted) needs them in the target's opening. The
earlier way squeezed the photo's opening onto the static cavity bowl behind the lips
(`streamface.target.inside_the_lips`): at rest the teeth showed magnified, an opening
mouth showed them stretched into stripes, and the photo's dark corners stayed where
they were while the skin's corners moved (the observer read the corners moving 0.3-0.6
of the model's corner motion). Here the opening between the photo's inner lips is cut
along each column, at the photo's darkest row between them (the gap under the upper
teeth, `split`), into an upper band that hangs from the upper inner lip and a lower band
on the lower inner lip. Each band vertex keeps its rest offset from the lip vertex it
hangs from, so at rest the opening shows the photo exactly (the bands' texture is the
photo where they lie), and as the mouth opens the upper teeth go with the upper lip,
the lower teeth with the lower lip, and the dark cavity bowl behind shows between them;
the bands narrow to the skin's corners wherever those go.

Behind them a third band stands for the lower teeth, which a smiling photo hides
behind its lower lip: at rest it lies behind that lip (from the lower inner lip down,
`LOWER_TEETH` of the upper teeth's height), drawn with the photo's upper teeth
upside down (its top edge is their biting edge); its top follows the lower lip only
`LOWER_TEETH_FOLLOW` of the way in the mouth's middle, as a jaw's teeth lag the lip that
opens over them, and all the way at the corners (`LOWER_TEETH_TAPER`), its bottom all the
way. So an opening shows the lower teeth's edges rising above the lower lip in the middle
and the dark inside between them and the upper teeth, not a black band from the upper
teeth down to the lip (`teeth_bands(..., lower_teeth=0)` leaves it out).

    bands = teeth_bands(model, split)            # rest geometry
    part_vertices = bands.vertices(deformed)     # (K, 3) per frame
    photo_xy = bands.texture_xy                  # (K, 2) where each vertex shows the photo
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from streamface.model.face import FaceModel, Part

#: How far each band reaches behind its lip (model units, away from the opening): the
#: lips' skin covers it, so no crack opens between a band and its lip as they deform.
BEHIND_THE_LIP = 0.04
#: The bands' colour where they are drawn untextured (shaded mode).
TEETH_COLOUR = (0.85, 0.82, 0.76)
#: The lower teeth's band: its height, a share of the photo's upper teeth at each column
#: (less what the photo shows of its lower teeth there); how much of the lower lip's
#: motion its top edge follows; how far behind the other bands it lies (model units).
LOWER_TEETH, LOWER_TEETH_FOLLOW, LOWER_TEETH_BACK = 0.5, 0.75, 0.01
#: How the lower teeth's lag behind the lower lip tapers toward the mouth's corners: 0 the
#: same lag across the mouth (before session 13: at a wide opening a white rim ran along the
#: bowl's lower edge out to the corners, and the observer read the astronaut's corners lower
#: and closer together); 1 the whole lag in the middle falling linearly to none at the corners
#: (the lower lip covers the lower teeth there, so they show only in the middle as a mouth
#: opens). cap12 -> astronaut (c) corner lift r 0.52 -> 0.60, cap13 -> obama.jpg 0.63 -> 0.64:
#: docs/fidelity.md, session 13.
LOWER_TEETH_TAPER = 1.0
#: How far (model units) the upper inner lip may rise before the upper band's biting
#: edge (its cut row) follows it up: the upper teeth are the skull's, so an opening
#: (whose upper lip rises 0.018 eye distances at 0.55, 0.033 at 1) leaves their edge
#: where it is while the band's lip edge goes with the lip (the teeth show taller); held
#: fully in the mouth's middle, tapering to none at the corners (as `LOWER_TEETH_TAPER`),
#: where the band follows the lips as before. Down, the edge follows its lip all the way.
#: 0 (the default): the whole band goes up with its lip, as before. At 0.03 cap13 ->
#: obama.jpg's pitch r 0.680 -> 0.715 and corner lifts gain, but every width loses
#: 0.007-0.034 (docs/pose.md, session 15).
UPPER_TEETH_HOLD = 0.0


@dataclass(frozen=True)
class TeethBands:
    """The bands' rest geometry and how each vertex hangs from the skin.

    part : Part
        Rest vertices (K, 3), model units, triangles (T, 3), colours (K, 3).
    anchors : ndarray, shape (K,)
        The skin vertex (an inner-lip vertex) each band vertex hangs from.
    follow : ndarray, shape (K,)
        The share of its anchor's motion each vertex follows (1: all of it).
    texture_xy : ndarray, shape (K, 2)
        Where each vertex shows the photo, model units (its rest place, but on the
        lower teeth's band).
    rest_anchors : ndarray, shape (K, 2)
        The anchors' rest positions, model units.
    hold : ndarray, shape (K,)
        How far up (model units) its anchor may move before each vertex follows it up
        (`UPPER_TEETH_HOLD` on the upper band, 0 elsewhere).
    """
    part: Part
    anchors: np.ndarray
    follow: np.ndarray
    texture_xy: np.ndarray
    rest_anchors: np.ndarray
    hold: np.ndarray

    def vertices(self, deformed: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """The bands' vertices (K, 3) on the skin's deformed vertices (N, 3), model units
        (`part.vertices` with the skin at rest)."""
        out = self.part.vertices.copy() if out is None else out
        moved = deformed[self.anchors, :2] - self.rest_anchors
        moved[:, 1] -= np.clip(moved[:, 1], 0.0, self.hold)     # (a rise within hold: not followed)
        out[:, :2] = self.part.vertices[:, :2] + self.follow[:, None] * moved
        return out


def teeth_bands(model: FaceModel, split: np.ndarray, behind: float = BEHIND_THE_LIP,
                lower_teeth: float = LOWER_TEETH, taper: float | None = None,
                upper_hold: float | None = None) -> TeethBands:
    """The bands of a model's opening (see the module's docstring).

    Parameters
    ----------
    model : FaceModel
        The personal model; its rows "lip_upper_inner" and "lip_lower_inner" (the
        same number of vertices, column by column) bound the opening.
    split : ndarray, shape (C,)
        Per column, where the upper band ends: the share of the way from the upper
        inner lip down to the lower (0 the upper lip, 1 the lower).
    behind : float
        How far each band reaches behind its lip, model units.
    lower_teeth : float
        The lower teeth's band's height, a share of the upper teeth's (0: no band).
    taper : float or None
        How its top's lag behind the lower lip tapers toward the corners (`LOWER_TEETH_TAPER`;
        None: that; 0: the same lag across, as before).
    upper_hold : float or None
        How far the upper inner lip rises before the upper band follows it up
        (`UPPER_TEETH_HOLD`; None: that; 0: it follows all the way, as before).

    Returns
    -------
    TeethBands
    """
    upper = np.asarray(model.rows["lip_upper_inner"])
    lower = np.asarray(model.rows["lip_lower_inner"])
    if len(upper) != len(lower) or len(split) != len(upper):
        raise ValueError("the inner lip rows and the split need one entry per column")
    u0, l0 = model.vertices[upper, :2], model.vertices[lower, :2]
    cut = u0 + np.clip(np.asarray(split, float), 0.0, 1.0)[:, None] * (l0 - u0)
    up = np.array([0.0, behind])
    # per column, six vertices: upper band (behind the lip, on it, the cut), lower band (the cut, on it, behind)
    xy = np.stack([u0 + up, u0, cut, cut, l0, l0 - up], axis=1)                 # (C, 6, 2)
    anchors = np.stack([upper, upper, upper, lower, lower, lower], axis=1)      # (C, 6)
    c = len(upper)
    idx = np.arange(c * 6).reshape(c, 6)
    strips = [(0, 1), (1, 2), (3, 4), (4, 5)]
    # the lower teeth: two more vertices per column, the top (on the lower inner lip,
    # showing the upper teeth's edge) and the bottom (behind the lower lip, showing them
    # `height` up from their edge)
    teeth, shown = u0[:, 1] - cut[:, 1], cut[:, 1] - l0[:, 1]          # the photo's upper, lower band
    height = np.maximum(lower_teeth * teeth - shown, 0.0)
    low_xy = np.stack([l0, l0 - height[:, None] * [0.0, 1.0]], axis=1)          # (C, 2, 2)
    low_tex = np.stack([cut, cut + height[:, None] * [0.0, 1.0]], axis=1)
    low_idx = c * 6 + np.arange(c * 2).reshape(c, 2)
    tris = []
    for j in range(c - 1):
        for a, b in strips:
            tris += [(idx[j, a], idx[j + 1, a], idx[j + 1, b]), (idx[j, a], idx[j + 1, b], idx[j, b])]
        if lower_teeth > 0:
            a, b = low_idx[j], low_idx[j + 1]
            tris += [(a[0], b[0], b[1]), (a[0], b[1], a[1])]
    z = bands_depth(model)
    flat = np.r_[xy.reshape(-1, 2), low_xy.reshape(-1, 2)]
    verts = np.c_[flat, np.r_[np.full(c * 6, z), np.full(c * 2, z - LOWER_TEETH_BACK)]]
    part = Part(verts, np.array(tris, np.int32), np.tile(np.float32(TEETH_COLOUR), (len(verts), 1)))
    all_anchors = np.r_[anchors.reshape(-1), np.repeat(lower, 2)].astype(np.int64)
    xs = l0[:, 0]
    across = np.abs(2.0 * (xs - xs.min()) / max(float(np.ptp(xs)), 1e-12) - 1.0)     # 0 the middle, 1 a corner
    taper = LOWER_TEETH_TAPER if taper is None else float(taper)
    top = 1.0 - (1.0 - LOWER_TEETH_FOLLOW) * (1.0 - taper * across)
    follow = np.r_[np.ones(c * 6), np.column_stack((top, np.ones(c))).reshape(-1)]
    held = UPPER_TEETH_HOLD if upper_hold is None else float(upper_hold)
    hold = np.zeros((c, 6))
    hold[:, 2] = held * (1.0 - across)        # the biting edge, held in the middle, none at the corners
    hold = np.r_[hold.reshape(-1), np.zeros(c * 2)]
    return TeethBands(part, all_anchors, follow, np.r_[flat[:c * 6], low_tex.reshape(-1, 2)],
                      model.vertices[all_anchors, :2].copy(), hold)


def bands_depth(model: FaceModel) -> float:
    """The bands' z: halfway between the lips' deepest vertex and the front of the
    cavity bowl behind them (or a little behind the lips without a bowl)."""
    lips = np.concatenate([model.rows[n] for n in ("lip_upper_inner", "lip_lower_inner")])
    skin = float(model.vertices[lips, 2].min())
    cavity = model.parts.get("mouth_cavity")
    bowl = float(cavity.vertices[:, 2].max()) if cavity is not None else skin - 0.1
    return 0.5 * (skin + min(bowl, skin - 0.02))
