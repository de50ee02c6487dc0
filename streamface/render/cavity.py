"""The mouth cavity carried with the mouth's corners.

The cavity is a static bowl behind the lips' opening; on a photo target it shows the
photo's own opening (its teeth, and its dark corners, `streamface.target.inside_the_lips`).
Left where it is, a smile or a stretch moves the skin's corners away from the
photo's corners behind them: the opening's dark corners and the teeth stay put, and
an observer (MediaPipe on the rendered photo) saw the corners move 0.3-0.6 of the
model's corner motion. `FollowingCavity` moves the cavity's vertices with the
corners each frame: across, the linear map that takes the rest corners onto the
deformed ones; up and down, the corner's own rise, toward each corner in proportion
to the vertex's distance from the mouth's middle (the middle stays, where the teeth
show).

    cavity = FollowingCavity(model)           # a model with a "mouth_cavity" part
    renderer.move_part("mouth_cavity", cavity.vertices(deformed))
"""
from __future__ import annotations

import numpy as np

from streamface.model.face import FaceModel
from streamface.points import POINT_INDEX

#: How much deeper the carried bowl is drawn than it was built (model units), and how
#: much wider across and up: the muscles draw the skin around the mouth back (the
#: zygomatic up to 0.044) and the corners carry the bowl out under the cheeks, where
#: its rim poked through the skin as dark specks.
BOWL_BACK, BOWL_GROW = 0.05, 1.1
#: How far the bowl reaches past the deformed inner lips, up and down and past the
#: corners (model units): built under the chin, the bowl lay behind the lower lip's
#: and the chin's skin and reached below the astronaut's fitted face (which ended 0.08
#: below her lip, `model.chin`), where only the photo's skirt, drawn without depth,
#: lay in front of it: a turned head showed it as dark streaks and specks below the
#: mouth (franck frames 700, 3800, 4500 onto her). Held within this of the opening, it
#: lies behind the lips only (None: as built).
BOWL_MARGIN = 0.04


class FollowingCavity:
    """A model's mouth cavity moved with its mouth corners (see the module's docstring).

    Parameters
    ----------
    model : FaceModel
        The (personal) model drawn; needs a "mouth_cavity" part.
    margin : float or None
        How far the bowl reaches past the deformed inner lips (`BOWL_MARGIN`; None:
        the bowl as built, under the chin).
    """

    def __init__(self, model: FaceModel, margin: float | None = BOWL_MARGIN):
        rest = np.asarray(model.parts["mouth_cavity"].vertices, float)
        fp = model.feature_points
        self._corners = (int(fp[POINT_INDEX["mouth_r_corner"]]), int(fp[POINT_INDEX["mouth_l_corner"]]))
        r, l = (np.asarray(model.vertices[i, :2], float) for i in self._corners)
        span = l[0] - r[0]
        if not np.isfinite(span) or abs(span) < 1e-6:
            raise ValueError("the model's mouth corners coincide: no cavity to carry")
        centre = rest[:, :2].mean(axis=0)
        rest = np.c_[centre + BOWL_GROW * (rest[:, :2] - centre), rest[:, 2] - BOWL_BACK]
        self._rest = rest
        self._rest_corners = np.array([r, l])
        self._u = (rest[:, 0] - r[0]) / span                           # 0 at the right corner, 1 at the left
        side = np.clip(2.0 * self._u - 1.0, -1.0, 1.0)
        self._toward_r = np.clip(-side, 0.0, 1.0)                       # share of each corner's rise
        self._toward_l = np.clip(side, 0.0, 1.0)
        self._out = rest.copy()
        self.margin = margin
        self._rows = (np.asarray(model.rows["lip_upper_inner"]), np.asarray(model.rows["lip_lower_inner"]))
        # each bowl vertex's place along the inner lip rows (fractional column, by the
        # rows' rest x; the rows run corner to corner)
        cols = np.asarray(model.vertices[self._rows[0], 0], float)
        order = np.argsort(cols)
        self._col = np.interp(rest[:, 0], cols[order], order.astype(float))
        self._row_k = np.arange(len(self._rows[0]), dtype=float)

    def vertices(self, deformed: np.ndarray) -> np.ndarray:
        """The cavity's vertices (K, 3), model units, for the skin's deformed vertices (N, 3).

        Returns the object's own buffer, overwritten by the next call."""
        r, l = deformed[self._corners[0], :2], deformed[self._corners[1], :2]
        (r0, l0) = self._rest_corners
        self._out[:, 0] = r[0] + self._u * (l[0] - r[0])
        self._out[:, 1] = self._rest[:, 1] + self._toward_r * (r[1] - r0[1]) + self._toward_l * (l[1] - l0[1])
        if self.margin is not None:
            up = np.interp(self._col, self._row_k, deformed[self._rows[0], 1])
            lo = np.interp(self._col, self._row_k, deformed[self._rows[1], 1])
            top, bottom = np.maximum(up, lo) + self.margin, np.minimum(up, lo) - self.margin
            np.clip(self._out[:, 1], bottom, top, out=self._out[:, 1])
            np.clip(self._out[:, 0], min(r[0], l[0]) - self.margin, max(r[0], l[0]) + self.margin, out=self._out[:, 0])
        return self._out
