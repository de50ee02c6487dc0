"""The depth a posed photo target is drawn with: a real head's, not the model's deepened.

    depth = HeadDepth(target.model)            # once per target
    depth.skin(deformed, out)                  # (N, 3): z moved onto the real head's
    depth.part("mouth_cavity", verts)          # a part's vertices, moved the same

The generic model's depth is a smooth analytic surface (`tools/build_face_model.py`)
about a third as deep as a head, but for its nose; drawn turned and nodded with its
relief tripled (`render.posed.RENDER_RELIEF`), its lips stood at the depth of the
outer eye corners, its nose 2.4 times a head's, its brows and chin behind their
places. An observer that knows real heads (MediaPipe, `../shared/tools/fidelity.py`)
takes each frame's turn back out at a real head's depths: the drawn lips, chin and
brows moved against what it expected and it read a nod as expression (per 10 degrees
of a still astronaut's nod: corner lift -0.025, mouth opening -0.028 eye distances).

Here every skin vertex is drawn at the depth a head has where its generic counterpart
lies (`real_depth`: a profile from approximate adult proportions, each constant named
below; no face mesh or tracker output), the expression's own motion in depth added;
the mouth's bowl and teeth move by the offset of the skin nearest them, an eyeball
whole by the skin's at its centre, so what lay behind the skin still does. The head
is then turned and nodded with `DRAWN_RELIEF` and `DRAWN_PITCH_RELIEF` about the
drawn depth's slant, through `render.posed.head_matrix`. Across the face the profile
is read at the photo's own face (`ACROSS`): a wide face falls away over its own width.
"""
from __future__ import annotations

import numpy as np

from streamface.model.face import FaceModel
from streamface.points import POINT_INDEX
from streamface.render.lid_depth import upper_lid_ahead

#: The drawn depth's scale when the head turns, and when it nods. MediaPipe's depth is
#: flatter than its image scale. With the first version's depth map (built from
#: MediaPipe's landmarks of the shared clips; not shipped), drawn at 1 a still
#: astronaut's turn and nod read 0.65 and 0.61 of what was drawn (obama.jpg 0.51 and
#: 0.48; `benchmarks/pose_sweep.py`), and at 2 the three franck runs' and cap12's yaw
#: slopes came out 1.23-1.41 (1.16-1.25 at main's relief 3), their pitch slopes
#: 1.04-1.31 (1.12-1.30): the turn is drawn shallower than the nod. With the depth read
#: across the generic face (`ACROSS` "generic", relief `GENERIC_RELIEF`) a pure turn of
#: a neutral photo read 0.83 (obama.jpg, the widest face: its outline 0.91 eye distances
#: out against the generic 0.81) to 1.60 (lwbsza_neutral.png) degrees per degree over
#: seven photos (`benchmarks/pose_sweep.py`, the observer); read across the photo's own
#: face ("photo") 0.89-1.20 at this relief ("photo-mouth" 0.98-1.21; at 1.8 it read 1.12-1.27
#: over five of them; docs/pose.md, session 11). With the sides below the eyes falling
#: from the face's own outline (`side_from`, session 13) the lower face is deeper and a
#: turn and a nod read longer at the same relief (pure turn / nod at 1.55 / 2.0, per degree:
#: obama.jpg 0.89 -> 1.00 / 0.88 -> 0.97, the astronaut 0.93 -> 1.18 / 1.16 -> 1.38,
#: sbia1a_neutral.png 1.08 -> 1.25 / 0.89 -> 1.12), so it is drawn with the shallower pair;
#: MIDLINE_RELIEF is the pair the way before (`HeadDepth`'s jaw_outline=False).
DRAWN_RELIEF = 1.25
GENERIC_RELIEF = 1.8
DRAWN_PITCH_RELIEF = 1.65
MIDLINE_RELIEF = (1.55, 2.0)
#: The share of the real head's depth (about the map's 0, at the eyes) the brows are
#: drawn with: over `BROW_BAND` (y from, full, full, to; eye distances above the eye
#: line) beside the midline (|x| from BROW_SIDE[0], fully from BROW_SIDE[1]; the
#: glabella and the forehead above are the observer's rigid points and keep the full
#: depth). With the first version's map, at the full depth a nod read as lowered
#: brows: per 10 degrees of a still photo's nod -0.009 / -0.007 (r / l) on franck_neutral.png, -0.008 / -0.008 on obama.jpg,
#: and over franck's whole clip onto his own photo -0.015 / -0.017; with the whole
#: forehead at half the depth +0.008 / +0.008 and +0.014 / +0.010 on sbia1a_neutral.png
#: (the astronaut +0.005 / +0.012 at the full depth, +0.015 / +0.018 at half); this
#: band at 0.7: franck_neutral.png +0.001 / +0.003, obama.jpg +0.002 / +0.002,
#: sbia1a_neutral.png +0.010 / +0.006, the astronaut +0.018 / +0.021.
BROW_DEPTH = 0.7
BROW_BAND = (0.05, 0.15, 0.40, 0.50)
BROW_SIDE = (0.10, 0.20)
#: How far (model units) a part vertex looks for the skin whose offset it takes.
PART_REACH = 0.05


