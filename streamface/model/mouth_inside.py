"""What a photo target's opening mouth shows behind the photo's own: a lit inside, drawn teeth.

A photo shows at most the teeth its lips leave visible (`model.teeth` hangs those from
the lips). Opened wider than the photo, the mouth showed the cavity bowl's near-black
(its colours 0.1-0.3 of full, lit from behind): a laugh read as a black hole where the
source shows its teeth (franck 3800 onto sbia1a_neutral.png, whose photo shows a sliver
of teeth; onto franck_neutral.png, whose lips are closed, nothing at all).

The cavity bowl is coloured as a mouth's inside (`inside_colours`, the "teeth" mouth
mode's default): the photo's own lip colour darkened, a tongue's (`TONGUE`) under the rest
lower lip, where the dropping lower lip uncovers the bowl (`TONGUE_AT`), darker up toward
the palate and out toward the corners (`BACK`), compensated for the renderer's lighting so
that a frontal face shows these colours. The observer reads the drawn mouth a little more
open and wider over it than over the near-black (all six fidelity runs: docs/fidelity.md,
session 12), and with the tongue where an opening shows it the corners' lift closer to the
source's (session 14).

Where the photo's lips are closed, a head's upper teeth can be drawn behind them
(`drawn_teeth`, the "drawn-teeth" mouth mode; vertex colours, the renderer's lit
program), fixed to the skull as a head's are: their biting edge `INCISAL_DISPLAY` below
the upper inner lip at rest (where a relaxed mouth's upper incisors end), reaching
`TEETH_HEIGHT` up behind the upper lip. Across, they span `ARCH_HALF_WIDTH` of the rest
mouth's width each side, their widths the front teeth's projected widths (`UPPER_TEETH`,
shares of the mouth's width), each tooth lighter at its middle and darker at its gaps,
toward the gum and toward the back of the arch, where they curve away in depth. A laugh
then shows teeth, but the observer reads the corners' lift and the width less (franck's
stored parameters every 20th frame drawn posed onto franck_neutral.png, gains open /
width / lift: 0.94 / 0.88 / 0.73 over the lit inside, 1.06 / 0.82 / 0.61 with the teeth),
so they are not the default. Drawn lower teeth, rising behind the lower lip with the
jaw, the observer read as the lower lip (the opening's gain on the astronaut 0.82 ->
0.57, her corner lift 0.89 -> 0.65, unposed): none are drawn.

    teeth = drawn_teeth(model, edge)             # a Part, fixed to the skull; edge (C,) per inner-lip column
"""
from __future__ import annotations

import numpy as np

from streamface.model import _kernels as K
from streamface.model.face import FaceModel, Part
from streamface.model.light import AMBIENT, LIGHT_DIR
from streamface.model.teeth import LOWER_TEETH_BACK, bands_depth

