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

    bands = teeth_bands(model, split)            # rest geometry, texture by its own positions
    part_vertices = bands.vertices(deformed)     # (K, 3) per frame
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


@dataclass(frozen=True)
class TeethBands:
    """The bands' rest geometry and how each vertex hangs from the skin.

    part : Part
        Rest vertices (K, 3), model units, triangles (T, 3), colours (K, 3).
    anchors : ndarray, shape (K,)
        The skin vertex (an inner-lip vertex) each band vertex hangs from.
    offsets : ndarray, shape (K, 2)
        Each band vertex's offset from its anchor at rest, model units.
    """
    part: Part
    anchors: np.ndarray
    offsets: np.ndarray

    def vertices(self, deformed: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """The bands' vertices (K, 3) on the skin's deformed vertices (N, 3), model units."""
        out = self.part.vertices.copy() if out is None else out
        out[:, :2] = deformed[self.anchors, :2] + self.offsets
        return out


def teeth_bands(model: FaceModel, split: np.ndarray, behind: float = BEHIND_THE_LIP) -> TeethBands:
    """The two bands of a model's opening (see the module's docstring).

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
    offsets = xy - model.vertices[anchors, :2]
    c = len(upper)
    idx = np.arange(c * 6).reshape(c, 6)
    tris = []
    for j in range(c - 1):
        for a, b in ((0, 1), (1, 2), (3, 4), (4, 5)):
            tris += [(idx[j, a], idx[j + 1, a], idx[j + 1, b]), (idx[j, a], idx[j + 1, b], idx[j, b])]
    z = _depth(model)
    verts = np.c_[xy.reshape(-1, 2), np.full(c * 6, z)]
    part = Part(verts, np.array(tris, np.int32), np.tile(np.float32(TEETH_COLOUR), (c * 6, 1)))
    return TeethBands(part, anchors.reshape(-1).astype(np.int64), offsets.reshape(-1, 2))


def _depth(model: FaceModel) -> float:
    """The bands' z: halfway between the lips' deepest vertex and the front of the
    cavity bowl behind them (or a little behind the lips without a bowl)."""
    lips = np.concatenate([model.rows[n] for n in ("lip_upper_inner", "lip_lower_inner")])
    skin = float(model.vertices[lips, 2].min())
    cavity = model.parts.get("mouth_cavity")
    bowl = float(cavity.vertices[:, 2].max()) if cavity is not None else skin - 0.1
    return 0.5 * (skin + min(bowl, skin - 0.02))