#: A head's depth from approximate adult proportions (eye distances: the outer eye
#: corners' distance, about 9 cm; z toward the camera, 0 at the outer eye corners;
#: y up from their line). No face mesh or tracker output is used. The face's midline
#: without the nose, (height, depth) knots, linear between: the forehead's top receding
#: (0.10), its front at the brows' height (0.20), between the eyes under the bridge
#: (0.12: the inner eye corners come out about 0.1, 1 cm ahead of the outer), the upper
#: jaw under the nose (0.22), the upper lip (0.33, about 3 cm ahead of the outer eye
#: corners), the mouth's line (0.28), the lower lip (0.30), the fold under it (0.20), the
#: chin (0.24) and under it (0.0).
MIDLINE = ((0.70, 0.10), (0.30, 0.20), (0.0, 0.12), (-0.45, 0.22), (-0.74, 0.33), (-0.84, 0.28),
           (-0.95, 0.30), (-1.08, 0.20), (-1.25, 0.24), (-1.45, 0.0))
#: How fast the face falls away to the sides at each height: depth lost = CURVE x^2, knots
#: (height, CURVE): the forehead (0.4, 0.3 at the brows: the mid brows about 0.14 ahead
#: of the outer eye corners), the eye line (0.48: its outer corners at 0), the cheekbones
#: (0.6), the mouth (1.4: the teeth's arch; the corners, 0.3 out, about 0.13 behind the
#: lips) and the chin and jaw (1.5).
CURVE = ((0.70, 0.4), (0.30, 0.3), (0.0, 0.48), (-0.45, 0.6), (-0.80, 1.4), (-1.25, 1.5), (-1.45, 1.5))
#: The nose on the midline, (height, height above the face) knots: from the bridge (0 at
#: 0.15 above the eye line, 0.15 at it: the bridge 0.27 ahead of the outer eye corners)
#: down the ridge to the tip (0.28 at 0.45 below the eye line: the tip 0.5 ahead, about
#: 4.5 cm) and back to the lip (0 at 0.58 below); NOSE_WIDTH: its across-profile's
#: Gaussian width (the alae about 0.17 to each side).
NOSE = ((0.15, 0.0), (0.0, 0.15), (-0.30, 0.26), (-0.45, 0.28), (-0.58, 0.0))
NOSE_WIDTH = 0.08
#: Beyond the outer eye corners (|x| > SIDE_FROM) the temples and the cheeks' sides turn
#: back toward the ears: SIDE_FALL (|x| - SIDE_FROM)^2 more (the face's outline, 0.8 out,
#: about 0.5 behind the outer eye corners); the deepest they fall is SIDE_FLOOR.
SIDE_FROM, SIDE_FALL, SIDE_FLOOR = 0.5, 4.0, -0.7
#: Below the eye line the side fall is measured from the face's own outline at each
#: height (`side_from`): it begins SIDE_BAND inside the outline where the outline runs
#: nearer the midline than SIDE_FROM + SIDE_BAND (the jaw narrowing to the chin), fully
#: from JAW_RAMP[1] below the eye line, not above JAW_RAMP[0]. Measured from the midline
#: alone, the jaw's outline below the mouth corners (obama.jpg: 0.64 eye distances out
#: at 0.88 below the eye line) stood 0.5 eye distances ahead of the cheek's just above it
#: (-0.27 against -0.83): turned, the far jaw stuck out past the cheek (cap12-astronaut
#: frame 744's step) and the observer read the turn as a nod.
SIDE_BAND = 0.3
JAW_RAMP = (0.0, -0.3)
#: The jaw's side fall smoothed over the mesh (`smooth_band`): JAW_SMOOTH umbrella
#: steps of weight up to JAW_SMOOTH_WEIGHT on the skin within JAW_SMOOTH_REACH (eye
#: distances, across) inside where the fall begins, below the eye line (`JAW_RAMP`).
#: Unsmoothed, the fall's last 0.3 before the outline dropped up to 0.36 more (slope
#: 2.4 at the outline, on top of `CURVE`'s) and the outline's depth changed fastest
#: where it turns from the cheek to the jaw (the astronaut's -0.83 to -0.62 over 0.09 of
#: outline): nodded down 14 degrees and turned 18 (cap12-astronaut frame 580) the
#: near jaw's band folded nearly edge-on (its triangles squeezed to 0.05-0.2 across,
#: stretched 4-6 along) against the photo around it, a diagonal crease. Smoothed, the
#: outline lies shallower and a turn reads shorter (cap12, cap13, franck-astronaut yaw
#: slopes 1.17 / 1.06 / 1.06 -> 0.97 / 0.96 / 0.87) and cap12's roll 0.852 -> 0.847, the
#: astronaut's left brow -0.04: off by default (docs/pose.md).
JAW_SMOOTH, JAW_SMOOTH_WEIGHT, JAW_SMOOTH_REACH = 10, 0.5, 0.15