#: How far below the upper inner lip at rest the drawn incisors' edge lies (model units,
#: eye distances; a relaxed mouth shows 2-4 mm of them behind parted lips, 63 mm between
#: the eyes).
INCISAL_DISPLAY = 0.04
#: The teeth's height (model units), from their biting edge up.
TEETH_HEIGHT = 0.16
#: How far the drawn teeth reach across, each side, a share of the rest mouth's width.
ARCH_HALF_WIDTH = 0.6
#: The front teeth's projected widths from the middle out, shares of the rest mouth's
#: width (an adult's 8.5, 6.5, 7.5, 7 mm upper incisors, canines and premolars across a
#: 50 mm mouth, foreshortened by the arch's curve).
UPPER_TEETH = (0.17, 0.12, 0.10, 0.08, 0.07, 0.06)
#: The teeth's colour at their brightest (RGB in [0, 1]); how much darker a tooth is at
#: its gaps (a tooth is 5-10 pixels wide on a photo with 60 pixels between the eyes, and
#: darker gaps drew stripes), at its gum end and at the arch's end (falling off with the
#: cube of the way out).
COLOUR = (0.93, 0.9, 0.84)
GAP_SHADE, GUM_SHADE, BACK_SHADE = 0.8, 0.8, 0.35
#: How far back (model units) the arch curves at its ends; how far the teeth lie behind
#: the photo's bands (`model.teeth.bands_depth`, and its lower teeth's band), and at
#: least behind the skin in front.
ARCH_DEPTH, BEHIND_BANDS, BEHIND_SKIN = 0.05, 0.02, 0.03
#: The mouth's inside, as shares of the photo's lip colour: the tongue at the bowl's
#: bottom, the back (the palate, the far corners). Brighter, 0.8 / 0.35, franck's whole
#: clip onto his own photo read width 0.88 / 0.71 and corner lift 0.84 / 0.54 (r / slope;
#: the dark bowl's 0.88 / 0.78 and 0.86 / 0.61): a closed photo's lit inside in its lips'
#: own colour reads as lip.
TONGUE, BACK = 0.55, 0.18
#: Where the tongue lies in the bowl. "bowl" (before session 14): over the bowl's lower 0.6 of
#: its built height, which lies behind the chin, so an opening showed the bowl's top only, at
#: about 0.26 of the lip colour (the astronaut at cap12's frame 288: (57, 45, 43) against her
#: lip's (222, 160, 158)), a grey-black hole where the source shows its tongue. "opening":
#: from the lower inner lip at rest down, reaching `TONGUE` at `TONGUE_RAMP` (model units)
#: below it, so the bowl the dropping lower lip uncovers is the tongue, the back above it dark.
TONGUE_AT = "opening"
TONGUE_PLACES = ("bowl", "opening")
TONGUE_RAMP = 0.06


def _tooth_columns(widths: tuple, half: float, scale: float, gap: float) -> tuple[np.ndarray, np.ndarray]:
    """x (M,) of a row's columns from -half to half (model units about the mouth's middle)
    and each column's shade (M,): 1 at a tooth's middle, `gap` at its edges."""
    edges = np.cumsum(np.r_[0.0, np.asarray(widths, float) * scale])
    edges = edges[edges < half]
    edges = np.r_[edges, half]
    xs, shade = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        w = b - a
        xs += [a + 0.15 * w, a + 0.5 * w, b - 0.15 * w]
        shade += [0.95, 1.0, 0.95]
        xs.append(b)
        shade.append(gap)
    x = np.r_[0.0, xs]
    s = np.r_[gap, shade]
    return np.r_[-x[:0:-1], x], np.r_[s[:0:-1], s]


def drawn_teeth(model: FaceModel, edge: np.ndarray, colour: tuple = COLOUR) -> Part:
    """A row of upper teeth drawn behind a model's mouth (see the module's docstring).

    Parameters
    ----------
    model : FaceModel
        The personal model; its inner lip rows (the same number of columns) bound the mouth.
    edge : ndarray, shape (C,)
        The teeth's biting edge at each inner-lip column, model units (y).
    colour : (3,) floats
        The teeth's colour at their brightest, RGB in [0, 1] (`COLOUR`).

    Returns
    -------
    Part
        Rest vertices (K, 3), model units, triangles (T, 3), colours (K, 3); fixed to the
        skull (the renderer draws it where it is built).
    """
    up = np.asarray(model.rows["lip_upper_inner"])
    cols = model.vertices[up, 0]
    order = np.argsort(cols)
    width = float(cols.max() - cols.min())
    mid = 0.5 * float(cols.max() + cols.min())
    half = ARCH_HALF_WIDTH * width
    x, s = _tooth_columns(UPPER_TEETH, half, width, GAP_SHADE)
    e = np.interp(x + mid, cols[order], np.asarray(edge, float)[order])
    back = 1.0 - (1.0 - BACK_SHADE) * (np.abs(x) / half) ** 3
    rows = [(e, 1.0), (e + 0.35 * TEETH_HEIGHT, 1.0), (e + TEETH_HEIGHT, GUM_SHADE)]
    xy = np.concatenate([np.c_[x + mid, y] for y, _ in rows])
    shade = np.concatenate([s * g * back for _, g in rows])
    verts = np.c_[xy, _teeth_depth(model, xy, half, mid)]
    m = len(x)
    tris = np.array([t for r in range(len(rows) - 1) for j in range(m - 1) for t in
                     ((r * m + j, r * m + j + 1, (r + 1) * m + j + 1), (r * m + j, (r + 1) * m + j + 1, (r + 1) * m + j))],
                    np.int32)
    colours = np.clip(np.asarray(colour, float)[None] * shade[:, None], 0.0, 1.0)
    return Part(verts, tris, lit_compensated(verts, tris, colours).astype(np.float32))


