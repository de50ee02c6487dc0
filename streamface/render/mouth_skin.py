"""The skin around the mouth carried with its corners where a target is drawn.

The muscles move the mouth's corners and lips; the skin beside them hardly follows
(0-0.05 of a smiling corner's motion 0.1-0.15 eye distances away), so on a photo
target the corner slides over still skin: the cheeks, the smile's folds and the
chin stay where the photo has them while the lips stretch between them. The
observer (MediaPipe on the rendered photo) reads a widening drawn that way at 0.63
of the model's on the astronaut (franck's stored parameters, every 8th frame drawn
unposed), and every lip landmark near the corners follows the texture it sits on at
0.54-0.70 across. A real mouth carries the skin around it along, and so MediaPipe
reads the width from that skin too: a pure image warp that widens the photo's mouth
(no mesh) is read at 0.22 of the warp when it reaches 0.06 eye distances beyond the
lips, 0.55 at 0.15, 0.74 at 0.6 (and less again when it reaches the eyes).

Here each skin vertex within `REACH` of the mouth (its distance to the segment
between the corners; above the mouth's line it counts `ABOVE` times, so the nose
stays) takes the corners' motion across with a weight falling off linearly to
nothing at `REACH`: the linear blend of the two corners' motion (the right one's at
the right corner, the left one's at the left), as `render.lip_carry` carries the
lips' rows. The face's outline is carried too (`CARRY_OUTLINE`), and the photo around
it follows the outline (`render.posed`): a fitted outline can pass close beside the
mouth (0.20 eye distances from the astronaut's corners, where her jaw lies further out
in the photo), and held there, as before (the carry fading to nothing within
`OUTLINE_MARGIN` of it), it held the skin beside her corners to about half their motion. A vertex keeps its own motion
where that goes further the same way, and adds the corners' where the two disagree.
Up and down the skin keeps its own motion by default (`CARRY_VERTICAL`). The lips'
rows (`render.lip_carry`'s and the inner ones) and the model's feature points are not
moved. The same frames with it (and `render.lip_smooth`), width gain:
astronaut 0.63 -> 0.72, cap12's onto her 0.60 -> 0.75, cap13's onto obama.jpg 0.68
-> 0.71.

    skin = MouthSkin(model)
    skin.apply(deformed)              # (N, 3) in place, each frame after the deformation
"""
from __future__ import annotations

import numpy as np

from streamface.model.face import FaceModel
from streamface.render.lip_carry import CornerCarry

#: How far from the mouth (eye distances, to the segment between its corners) the skin is carried.
REACH = 0.45
#: Above the mouth's line a distance counts this many times (the carry reaches 1/ABOVE as high).
ABOVE = 1.5
#: Whether the face's outline is carried too by default; False: the carry fades to nothing
#: within OUTLINE_MARGIN (eye distances) of it, and the outline stays, as before. Carried,
#: all six fidelity runs re-rendered: see docs/fidelity.md (session 11).
CARRY_OUTLINE = True
OUTLINE_MARGIN = 0.15
#: Whether the skin follows the corners up and down too by default (carried up and
#: down, cap12's stored parameters drawn unposed onto the astronaut read the corners'
#: lift at r 0.62 against the model's, across only 0.72, neither 0.71).
CARRY_VERTICAL = False


class MouthSkin(CornerCarry):
    """Carries the skin around a model's mouth with its corners (see the module's docstring).

    Parameters
    ----------
    model : FaceModel
        The model drawn, at rest; needs the mouth corners, the lips' rows and the outline.
    reach : float
        How far from the mouth the skin is carried, eye distances (`REACH`).
    vertical : bool
        Carry the skin up and down with the corners too (`CARRY_VERTICAL`); False:
        across only.
    outline : bool
        Carry the face's outline too (`CARRY_OUTLINE`); False: hold it, the carry fading
        to nothing within `OUTLINE_MARGIN` of it.
    """

    def __init__(self, model: FaceModel, reach: float = REACH, vertical: bool | None = None,
                 outline: bool | None = None):
        super().__init__(model, "mouth")
        self.vertical = CARRY_VERTICAL if vertical is None else bool(vertical)
        self.outline = CARRY_OUTLINE if outline is None else bool(outline)
        fixed = [np.asarray(v) for n, v in model.rows.items()
                 if n.startswith("lip_") or (n == "outline" and not self.outline)]
        skin = np.setdiff1d(np.arange(len(self._rest)), np.concatenate([*fixed, np.asarray(model.feature_points)]))
        p = self._rest[skin]
        r, l = self._rest[self._corners[0]], self._rest[self._corners[1]]
        off = p - (r + self.along(p)[:, None] * (l - r))                # from the nearest point of the mouth
        d = np.hypot(off[:, 0], np.where(off[:, 1] > 0.0, ABOVE, 1.0) * off[:, 1])
        weight = np.clip(1.0 - d / float(reach), 0.0, 1.0)
        if not self.outline:
            edge = self._rest[np.asarray(model.rows["outline"])]
            to_outline = np.linalg.norm(p[:, None] - edge[None], axis=2).min(axis=1)
            weight *= np.clip(to_outline / OUTLINE_MARGIN, 0.0, 1.0)
        keep = weight > 0.0
        self.carry(skin[keep], weight[keep])