#: Where `HeadDepth` reads a vertex's place across the face: "photo", the fitted
#: model's own x (the photo's face as wide as it is: a wide face falls away over its
#: own width) but in the mouth's area (`mouth_share`), where it stays the generic
#: vertex's; its height always the generic vertex's (the features' heights, as the
#: profile's knots name them); turned with `DRAWN_RELIEF`. "photo-mouth": the fitted x
#: in the mouth's area too (a smiling photo's wide mouth falls back at its corners);
#: "generic": both from the generic vertex, turned with `GENERIC_RELIEF`, the way before
#: (every face as wide as the generic one: of seven photos' pure turns the observer read
#: 0.83 to 1.60 degrees per degree, obama.jpg's, the widest face, shortest).
ACROSS = ("photo", "photo-mouth", "generic")
#: The mouth's area (`mouth_share`): below MOUTH_BAND[0] (eye distances under the eye
#: line) fully from MOUTH_BAND[1], within MOUTH_SIDE[0] of the midline, none beyond
#: MOUTH_SIDE[1]; linear between. Read across the photo there, obama.jpg's wide smile
#: drew the corners deeper and the observer's corner lift of cap13 on it fell (r 0.62 ->
#: 0.52) while its nod read longer.
MOUTH_BAND = (-0.45, -0.65)
MOUTH_SIDE = (0.45, 0.55)
#: The mouth's corners drawn further behind the lips (`corner_fall`): over `CORNER_BAND`
#: (heights from, full, full, to; eye distances, y up) CORNER_FALL x^2 more depth lost,
#: x capped at CORNER_SIDE (beyond the corners the cheek keeps the corners' extra).
#: The profile alone puts the corners 0.124 eye distances behind the lips (0.20 as a
#: nod draws them, `DRAWN_PITCH_RELIEF`); MediaPipe takes a nod back out at 0.19-0.26
#: (the shared clips' real faces and our renders alike), so a still photo nodded
#: read as its corners dropping (corner lift per 10 degrees of nod: the astronaut
#: -0.012). 0: the way before.
CORNER_FALL = 0.0
#: The photo's head drawn tipped back by this many degrees (`HeadDepth`'s tip): the face's
#: depth gains -tan(tip) y (y up from the eye line; the chin nearer, the forehead further), a
#: head seen from below. 0: drawn facing the camera level, the way before (docs/pose.md,
#: "A turn read as a nod on photo targets").
TIP = 0.0
CORNER_BAND = (-0.60, -0.72, -0.96, -1.08)
CORNER_SIDE = 0.35