def _teeth_depth(model: FaceModel, xy: np.ndarray, half: float, mid: float) -> np.ndarray:
    """The teeth's z (K,) at xy (K, 2): an arch curving back toward its ends, behind the
    photo's bands and everywhere `BEHIND_SKIN` behind the skin nearest in front of it."""
    front = bands_depth(model) - LOWER_TEETH_BACK - BEHIND_BANDS
    z = front - ARCH_DEPTH * ((xy[:, 0] - mid) / half) ** 2
    skin = model.vertices
    d2 = ((xy[:, None, :] - skin[None, :, :2]) ** 2).sum(-1)
    near = d2 < 0.06 ** 2
    local = np.where(near, skin[None, :, 2], np.inf).min(axis=1)
    return np.minimum(z, np.where(np.isfinite(local), local - BEHIND_SKIN, z))


def lit_factor(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(K,): how bright the renderer's lit program draws each vertex (K, 3) of a part
    (triangles (T, 3)) on a frontal face: ambient plus two-sided diffuse (`LIGHT_DIR`,
    `AMBIENT`) at its rest normal, the specular highlight left out."""
    n = np.zeros_like(vertices, dtype=np.float32)
    K.vertex_normals(vertices.astype(np.float32), triangles.astype(np.int32), n)
    return AMBIENT + (1.0 - AMBIENT) * np.abs(n @ LIGHT_DIR)


def lit_compensated(vertices: np.ndarray, triangles: np.ndarray, colours: np.ndarray) -> np.ndarray:
    """Vertex colours (K, 3) that the renderer's lit program shows as `colours` (K, 3) on a
    frontal face: divided by `lit_factor` (vertices (K, 3), triangles (T, 3))."""
    return np.clip(colours / np.maximum(lit_factor(vertices, triangles), AMBIENT)[:, None], 0.0, 1.0)


def inside_colours(cavity: Part, lip: np.ndarray, lower_lip: np.ndarray | None = None,
                   at: str | None = None) -> np.ndarray:
    """Colours (K, 3) for a cavity bowl's vertices: a mouth's inside in the photo's lip
    colour `lip` (3,), RGB in [0, 1] (see the module's docstring). `lower_lip` (C, 2): the
    lower inner lip's rest points, model units, where the tongue begins with `at`
    "opening" (`TONGUE_AT`; None: that, "bowl" where no lower lip is given)."""
    at = TONGUE_AT if at is None else at
    if at not in TONGUE_PLACES:
        raise ValueError(f"at must be one of {', '.join(TONGUE_PLACES)}, got {at!r}")
    v = cavity.vertices
    if at == "opening" and lower_lip is not None:
        lip_xy = np.asarray(lower_lip, float)
        order = np.argsort(lip_xy[:, 0])
        below = np.interp(v[:, 0], lip_xy[order, 0], lip_xy[order, 1]) - v[:, 1]    # under the rest lower lip
        tongue = np.clip(below / TONGUE_RAMP, 0.0, 1.0)
    else:
        lo, hi = v[:, 1].min(), v[:, 1].max()
        t = (v[:, 1] - lo) / max(hi - lo, 1e-9)                   # 0 at the bottom, 1 at the top
        tongue = np.clip(1.0 - t / 0.6, 0.0, 1.0)
    span = max(float(np.ptp(v[:, 0])), 1e-9)
    side = np.abs(v[:, 0] - 0.5 * (v[:, 0].max() + v[:, 0].min())) / (0.5 * span)
    share = BACK + (TONGUE - BACK) * tongue * np.clip(1.0 - side, 0.0, 1.0)
    colours = np.clip(np.asarray(lip, float)[None] * share[:, None], 0.0, 1.0)
    return lit_compensated(v, cavity.triangles, colours).astype(np.float32)
