"""A target's head turned, nodded, tilted and moved inside its photo.

    m = head_matrix(pose6)                       # (4, 4) model -> posed model
    skirt = Skirt(model, uv)                     # the photo around the face, warped
    verts = skirt.vertices(posed_outline_xy)     # (K, 3) per frame

The pose is the source's head motion since its calibration frame (`pose6`: yaw,
pitch, roll in degrees, x, y in eye distances, apparent scale; see
`streamface.solve.pose`), applied to the target model about a pivot behind the eyes,
where a head turns on its neck. It is limited to what a photo's texture can show
credibly (`PoseLimits`): beyond about 30 degrees of yaw the far cheek the photo never
saw would fill the view, and a large pitch shows the underside of the chin.

What shows around a turned head is the photo itself, warped: a `Skirt` of rings
around the face outline, its inner ring on the posed outline and its outer ring
fixed in the photo, textured with the photo where each ring lies unposed, so the
hair, ears, neck and background follow the head smoothly and no hole or smear opens
where the face moved away.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from streamface.model.face import FaceModel
from streamface.solve.pose import POSE_RELIEF, rotation_from_euler

#: Where the head turns: model units (eye distances) from the outer eye corners' midpoint.
PIVOT = np.array([0.0, -0.5, -1.0])
#: A head drawn tipped back by `tip` degrees (`render.head_depth.HeadDepth`) turns about an
#: axis tilted by this share of it (`head_matrix`'s axis_tilt): its depth's slant turned is
#: a shear (the chin swung further sideways than the brows) which the observer read in part
#: as roll (obama.jpg tipped 6: roll per degree of yaw 0.019 -> 0.058); the axis tilted by half
#: the tip leaves the turn's image motion no rotation about the line of sight (0.000).
TIP_AXIS_SHARE = 0.5
#: How far out the skirt's rings reach (times the outline's distance from the face's
#: centre) and how much of the outline's motion each ring follows: the hair and ears,
#: just outside the outline, move with the head (a falling-off skirt there stretched
#: franck's ear and hair when he tilted his head); the neck, shoulders and background
#: further out bend and then stay.
RING_SCALES = (1.0, 1.08, 1.2, 1.38, 1.62, 1.95, 2.4)
RING_FOLLOW = (1.0, 1.0, 0.97, 0.85, 0.55, 0.2, 0.0)
#: With `PosedHead`'s bend on, how much of a turn's and a nod's bending of the outline each
#: ring follows (its shift, tilt and scale as `RING_FOLLOW`, `HEAD_FOLLOW`): the ears and the
#: hair behind the outline lie nearer the pivot's depth than the outline does, so a turn or a nod
#: moves them less (followed whole, a turned obama.jpg's far cheek slid over its ear, a sliver of
#: the ear stayed beside it, and the observer read the turn as a nod down, docs/pose.md).
BEND_FOLLOW = (1.0, 0.7, 0.65, 0.6, 0.45, 0.2, 0.0)
#: How much of the head's scale (the pose's, about the outline's centre) each ring
#: follows: the hair and ears grow and shrink with the head whole (following only the
#: outline's displacement, `RING_FOLLOW`, the hair of a head that leant back kept its
#: size round a shrunk face). Whole out to HEAD_EXTENT times the outline (the
#: astronaut's hair at the sides, franck's and obama's all round), then falling off
#: linearly to the fixed outer ring. The outline's shift and tilt, and a turn's and a
#: nod's bending, are followed as `RING_FOLLOW`: franck's brows on the astronaut read
#: worse with the tilt followed whole (observer brow r / l over his whole clip 0.63 / 0.43
#: -> 0.60 / 0.40), and with the shift followed whole too (0.62 / 0.57 -> 0.60 / 0.53 over
#: his first 1500 frames); a similarity fitted to the outline reads a nod's
#: foreshortening as a shrink.
HEAD_EXTENT = 1.38
#: A ring's point within EDGE_RAMP (model units, eye distances) of the photo's border
#: moves into the photo less, down to not at all on and beyond the border (every ring
#: but the outline's; out of it, toward the border, as far as the head takes it): a
#: point from beyond the border carries no photo, and moved into view it drew the
#: border's pixels smeared (franck_neutral.png's sweater in stripes).
EDGE_RAMP = 0.5
HEAD_FOLLOW = tuple(float(np.clip((RING_SCALES[-1] - s) / (RING_SCALES[-1] - HEAD_EXTENT), 0.0, 1.0))
                    for s in RING_SCALES)


@dataclass(frozen=True)
class PoseLimits:
    """Largest pose a photo target is rendered with: degrees, eye distances, scale.

    The angles are clipped (a photo shows so far round a head and no further). The
    shift and the scale are what a texture warped round a moved head can show: the
    skirt (`Skirt`) stretches the photo between the head and its fixed outer ring by
    about the head's displacement over that band, so a head leaning back by 30% and
    dropping half an eye distance drew a shrunk face under stretched hair (cap12 ->
    the astronaut, frame 1000). With `soft` they approach their limits smoothly
    (x -> L tanh(x / L), the scale so in its log) instead of stopping there, so a head
    that keeps moving near a limit does not freeze; `soft=False` with
    `shift=0.5, scale=(0.85, 1.15)` is the way before."""
    yaw: float = 30.0
    pitch: float = 20.0
    roll: float = 30.0
    shift: float = 0.3
    scale: tuple[float, float] = (0.9, 1.1)
    soft: bool = True

    def clip(self, pose6: np.ndarray) -> np.ndarray:
        """The pose (6,) within the limits; NaN entries become neutral."""
        p = np.where(np.isfinite(pose6), pose6, [0, 0, 0, 0, 0, 1.0]).astype(float)
        lim = np.array([self.yaw, self.pitch, self.roll])
        p[:3] = np.clip(p[:3], -lim, lim)
        if not self.soft:
            p[3:5] = np.clip(p[3:5], -self.shift, self.shift)
            p[5] = np.clip(p[5], *self.scale)
            return p
        p[3:5] = self.shift * np.tanh(p[3:5] / self.shift)
        ls = np.log(max(p[5], 1e-6))
        bound = np.log(self.scale[0] if ls < 0 else self.scale[1])
        p[5] = np.exp(bound * np.tanh(ls / bound)) if bound != 0 else 1.0
        return p


def head_matrix(pose6: np.ndarray, limits: PoseLimits | None = PoseLimits(), relief: float = POSE_RELIEF,
                pivot: np.ndarray = PIVOT, photo_roll: float = 0.0,
                slant: tuple[float, float] = (0.0, 0.0), pitch_relief: float | None = None,
                axis_tilt: float = 0.0) -> np.ndarray:
    """The (4, 4) model -> posed-model matrix of a pose (6,): yaw, pitch, roll degrees,
    x, y eye distances, apparent scale; rotated about `pivot`, the model's depth scaled
    by `relief` first (that of the pose solve). limits None: the pose as given.

    `slant` (dz/dx, dz/dy) is the model's mean depth gradient (`depth_slant`): the
    relief deepens the face about that slanted plane and keeps the slant itself, so a
    chin a little in front of the forehead is not pushed three times as far forward
    (a turn of a face slanted so draws its midline tilted, which the observer reads as
    roll: 0.13-0.15 degrees per degree of yaw on the astronaut with relief 3).

    The pivot is a point of the deepened face (`pivot` after the relief; 1 eye distance
    behind the eyes): the model's own points, deepened, turn about it (pivot itself
    deepened, the eyes swung on a 3-eye-distance arm: a 15-degree turn and a 14-degree
    nod moved franck_neutral.png's eyes 0.8 and 0.7 eye distances, off the frame).

    The pose is the source's motion in the camera's axes; a model drawn into its photo
    turned by `photo_roll` degrees (the photo's eye line against the image's, see
    `photo_roll`) gets that motion in its own axes, R_model = Rz(-roll) R Rz(roll), so
    a turn about the image's vertical stays one (unconjugated, franck_neutral.png's
    8.7-degree tilt made the observer read 0.20 degrees of yaw per degree of nod).

    `pitch_relief` (None: `relief`) is the depth scale a nod is drawn with: the face is
    nodded deepened by it, then its depth scaled to `relief` and turned (`PITCH_RELIEF`;
    a photo target at a real head's depth nods deeper than it turns,
    `render.head_depth`).

    `axis_tilt` (degrees) tilts the turn's axis (the yaw's only; the tilt's and the nod's
    stay) by a nod of that much, its factor T Ry T^T with T = Rz(-photo_roll) Rx(axis_tilt):
    negative, the axis leans its top away from the camera, as a head tipped back
    (`render.head_depth.HeadDepth`'s tip) turns about its own neck; 0: about the image's
    vertical, the way before (tilting the roll's axis too made a tilt read as a turn, 0.05
    degrees of yaw per degree of roll on three photos)."""
    p = limits.clip(pose6) if limits is not None else np.asarray(pose6, float)
    k = relief if pitch_relief is None else pitch_relief
    into_model, after_nod, nod_relief, on_model = _fixed_parts(float(relief), float(k), tuple(map(float, slant)),
                                                               float(photo_roll), tuple(map(float, pivot)))
    if axis_tilt:            # R = Rz(roll) Ry(yaw): the tilt on the turn's factor only
        tilt = into_model @ rotation_from_euler(0.0, float(axis_tilt), 0.0)
        turn = (into_model @ rotation_from_euler(0.0, 0.0, p[2]) @ into_model.T) \
            @ (tilt @ rotation_from_euler(p[0], 0.0, 0.0) @ tilt.T)
    else:
        turn = into_model @ rotation_from_euler(p[0], 0.0, p[2]) @ into_model.T
    nod = into_model @ rotation_from_euler(0.0, p[1], 0.0) @ into_model.T
    # the nod sees the face deepened by k; the scaling after it (to `relief` in all)
    # moves points along the line of sight only, unseen until the head also turns
    A = p[5] * turn @ after_nod @ nod @ nod_relief
    m = np.eye(4)
    m[:3, :3] = A
    m[:3, 3] = pivot - A @ on_model + into_model @ np.array([p[3], p[4], 0.0])
    return m


@lru_cache(maxsize=32)
def _fixed_parts(relief: float, k: float, slant: tuple[float, float], photo_roll: float,
                 pivot: tuple[float, float, float]) -> tuple[np.ndarray, ...]:
    """`head_matrix`'s parts that do not change with the pose, computed once per head (read-only):
    the rotation into the model's axes (3, 3), the relief matrices after and before the nod (3, 3),
    and the pivot's point on the model (3,)."""
    into_model = rotation_from_euler(0.0, 0.0, -photo_roll)
    # the pivot is where it is on the deepened face (the point the relief takes there):
    # the eyes swing on an arm of |pivot| eye distances, not relief times it
    on_model = np.linalg.solve(relief_matrix(relief, slant), np.array(pivot))
    parts = (into_model, relief_matrix(relief / k, slant), relief_matrix(k, slant), on_model)
    for a in parts:
        a.flags.writeable = False
    return parts


def relief_matrix(k: float, slant: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """(3, 3): the depth scaled by k about the plane of depth gradient `slant`
    (dz/dx, dz/dy), which stays; x and y unchanged."""
    S = np.diag([1.0, 1.0, k])
    S[2, :2] = -(k - 1.0) * np.asarray(slant, float)
    return S


def depth_slant(vertices: np.ndarray) -> tuple[float, float]:
    """The least-squares plane z = c + gx x + gy y through a model's vertices (N, 3):
    (gx, gy), its depth per unit across and up."""
    v = np.asarray(vertices, float)
    coef, *_ = np.linalg.lstsq(np.c_[np.ones(len(v)), v[:, 0], v[:, 1]], v[:, 2], rcond=None)
    return float(coef[1]), float(coef[2])


def photo_roll(target) -> float:
    """The roll (degrees, counter-clockwise in the image) of a target's model as drawn
    into its photo (`target.to_image`, model x right, y up -> image x right, y down)."""
    m = np.asarray(target.to_image.matrix(), float)
    return float(np.degrees(np.arctan2(-m[1, 0], m[0, 0])))


class Skirt:
    """Rings of photo around a model's outline; see the module's docstring."""

    def __init__(self, model: FaceModel, to_uv, depth: float = -3.0, head_follow=HEAD_FOLLOW, bend_follow=None):
        """model: the target's personal model (its `rows["outline"]` a closed loop);
        to_uv: model (K, 2) -> texture coordinates (K, 2); depth: the rings' z;
        head_follow: each ring's share of the head's similarity (`HEAD_FOLLOW`), or None:
        every ring follows `RING_FOLLOW` of the outline's displacement only, the way before;
        bend_follow: each ring's share of a turn's and a nod's bending (`BEND_FOLLOW`), or None:
        `RING_FOLLOW`'s, the way before."""
        self.outline = np.asarray(model.rows["outline"])
        rest = model.vertices[self.outline, :2]
        self.centre = rest.mean(axis=0)
        scales, self.follow = np.asarray(RING_SCALES), np.asarray(RING_FOLLOW)
        self.head_follow = None if head_follow is None else np.asarray(head_follow, float)
        self.bend_less = None if bend_follow is None else self.follow - np.asarray(bend_follow, float)
        self.rest = self.centre + (rest - self.centre)[None] * scales[:, None, None]   # (rings, L, 2)
        self._inner_centre = self.rest[0].mean(axis=0)             # what the head's growth is about
        self._about = self.rest - self._inner_centre                # (rings, L, 2) the rings about it
        n_rings, n = self.rest.shape[:2]
        self.texcoords = np.asarray(to_uv(self.rest.reshape(-1, 2)), np.float32)
        self.inside = np.ones(self.rest.shape[:2])                  # (rings, L) the border's ramp
        self.inward = np.zeros(self.rest.shape)                     # (rings, L, 2) into the photo
        if self.head_follow is not None:
            w, normal = _border_ramp(self.rest[1:].reshape(-1, 2), to_uv)
            self.inside[1:], self.inward[1:] = w.reshape(n_rings - 1, n), normal.reshape(n_rings - 1, n, 2)
        tris = []
        for k in range(n_rings - 1):
            a, b = k * n, (k + 1) * n
            for i in range(n):
                j = (i + 1) % n
                tris += [(a + i, b + i, b + j), (a + i, b + j, a + j)]
        self.triangles = np.array(tris, np.int32)
        self._out = np.full((n_rings * n, 3), depth, np.float32)

    @property
    def n_vertices(self) -> int:
        """The skirt's vertex count (its rings times the outline's points)."""
        return len(self._out)

    def vertices(self, posed_outline_xy: np.ndarray, head: np.ndarray | None = None,
                 bend: np.ndarray | None = None) -> np.ndarray:
        """The rings (K, 3) for the outline's posed positions (L, 2), model units: each
        ring follows `head_follow` of the head's growth in the image, `head` (2, 2)
        (`PosedHead`: the pose's scale times the identity; None: the similarity nearest
        the outline's motion, `similarity_2d`) about the outline's centre, and `follow`
        of the rest of the outline's motion (its shift and tilt, a turn's and a nod's
        bending); `bend` (L, 2): the turn's and nod's part of that motion, followed by
        `bend_follow` instead (None, or no bend_follow: as the rest)."""
        rest = self.rest
        if self.head_follow is None:
            d = posed_outline_xy - rest[0]
            self._out[:, :2] = (rest + self.follow[:, None, None] * d[None]).reshape(-1, 2)
            return self._out
        a = similarity_2d(rest[0], posed_outline_xy)[0] if head is None else np.asarray(head, float)
        grown = self._about @ (a - np.eye(2)).T                      # (rings, L, 2) the head's scale and tilt
        left = posed_outline_xy - self._inner_centre - self._about[0] @ a.T   # (L, 2) its shift, and the rest
        d = self.head_follow[:, None, None] * grown + self.follow[:, None, None] * left[None]
        if bend is not None and self.bend_less is not None:
            d -= self.bend_less[:, None, None] * bend[None]
        # near the border only the move into the photo is held back (what moves out takes
        # the photo with it; what moves in would bring the outside in as smeared border)
        into = np.maximum((d * self.inward).sum(-1), 0.0)
        v = rest + d - ((1.0 - self.inside) * into)[..., None] * self.inward
        self._out[:, :2] = v.reshape(-1, 2)
        return self._out


def _border_ramp(xy: np.ndarray, to_uv) -> tuple[np.ndarray, np.ndarray]:
    """For points (K, 2) of the model: how far (in [0, 1] over `EDGE_RAMP` model units)
    each lies inside the photo (texture coordinates in [0, 1]; 0 on and beyond its
    border), and the unit direction (K, 2), model axes, into the photo from its nearest
    border."""
    uv = np.asarray(to_uv(xy), float)
    jac = np.asarray(to_uv(xy[:1] + np.eye(2)), float) - uv[:1]      # row j: uv per unit step in x_j
    grad = np.linalg.norm(jac, axis=0)                                # |d uv_c / d xy|, c = u, v
    margins = np.c_[uv, 1.0 - uv] / np.r_[grad, grad]                 # (K, 4) model units to each border
    side = margins.argmin(axis=1)
    inward = (jac / np.maximum(grad, 1e-12)).T                        # row c: model direction uv_c grows
    normal = np.where((side < 2)[:, None], 1.0, -1.0) * inward[side % 2]
    return np.clip(margins.min(axis=1) / EDGE_RAMP, 0.0, 1.0), normal


def similarity_2d(src: np.ndarray, dst: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The least-squares similarity (scale, rotation, shift) taking points src (L, 2)
    onto dst (L, 2): (A (2, 2), t (2,)) with dst ~ src @ A.T + t."""
    cs, cd = src.mean(axis=0), dst.mean(axis=0)
    zs = (src[:, 0] - cs[0]) + 1j * (src[:, 1] - cs[1])
    zd = (dst[:, 0] - cd[0]) + 1j * (dst[:, 1] - cd[1])
    k = np.vdot(zs, zd) / max(float(np.vdot(zs, zs).real), 1e-12)
    A = np.array([[k.real, -k.imag], [k.imag, k.real]])
    return A, cd - A @ cs


#: Depth relief of the rendered head when it turns (times the model's z). The pose is
#: solved on a deeper nose and brows than the rendered model has, so the target drawn
#: with the pose solve's relief (2) looked turned less than the source to the observer
#: (yaw slope 0.51 franck -> franck_neutral, 0.50 cap12 -> astronaut); with 3: 0.84 and
#: 0.80, pitch 1.37 and 1.12.
RENDER_RELIEF = 3.0
#: ... and when it nods (`head_matrix`'s pitch_relief). Nodded on the face deepened 3
#: times, the nose's underside slides up over its bridge (a snout at 8-15 degrees back,
#: franck -> franck_neutral.png frames 1196 and 2427); at 2.5 it stays on the face, but
#: the observer reads the nod short: per degree of a pure nod of a neutral photo
#: (`benchmarks/pose_sweep.py`) 3 -> 2.5 (-> 2): franck_neutral.png 1.04 -> 0.86 (0.70),
#: obama.jpg 1.17 -> 0.99 (0.80); whole clips (`benchmarks/fidelity.py`, with the pivot
#: on the deepened face) cap13-obama's pitch r / slope 0.74 / 0.84 -> 0.71 / 0.66, below
#: the issue's 0.7, franck-self's 0.86 / 1.27 -> 0.84 / 0.98. So the nod keeps relief 3.
PITCH_RELIEF = RENDER_RELIEF


#: How a photo's head moves in it (`PosedHead`'s `motion`): "whole", the hair and ears
#: with it (`HEAD_FOLLOW`) within soft limits of 0.3 eye distances and a scale of
#: 0.9-1.1; "outline", the way before: the skirt following the outline's displacement
#: only, hard limits of 0.5 and 0.85-1.15.
HEAD_MOTIONS = {"whole": (PoseLimits(), HEAD_FOLLOW),
                "outline": (PoseLimits(shift=0.5, scale=(0.85, 1.15), soft=False), None)}


class PosedHead:
    """A renderer's head pose per frame: the model matrix and, for a photo target, the skirt."""

    def __init__(self, model: FaceModel, renderer, target=None, depth=None, motion: str = "whole",
                 bend: bool = False):
        """target: a `streamface.target.Target` (its photo around the face becomes the
        skirt, set as `renderer`'s backdrop) or None (the generic model, no skirt);
        motion: a key of `HEAD_MOTIONS`, the limits and the skirt's following;
        depth: the target's `render.head_depth.HeadDepth` when it is drawn at a real
        head's depth (its slant is the real depth's; turned and nodded with its
        `relief` and `pitch_relief`), None at the model's own (`RENDER_RELIEF`,
        `PITCH_RELIEF`); bend: the skirt follows a turn's and a nod's bending by
        `BEND_FOLLOW` (with motion "whole"; False: as its shift, the way before)."""
        if motion not in HEAD_MOTIONS:
            raise ValueError(f"motion must be one of {', '.join(HEAD_MOTIONS)}, got {motion!r}")
        limits, head_follow = HEAD_MOTIONS[motion]
        plain = depth is None
        self.relief, self.pitch_relief = (RENDER_RELIEF, PITCH_RELIEF) if plain else \
            (depth.relief, depth.pitch_relief)
        #: the motion's axes tilted with a tipped head's (`head_matrix`'s axis_tilt)
        self.axis_tilt = 0.0 if plain else -TIP_AXIS_SHARE * depth.tip
        self.limits = limits
        self.skirt = None
        self.photo_roll = photo_roll(target) if target is not None else 0.0
        self.slant = depth_slant(model.vertices if plain else depth.skin(model.vertices, np.empty_like(model.vertices)))
        if target is not None:
            h, w = target.image.shape[:2]
            self.skirt = Skirt(model, lambda xy: target.to_image.to_image(xy) / [w, h], head_follow=head_follow,
                               bend_follow=BEND_FOLLOW if bend and head_follow is not None else None)
            renderer.set_backdrop(self.skirt.triangles, self.skirt.texcoords)

    def frame(self, vertices: np.ndarray, pose: np.ndarray | None, outline: np.ndarray | None = None):
        """(model matrix (4, 4) or None, skirt vertices (K, 3) or None) for a frame's
        deformed vertices (N, 3) and pose (6,) or None (the head as in the photo);
        `outline` (K, 3): where the skirt's inner ring follows the outline instead of
        `vertices[skirt.outline]` (a jaw dropped in front of the neck, `render.jaw_skin`)."""
        if pose is None:
            return None, None
        p = self.limits.clip(pose)
        m = head_matrix(p, None, self.relief, photo_roll=self.photo_roll, slant=self.slant,
                        pitch_relief=self.pitch_relief, axis_tilt=self.axis_tilt)
        if self.skirt is None:
            return m, None
        o = vertices[self.skirt.outline] if outline is None else outline
        posed = o @ m[:2, :3].T + m[:2, 3]
        bend = None
        if self.skirt.bend_less is not None:        # the same pose unturned, unnodded
            flat = head_matrix(np.r_[0.0, 0.0, p[2:]], None, self.relief, photo_roll=self.photo_roll,
                               slant=self.slant, pitch_relief=self.pitch_relief, axis_tilt=self.axis_tilt)
            bend = posed - (o @ flat[:2, :3].T + flat[:2, 3])
        return m, self.skirt.vertices(posed, p[5] * np.eye(2), bend)