def mouth_share(xy: np.ndarray) -> np.ndarray:
    """(K,) in [0, 1]: how much each point (K, 2) of the eye frame lies in the mouth's
    area (`MOUTH_BAND`, `MOUTH_SIDE`)."""
    below = np.clip((MOUTH_BAND[0] - xy[:, 1]) / (MOUTH_BAND[0] - MOUTH_BAND[1]), 0.0, 1.0)
    inside = np.clip((MOUTH_SIDE[1] - np.abs(xy[:, 0])) / (MOUTH_SIDE[1] - MOUTH_SIDE[0]), 0.0, 1.0)
    return below * inside


def corner_fall(xy: np.ndarray, fall: float = CORNER_FALL) -> np.ndarray:
    """(K,) >= 0: the depth (eye distances) the mouth's corners' band loses at points (K, 2)
    of the eye frame: fall x min(|x|, `CORNER_SIDE`)^2 within `CORNER_BAND`, ramped at its edges."""
    y0, y1, y2, y3 = CORNER_BAND
    y = xy[:, 1]
    band = np.clip((y - y3) / (y2 - y3), 0.0, 1.0) * np.clip((y0 - y) / (y0 - y1), 0.0, 1.0)
    return fall * band * np.minimum(np.abs(xy[:, 0]), CORNER_SIDE) ** 2


def _knots(y: np.ndarray, knots) -> np.ndarray:
    ky, kz = np.array(knots, float)[::-1].T                 # increasing heights
    return np.interp(y, ky, kz)


def real_depth(xy: np.ndarray, side_from: np.ndarray | float = SIDE_FROM) -> np.ndarray:
    """A head's depth (K,) at points (K, 2) of the eye frame (eye distances, y up; 0
    at the outer eye corners, toward the camera): the face's midline (`MIDLINE`)
    falling away to the sides (`CURVE`, `SIDE_FALL` beyond |x| = side_from, a scalar or
    (K,)), the nose on it (`NOSE`), at least `SIDE_FLOOR`."""
    x, y = xy[:, 0], xy[:, 1]
    z = _knots(y, MIDLINE) - _knots(y, CURVE) * x ** 2
    z = z + _knots(y, NOSE) * np.exp(-0.5 * (x / NOSE_WIDTH) ** 2)
    z = z - SIDE_FALL * np.maximum(np.abs(x) - side_from, 0.0) ** 2
    return np.maximum(z, SIDE_FLOOR)


def side_from(xy: np.ndarray, outline_xy: np.ndarray) -> np.ndarray:
    """(K,): where the side fall begins (|x|, eye distances) for points (K, 2) of the eye
    frame, given the face's outline (L, 2) in the same frame: `SIDE_FROM`, but below the
    eye line at most SIDE_BAND inside the outline's half-width at the point's height on
    its own side (ramped in over `JAW_RAMP`)."""
    x, y = xy[:, 0], xy[:, 1]
    out = np.full(len(xy), SIDE_FROM)
    for side, mine in ((outline_xy[:, 0] < 0, x < 0), (outline_xy[:, 0] >= 0, x >= 0)):
        oy, ox = outline_xy[side, 1], np.abs(outline_xy[side, 0])
        order = np.argsort(oy)
        half = np.interp(y, oy[order], ox[order])       # the outline's half-width at each height
        out = np.where(mine, np.clip(half - SIDE_BAND, 0.0, SIDE_FROM), out)
    ramp = np.clip((JAW_RAMP[0] - y) / (JAW_RAMP[0] - JAW_RAMP[1]), 0.0, 1.0)
    return SIDE_FROM + ramp * (out - SIDE_FROM)


