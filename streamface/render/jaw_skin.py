"""The skin under the mouth carried down with the lower lip, as a jaw would, where a target is drawn.

The model opens the mouth with the lips: at full `orbicularis_oris_vertical` the
astronaut's lower lip drops 0.19 eye distances and the skin 0.3-0.5 under it 0.035,
so the drawn chin drops 0.15 per unit of the model's opening where the webcam
subjects' chins drop 0.63-0.75 (they open with the jaw); MediaPipe then reads the
lower lip short, and the corners' lift (measured against the mouth's middle) short.

Here each skin vertex below the mouth's corners is carried down by a share of the
lower lip's drop: nothing at the corners' height (the muscles already move the
corners as the sources' do: +0.40-0.48 per unit of opening against +0.41-0.50),
rising linearly to `SHARE` at the lower lip's outer point and below it (a jaw is
rigid: the chin and the skin under the lip move together), across the mouth's width
all of it, falling linearly to nothing `REACH` eye distances beside the corners.
`SHARE` is the sources' own: the chin's drop per unit of the lower lip's on the
reference landmarks (docs/fidelity.md). The corners are not carried: per unit of the
lower lip's drop the sources' drop 0.30-0.34 (cap12, cap13; 0.10-0.41 over the 14
reference clips) and the model's 0.30 (obama.jpg at cap13's widest opening). A vertex keeps its own motion where that
goes further down (the lower lip's rows), and the lips' rows and the model's
feature points are not moved. Off by default (`JAW`); see docs/fidelity.md
(session 12, "The jaw") for what it measured.

    jaw = JawSkin(model)
    jaw.apply(deformed)              # (N, 3) in place, each frame after the deformation
"""
from __future__ import annotations

import numpy as np

from streamface.model.face import FaceModel
from streamface.points import POINT_INDEX

#: Whether TargetRenderer carries the jaw by default.
JAW = False
#: The chin's drop per unit of the lower lip's: the median of the 14 reference clips' (MediaPipe's
#: 152 against 17 in the eyes' frame, 0.24-0.77; cap12 and cap13 0.50, franck 0.59).
SHARE = 0.5
#: How far beside the mouth's corners (eye distances, across) the jaw's carry reaches.
REACH = 0.5
#: Whether the face's outline (and with it the photo around it, `render.posed`: a collar
#: under the chin) is carried too; False: held, the carry fading to nothing within
#: `OUTLINE_MARGIN` (eye distances) of it.
CARRY_OUTLINE = True
OUTLINE_MARGIN = 0.15
#: Whether the photo around the face (the posed skirt, `render.posed`: the neck, a collar)
#: follows the jaw's drop of the outline; False: it follows the outline as the other layers
#: leave it, and the dropped chin is drawn over it, as a jaw drops in front of the neck.
#: Followed, obama.jpg's collar and tie came down with his chin and the observer read his
#: corners lower (cap13's stream, every 3rd frame, corner lift r against the target model:
#: unposed, where no skirt is drawn, 0.81 -> 0.82 with the jaw; posed 0.81 -> 0.75; at a
#: zero pose, the skirt drawn, 0.83 -> 0.68): see docs/fidelity.md (session 13).
SKIRT_FOLLOWS = False


class JawSkin:
    """Carries the skin under a model's mouth down with its lower lip (see the module's docstring).

    Parameters
    ----------
    model : FaceModel
        The model drawn, at rest; needs the mouth corners, the lower lip's outer point and the lips' rows.
    share : float
        The share of the lower lip's drop the chin takes (`SHARE`).
    reach : float
        How far beside the corners the carry reaches, eye distances (`REACH`).
    outline : bool
        Carry the face's outline too (`CARRY_OUTLINE`); False: hold it.
    skirt : bool or None
        Whether the photo around the face follows the jaw's drop of the outline
        (`SKIRT_FOLLOWS`; None: that); False: `held` takes the drop back out for it.
    """

    def __init__(self, model: FaceModel, share: float = SHARE, reach: float = REACH,
                 outline: bool = CARRY_OUTLINE, skirt: bool | None = None):
        self.skirt_follows = SKIRT_FOLLOWS if skirt is None else bool(skirt)
        fp = model.feature_points
        self._lip = int(fp[POINT_INDEX["lip_lower_outer"]])
        r, l = int(fp[POINT_INDEX["mouth_r_corner"]]), int(fp[POINT_INDEX["mouth_l_corner"]])
        rest = np.asarray(model.vertices[:, :2], float)
        self._lip_rest_y = float(rest[self._lip, 1])
        corner_y = 0.5 * (rest[r, 1] + rest[l, 1])
        if not corner_y - self._lip_rest_y > 1e-6:
            raise ValueError("the model's lower lip is not below its mouth's corners: no jaw to carry")
        lips = [np.asarray(v) for n, v in model.rows.items() if n.startswith("lip_") or (n == "outline" and not outline)]
        skin = np.setdiff1d(np.arange(len(rest)), np.concatenate([*lips, np.asarray(fp)]))
        x0, x1 = sorted((rest[r, 0], rest[l, 0]))
        beside = np.maximum(np.maximum(x0 - rest[skin, 0], rest[skin, 0] - x1), 0.0)
        down = np.clip((corner_y - rest[skin, 1]) / (corner_y - self._lip_rest_y), 0.0, 1.0)
        weight = float(share) * down * np.clip(1.0 - beside / float(reach), 0.0, 1.0)
        if not outline:
            edge = rest[np.asarray(model.rows["outline"])]
            to_outline = np.linalg.norm(rest[skin, None] - edge[None], axis=2).min(axis=1)
            weight *= np.clip(to_outline / OUTLINE_MARGIN, 0.0, 1.0)
        keep = weight > 0.0
        self.vertices, self.weights = skin[keep], weight[keep]
        self._rest_y = rest[self.vertices, 1]
        self._slot = np.full(len(rest), -1)              # vertex -> its place in `vertices`, -1: not carried
        self._slot[self.vertices] = np.arange(len(self.vertices))
        self._moved = np.zeros(len(self.vertices))       # the last apply's own drop per carried vertex

    def held(self, deformed: np.ndarray, index: np.ndarray) -> np.ndarray:
        """The vertices `index` (K,) of `deformed` (N, 3) with the last `apply`'s drop taken
        back out: (K, 3), a new array (what the photo around the face follows unless
        `skirt_follows`, when it is `deformed[index]` itself)."""
        out = np.array(deformed[index])
        if self.skirt_follows:
            return out
        slot = self._slot[index]
        carried = slot >= 0
        out[carried, 1] -= self._moved[slot[carried]]
        return out

    def apply(self, deformed: np.ndarray) -> np.ndarray:
        """Move the carried vertices of `deformed` (N, 3), model units (y up), in place; returns it."""
        drop = max(self._lip_rest_y - float(deformed[self._lip, 1]), 0.0)
        if drop <= 0.0:
            self._moved[:] = 0.0
            return deformed
        own = deformed[self.vertices, 1] - self._rest_y
        carried = np.minimum(own, -self.weights * drop)
        self._moved = carried - own
        deformed[self.vertices, 1] = self._rest_y + carried
        return deformed
