"""The lips' outer rows carried with the mouth's corners where a target is drawn.

The mouth muscles move the corners and the inner lip rows; the lips' middle and
outer rows (the red lips' outline) hardly follow: stretched, the model's corner
points moved 0.075 eye distances out and the outer rows' next vertex 0.010-0.027,
so the drawn lips grew thin spikes to the corners while their outline stayed. An
observer (MediaPipe on the rendered photo, still frames) read the mouth's width change
at 0.45-0.54 of the model's on the astronaut and 0.18-0.45 on franck's photo
(pucker, stretch). Here those rows' vertices move at least as the corners do, spread
along the mouth: across, the linear blend of the two corners' motion (the right one's
at the right corner, the left one's at the left); up and down, each corner's own,
falling off linearly to nothing at the mouth's middle, as `render.cavity` moves the
cavity. Per axis a vertex keeps its own motion where that goes further the same way
(a lower lip dropping as the mouth opens), and adds the corners' where the two
disagree. A falling corner carries the rows down by `CARRY_DOWN` of its drop only (a
rising one by all of its rise). The model's feature points (the corners and the lips' middle) are not
moved, only how the lips between them are drawn: with it, the observer read 0.58-0.72
of the model's width change on the astronaut, 0.35-0.59 on franck's photo.

    carry = LipCarry(model)
    carry.apply(deformed)              # (N, 3) in place, each frame after the deformation
"""
from __future__ import annotations

import numpy as np

from streamface.model.face import FaceModel
from streamface.render._lip_kernels import carry_corners
from streamface.points import POINT_INDEX

#: The rows carried: the lips' middle and outer rows (without their ends, the corners).
CARRIED_ROWS = ("lip_upper_mid", "lip_upper_outer", "lip_lower_mid", "lip_lower_outer")
#: Whether the rows follow the corners up and down too by default (see the module's docstring).
CARRY_VERTICAL = True
#: The share of a falling corner's drop the rows are carried down by (a rising corner's rise
#: they follow whole; 1: the way before). Carried down whole, the upper lip's ends follow a
#: corner the depressors and the opening pull down, and MediaPipe reads the corners lower than
#: the model's (docs/fidelity.md, session 16, "The drawn opening's corners").
CARRY_DOWN = 0.5


class CornerCarry:
    """Vertices of a model carried with its mouth corners, the way `LipCarry` and
    `render.mouth_skin` carry them: across, the linear blend of the two corners' motion
    (the right one's at the right corner, the left one's at the left); up and down,
    each corner's own, falling off linearly to nothing at the mouth's middle; each
    vertex's share of that scaled by its weight.

    Parameters
    ----------
    model : FaceModel
        The model drawn, at rest; needs the mouth corners.
    what : str
        What is carried, for the error when the corners coincide.
    """

    def __init__(self, model: FaceModel, what: str):
        fp = model.feature_points
        self._corners = (int(fp[POINT_INDEX["mouth_r_corner"]]), int(fp[POINT_INDEX["mouth_l_corner"]]))
        self._rest = np.asarray(model.vertices[:, :2], float).copy()
        r, l = self._rest[self._corners[0]], self._rest[self._corners[1]]
        if not abs(l[0] - r[0]) > 1e-6:
            raise ValueError(f"the model's mouth corners coincide: no {what} to carry")
        self.vertices = np.zeros(0, np.int64)
        self.weights = np.zeros(0)
        self.down = 1.0                    # the share of a falling corner's drop carried up and down

    def along(self, xy: np.ndarray) -> np.ndarray:
        """Where points (K, 2) lie across the mouth: 0 at the right corner, 1 at the left (clipped)."""
        r, l = self._rest[self._corners[0]], self._rest[self._corners[1]]
        return np.clip((xy[:, 0] - r[0]) / (l[0] - r[0]), 0.0, 1.0)

    def carry(self, vertices: np.ndarray, weights: np.ndarray | None = None) -> None:
        """Set the vertices carried (K,) and their weights (K,; None: all 1)."""
        self.vertices = np.asarray(vertices)
        self.weights = np.ones(len(self.vertices)) if weights is None else np.asarray(weights, float)
        self._rest_carried = self._rest[self.vertices]
        self._s = self.along(self._rest_carried)
        self._toward_r = np.clip(1.0 - 2.0 * self._s, 0.0, 1.0) * self.weights
        self._toward_l = np.clip(2.0 * self._s - 1.0, 0.0, 1.0) * self.weights
        self._vertices = np.ascontiguousarray(self.vertices, np.int64)      # the kernel's
        self._moved = np.empty((len(self.vertices), 2))

    def carried(self, deformed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The carried vertices' rest positions (K, 2) and the motion (K, 2) the corners of
        `deformed` (N, 3) give them, model units."""
        dr = deformed[self._corners[0], :2] - self._rest[self._corners[0]]
        dl = deformed[self._corners[1], :2] - self._rest[self._corners[1]]
        dr[1], dl[1] = (d if d >= 0.0 else self.down * d for d in (dr[1], dl[1]))
        across = ((1.0 - self._s) * dr[0] + self._s * dl[0]) * self.weights
        return self._rest_carried, np.column_stack((across, self._toward_r * dr[1] + self._toward_l * dl[1]))

    def apply(self, deformed: np.ndarray) -> np.ndarray:
        """Move the carried vertices of `deformed` (N, 3), model units, in place (across
        only unless the subclass's `vertical`); returns it. (`apply_reference` in one kernel.)"""
        if deformed.dtype != np.float64 or not len(self.vertices):
            return self.apply_reference(deformed)
        (r, l), rest = self._corners, self._rest
        carry_corners(deformed, self._vertices, self._rest_carried, self._s, self.weights, self._toward_r,
                      self._toward_l, r, l, rest[r], rest[l], bool(self.vertical), float(self.down), self._moved)
        return deformed

    def apply_reference(self, deformed: np.ndarray) -> np.ndarray:
        """`apply` in NumPy expressions: the kernel's oracle."""
        rest, carried = self.carried(deformed)
        moved = rest + with_carried(deformed[self.vertices, :2] - rest, carried)
        axes = slice(0, 2) if self.vertical else slice(0, 1)
        deformed[self.vertices, axes] = moved[:, axes]
        return deformed


class LipCarry(CornerCarry):
    """Carries a model's outer lip rows with its mouth corners (see the module's docstring).

    Parameters
    ----------
    model : FaceModel
        The model drawn, at rest; needs the rows `CARRIED_ROWS` and the mouth corners.
    vertical : bool
        Carry the rows up and down with the corners too (`CARRY_VERTICAL`); False:
        across only.
    down : float or None
        With vertical, the share of a falling corner's drop the rows follow (a rising
        corner's rise they follow whole); None: `CARRY_DOWN`.
    """

    def __init__(self, model: FaceModel, vertical: bool | None = None, down: float | None = None):
        super().__init__(model, "lips")
        self.vertical = CARRY_VERTICAL if vertical is None else bool(vertical)
        self.down = CARRY_DOWN if down is None else float(down)
        idx = np.unique(np.concatenate([np.asarray(model.rows[n])[1:-1] for n in CARRIED_ROWS]))
        self.carry(idx[~np.isin(idx, model.feature_points)])            # the feature points stay


def with_carried(own: np.ndarray, carried: np.ndarray) -> np.ndarray:
    """Displacements (K, 2) from a vertex's own (K, 2) and those it is carried by (K, 2),
    per axis: the one that goes further where both go the same way, else their sum."""
    further = np.where(np.abs(own) > np.abs(carried), own, carried)
    return np.where(own * carried >= 0.0, further, own + carried)