def smooth_band(depth: np.ndarray, triangles: np.ndarray, weight: np.ndarray, steps: int) -> np.ndarray:
    """(N,): the depth (N,) of a mesh (triangles (T, 3)) after `steps` umbrella steps,
    each vertex moved `weight` (N,) in [0, 1] of the way to its neighbours' mean."""
    n = len(depth)
    i = np.concatenate([triangles[:, 0], triangles[:, 1], triangles[:, 2]] * 2)
    j = np.concatenate([triangles[:, 1], triangles[:, 2], triangles[:, 0],
                        triangles[:, 2], triangles[:, 0], triangles[:, 1]])
    key = np.unique(i.astype(np.int64) * n + j)            # each edge once each way
    i, j = key // n, key % n
    deg = np.bincount(i, minlength=n).astype(float)
    z = np.asarray(depth, float).copy()
    for _ in range(steps):
        mean = np.bincount(i, weights=z[j], minlength=n) / np.maximum(deg, 1.0)
        z = z + weight * np.where(deg > 0, mean - z, 0.0)
    return z


def jaw_band(xy: np.ndarray, start: np.ndarray) -> np.ndarray:
    """(K,) in [0, 1]: how much each point (K, 2) of the eye frame lies in the jaw's
    side-fall band: within `JAW_SMOOTH_REACH` inside where its fall begins (`start`,
    (K,)) or beyond, below the eye line (ramped as `JAW_RAMP`)."""
    ramp = np.clip((JAW_RAMP[0] - xy[:, 1]) / (JAW_RAMP[0] - JAW_RAMP[1]), 0.0, 1.0)
    return ramp * np.clip((np.abs(xy[:, 0]) - start + JAW_SMOOTH_REACH) / JAW_SMOOTH_REACH, 0.0, 1.0)


def brow_share(xy: np.ndarray) -> np.ndarray:
    """(K,) in [0, 1]: how much each point (K, 2) of the eye frame lies in the brows'
    band (`BROW_BAND`, `BROW_SIDE`), ramped linearly at its edges."""
    y0, y1, y2, y3 = BROW_BAND
    rise = np.clip((xy[:, 1] - y0) / (y1 - y0), 0.0, 1.0) * np.clip((y3 - xy[:, 1]) / (y3 - y2), 0.0, 1.0)
    return rise * np.clip((np.abs(xy[:, 0]) - BROW_SIDE[0]) / (BROW_SIDE[1] - BROW_SIDE[0]), 0.0, 1.0)


class HeadDepth:
    """A photo target's skin and parts moved in depth onto a real head's; see the module."""

    def __init__(self, model: FaceModel, across: str = "photo", lid_ahead: bool = True, jaw_outline: bool = True,
                 jaw_smooth: bool = False, corners: float | None = None, tip: float | None = None):
        """model: the target's personal model (fitted from the generic one: its vertex
        i is the generic vertex i, whose position picks the real depth); across: where
        a vertex's across-face place is read (`ACROSS`); lid_ahead: the upper lids drawn
        ahead of the lower ones (`render.lid_depth`, at the generic vertex's place; False:
        as before); jaw_outline: below the eye line the sides fall from the face's own
        outline (`side_from`; never across "generic"), turned and nodded with `DRAWN_RELIEF` and
        `DRAWN_PITCH_RELIEF`; False: from `SIDE_FROM` everywhere, with `MIDLINE_RELIEF`,
        the way before; jaw_smooth: with jaw_outline, the jaw's fall smoothed over the mesh
        (`smooth_band`, `JAW_SMOOTH`; False, the default: unsmoothed, as before); corners:
        the mouth's corners' extra fall (`corner_fall`; None: `CORNER_FALL`, 0: as before);
        tip: degrees the photo's head is drawn tipped back, its depth slanted by -tan(tip) per
        unit of the generic vertex's height (None: `TIP`; 0: as before)."""
        if across not in ACROSS:
            raise ValueError(f"across must be one of {', '.join(ACROSS)}, got {across!r}")
        generic = model.generic if model.generic is not None else model
        eyes = model.feature_points[[POINT_INDEX["eye_r_outer"], POINT_INDEX["eye_l_outer"]]]
        xy = generic.vertices[:, :2].copy()
        if across != "generic":      # the photo's own x (outside the mouth's area, for "photo")
            share = 1.0 if across == "photo-mouth" else 1.0 - mouth_share(generic.vertices[:, :2])
            xy[:, 0] += share * (model.vertices[:, 0] - xy[:, 0])
        jaw_outline = jaw_outline and across != "generic"      # "generic" stays the way before
        #: the depth scales a turn and a nod are drawn with (`render.posed.head_matrix`)
        self.relief, self.pitch_relief = (DRAWN_RELIEF, DRAWN_PITCH_RELIEF) if jaw_outline else MIDLINE_RELIEF
        if across == "generic":
            self.relief = GENERIC_RELIEF
        start = side_from(xy, xy[np.asarray(model.rows["outline"])]) if jaw_outline else SIDE_FROM
        drawn = real_depth(xy, start) * (1.0 - brow_share(xy) * (1.0 - BROW_DEPTH))
        if jaw_outline and jaw_smooth:
            drawn = smooth_band(drawn, model.triangles, JAW_SMOOTH_WEIGHT * jaw_band(xy, start), JAW_SMOOTH)
        drawn = drawn - corner_fall(generic.vertices[:, :2], CORNER_FALL if corners is None else corners)
        #: degrees the head is drawn tipped back (`render.posed.TIP_AXIS_SHARE`: its turn's axis with it)
        self.tip = float(TIP if tip is None else tip)
        drawn = drawn - np.tan(np.radians(self.tip)) * generic.vertices[:, 1]
        if lid_ahead:
            drawn = drawn + upper_lid_ahead(generic.vertices[:, :2])
        # the outer eye corners stay at the model's depth (the pivot is placed from them)
        self.offset = drawn - drawn[eyes].mean() + model.vertices[eyes, 2].mean() - model.vertices[:, 2]
        self._skin_xy = model.vertices[:, :2]
        self._part_offsets = {n: self._offsets_at(p.vertices[:, :2]) for n, p in model.parts.items()}
        for n, p in model.parts.items():            # an eyeball moves whole, by the skin at its centre
            if n.startswith("eyeball"):
                centre = p.vertices[:, :2].mean(axis=0, keepdims=True)
                self._part_offsets[n] = np.full(len(p.vertices), self._offsets_at(centre)[0])

    def _offsets_at(self, xy: np.ndarray) -> np.ndarray:
        """(K,): the mean offset of the skin vertices within PART_REACH of each point
        (K, 2), weighted by nearness; the nearest one's where none is."""
        d2 = ((xy[:, None, :] - self._skin_xy[None]) ** 2).sum(-1)
        w = np.exp(-0.5 * d2 / PART_REACH ** 2)
        s = w.sum(1)
        nearest = self.offset[np.argmin(d2, axis=1)]
        return np.where(s > 1e-6, (w @ self.offset) / np.maximum(s, 1e-12), nearest)

    def skin(self, vertices: np.ndarray, out: np.ndarray) -> np.ndarray:
        """The deformed skin (N, 3) at the real head's depth, written into out (N, 3)
        (`vertices` itself: moved in place)."""
        if out is not vertices:
            np.copyto(out, vertices)
        out[:, 2] += self.offset
        return out

    def part(self, name: str, vertices: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """A part's vertices (K, 3) (its rest vertex count) moved in depth with the skin
        around them: written into out (K, 3), else a new float32 array."""
        if out is None:
            out = np.array(vertices, np.float32)
        else:
            np.copyto(out, vertices)
        out[:, 2] += self._part_offsets[name]
        return out
