"""Closed lids on a photo target: the photo's own eyes, shut.

A photo shows open eyes only. Closing the model's lids stretches the photo's lid
margins, creases and lashes over the opening, and where the fitted lids lie inside
the photo's eye (a corner found short, a lid found low) the stretched skin carries
sclera and iris with it: the observer read such shut lids as 0.18-0.71 of the open
eye (a real blink: 0.11-0.21). So a photo target also gets a shut-eye image: the
photo with each eye's opening filled in with the skin around it (`render.skin_fill`;
`cv2.inpaint` before, selectable) and a lash line drawn where the model's lids meet. As an eye's channel rises from
`FADE_FROM` to 1 the skin of its sphincter zone fades from the deformed photo to
that image, looked up where the eye channels alone take the skin (not where it came
from), so a fully shut eye is the photo's own face with the eye shut, its crease and
brow where they were, or where the other channels moved them.
"""
from __future__ import annotations

import cv2
import numpy as np

from streamface import params as P
from streamface.expressions import smoothstep
from streamface.render.skin_fill import inpaint_radius, skin_fill

#: The shut-eye image fades in from this eyelid channel to 1 (full). Its lash line lies
#: where the shut lids rest (on obama.jpg 9 px below the lowered lids' slit at 0.6-0.8),
#: so fading in from here a closing eye shows two lash lines; `ShutLids(fade_from=
#: LATE_FADE_FROM)` shows the lowered lids' own slit alone up to 0.75 (the observer's eye r
#: within 0.007 of this on four runs: docs/extraction.md, session 15; not the default).
FADE_FROM = 0.5
LATE_FADE_FROM = 0.75
#: ... and over the eyeballs (`render.shut_layer`: through the shut lids' folds) from this
#: one, once the lids have met: before, the opening between them shows the photo's eye.
EYEBALL_FADE_FROM = 0.9
#: The filled-in region: the fitted opening scaled about its middle by (x, y) and
#: widened by MASK_MARGIN eye distances (fitted lids miss the photo's by up to about
#: 0.03 eye distances, corners by more).
MASK_SCALE = (1.1, 1.3)
MASK_MARGIN = 0.02
#: The box searched for the photo's own eye beyond the fitted one: this far (eye
#: distances, x and y) around the fitted opening; and how unlike the skin (Lab
#: distance, OpenCV's 8-bit scale) an eye pixel is.
BOX_REACH = (0.08, 0.03)
SKIN_DISTANCE = 22.0
#: How far the box reaches: "whole" (toward the nose WHOLE_REACH eye distances, the skin
#: still the BOX_REACH box's border, and the holes the region encloses filled:
#: astronaut.jpg's left eye was fitted 6 px, 0.09 eye distances, short of the photo's
#: inner corner, and its caruncle, outside the BOX_REACH box, stayed a dark spot beside
#: the shut lash line), the default (SHUT_MASK), or "touching" (BOX_REACH alone, no holes
#: filled: the way before; the observer's cap12-astronaut eye_open_l r 0.784 with it, 0.780
#: with "whole", the other runs within 0.006: docs/extraction.md, session 16).
MASKS = ("whole", "touching")
SHUT_MASK = "whole"
WHOLE_REACH = 0.16
#: The lash line of a shut eye: thickness (eye distances) and darkness (the share of
#: the way from the skin to the eye region's darkest pixels).
LASH_WIDTH = 0.014
LASH_DARKNESS = 0.8
LASH_SAG = 0.025
#: ... but never thinner than this (pixels): in a small photo (66 px between the eyes)
#: LASH_WIDTH is under a pixel; drawn that faint the line hardly showed and the observer
#: read the shut eye by what was left around it (sbia1a's right eye 0.4-0.65 open).
LASH_MIN_PX = 2.0
#: How the opening is filled: "skin" (`render.skin_fill`) or "inpaint" (`cv2.inpaint`, Telea).
FILLS = ("skin", "inpaint")
#: How the shut lid is drawn: "lit" (with fill "skin", the fill's top no darker than
#: the skin below; the lash line at least LASH_MIN_PX wide) or "flat" (c919dfc's fill,
#: the top the lid skin above; the lash line LASH_WIDTH wide however thin, drawn by
#: `lash_cover` in both styles).
STYLES = ("lit", "flat")
#: Where a vertex looks the shut-eye image up: "eyes", where the eye channels alone
#: take it (so the shut eye stays where the photo's eye is, and what the other
#: channels move, a raised brow above all, moves in it as in the skin under it: looked
#: up where it was drawn, a brow that had moved showed twice as the image faded in);
#: or "drawn", where it is drawn (c919dfc).
LOOKUPS = ("eyes", "drawn")
EYE_CHANNELS = (P.CHANNEL_INDEX["orbicularis_oculi_r"], P.CHANNEL_INDEX["orbicularis_oculi_l"])


def eye_mask(image: np.ndarray, contour_px: np.ndarray, eye_px: float, way: str = SHUT_MASK,
             nose_x: float | None = None) -> np.ndarray:
    """(H, W) uint8 mask (255 inside) of one eye's region to fill in.

    The fitted opening `contour_px` (K, 2) photo pixels scaled by MASK_SCALE about its
    middle, joined by the pixels near it unlike the skin around it (the sclera and
    iris a short fitted corner leaves out: Lab distance over SKIN_DISTANCE from the
    median of a box's border, in the components that touch the opening), widened by
    MASK_MARGIN eye distances. image: the RGB photo; eye_px: its eye distance, pixels;
    way: one of `MASKS` ("whole": the box reaches WHOLE_REACH toward `nose_x`, the face's
    midline, photo pixels, if given, and the holes the region encloses are filled)."""
    if way not in MASKS:
        raise ValueError(f"way must be one of {', '.join(MASKS)}, got {way!r}")
    h, w = image.shape[:2]
    mid = 0.5 * (contour_px.min(axis=0) + contour_px.max(axis=0))
    grown = mid + (contour_px - mid) * np.array(MASK_SCALE)
    mask = np.zeros((h, w), np.uint8)
    cv2.fillPoly(mask, [np.round(grown).astype(np.int32)], 255)
    reach = np.array(BOX_REACH) * eye_px
    lo = np.floor(contour_px.min(axis=0) - reach).astype(int)
    hi = np.ceil(contour_px.max(axis=0) + reach).astype(int)
    x0, y0 = np.maximum(lo, 0)
    x1, y1 = min(hi[0], w - 1) + 1, min(hi[1], h - 1) + 1
    if x1 - x0 > 2 and y1 - y0 > 2:
        lab = cv2.cvtColor(np.ascontiguousarray(image[y0:y1, x0:x1]), cv2.COLOR_RGB2LAB).astype(np.float32)
        border = np.r_[lab[0], lab[-1], lab[:, 0], lab[:, -1]]
        skin = np.median(border, axis=0)            # the skin: the BOX_REACH box's border
        if way == "whole" and nose_x is not None:   # searched toward the nose, where a fitted corner falls short
            if nose_x > mid[0]:
                x1 = min(int(np.ceil(contour_px[:, 0].max() + WHOLE_REACH * eye_px)), w - 1) + 1
            else:
                x0 = max(int(np.floor(contour_px[:, 0].min() - WHOLE_REACH * eye_px)), 0)
            lab = cv2.cvtColor(np.ascontiguousarray(image[y0:y1, x0:x1]), cv2.COLOR_RGB2LAB).astype(np.float32)
        unlike = (np.linalg.norm(lab - skin, axis=2) > SKIN_DISTANCE).astype(np.uint8)
        n, labels = cv2.connectedComponents(unlike, connectivity=8)
        touching = np.unique(labels[(mask[y0:y1, x0:x1] > 0) & (unlike > 0)])
        mask[y0:y1, x0:x1] |= np.isin(labels, touching[touching > 0]).astype(np.uint8) * 255
    r = max(int(round(MASK_MARGIN * eye_px)), 1)
    mask = cv2.dilate(mask, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1)))
    return fill_holes(mask) if way == "whole" else mask


def fill_holes(mask: np.ndarray) -> np.ndarray:
    """(H, W) uint8 `mask` (255 inside) with every region it encloses (not reached from
    the image's border through the outside, 4-connected) set to 255."""
    padded = np.pad((mask > 0).astype(np.uint8), 1)
    n, labels = cv2.connectedComponents(1 - padded, connectivity=4)
    outside = labels == labels[0, 0]
    return np.where(outside[1:-1, 1:-1], mask, 255).astype(np.uint8)


def shut_eye_image(image: np.ndarray, contours_px: list[np.ndarray], lash_lines_px: list[np.ndarray],
                   eye_px: float, fill: str = "skin", style: str = "lit", mask: str = SHUT_MASK) -> np.ndarray:
    """The photo with its eyes shut.

    Parameters
    ----------
    image : (H, W, 3) uint8
        The photo (any channel order; kept).
    contours_px : list of (K, 2) arrays
        Each eye's fitted opening, photo pixels.
    lash_lines_px : list of (M, 2) arrays
        Where each shut eye's lashes lie (`lash_line`), photo pixels.
    eye_px : float
        The outer-eye-corner distance, photo pixels.
    fill : str
        One of `FILLS`: how each eye's region is filled in.
    style : str
        One of `STYLES`: how the shut lid is drawn.
    mask : str
        One of `MASKS`: which pixels beside the fitted opening are filled (`eye_mask`).

    Returns
    -------
    (H, W, 3) uint8: each eye's region filled in from the skin around it, with a dark
    antialiased lash line.
    """
    if fill not in FILLS:
        raise ValueError(f"fill must be one of {', '.join(FILLS)}, got {fill!r}")
    if style not in STYLES:
        raise ValueError(f"style must be one of {', '.join(STYLES)}, got {style!r}")
    out = image.copy()
    gray = cv2.cvtColor(image, cv2.COLOR_RGB2GRAY)
    lit = style == "lit"
    thick = max(LASH_WIDTH * eye_px, LASH_MIN_PX if lit else 0.0)
    way = mask
    nose_x = float(np.mean([c[:, 0].mean() for c in contours_px])) if len(contours_px) == 2 else None
    for contour, line in zip(contours_px, lash_lines_px):
        mask = eye_mask(image, contour, eye_px, way, nose_x)
        if not mask.any():
            continue
        out = (skin_fill(out, mask, eye_px, lit=lit) if fill == "skin"
               else cv2.inpaint(out, mask, inpaint_radius(eye_px), cv2.INPAINT_TELEA))
        inside = mask > 0
        dark = image[inside][gray[inside] <= np.percentile(gray[inside], 5)].mean(axis=0)
        a = (LASH_DARKNESS * lash_cover(image.shape[:2], line, thick))[..., None]
        out = np.clip(out * (1.0 - a) + dark * a, 0, 255).astype(np.uint8)
    return out


class ShutLids:
    """A photo target's shut-eye image and, per frame, how much of it each skin
    vertex shows and where it looks it up.

    Parameters
    ----------
    target : streamface.target.Target
        The photo target (its model, photo and model-to-photo map).
    deformer : streamface.model.deform.Deformer
        The target model's deformer (which vertices its eye sphincters move).
    fill : str
        How the shut-eye image fills the photo's eyes, one of `FILLS`.
    style : str
        How its shut lids are drawn, one of `STYLES`.
    lookup : str
        One of `LOOKUPS`: where each vertex looks the shut-eye image up.
    fade_from : float
        The eyelid channel the shut-eye image fades in from (`FADE_FROM`).
    mask : str
        One of `MASKS`: which pixels beside each fitted opening are filled (`eye_mask`).
    """

    def __init__(self, target, deformer, fill: str = "skin", style: str = "lit", lookup: str = "eyes",
                 fade_from: float = FADE_FROM, mask: str = SHUT_MASK) -> None:
        if lookup not in LOOKUPS:
            raise ValueError(f"lookup must be one of {', '.join(LOOKUPS)}, got {lookup!r}")
        model, sim = target.model, target.to_image
        self.to_uv = lambda xy: sim.to_image(xy) / [target.image.shape[1], target.image.shape[0]]  # noqa: E731
        contours, lines = [], []
        for side in "rl":
            up, lo = model.rows[f"lid_upper_{side}"], model.rows[f"lid_lower_{side}"]
            contours.append(sim.to_image(model.vertices[np.r_[up, lo[::-1]], :2]))
            lines.append(sim.to_image(lash_line(model.vertices[up, :2])))
        self.image = shut_eye_image(target.image, contours, lines, sim.scale, fill, style, mask)
        self.side = eye_regions(model, deformer)
        self.vertices = np.flatnonzero(self.side >= 0)
        tris = model.triangles
        self.triangles = tris[(self.side[tris] >= 0).any(axis=1)].astype(np.int32)
        self.weights = np.zeros(model.n_vertices, np.float32)
        self.uv = np.ascontiguousarray(target.texcoords, np.float32).copy()
        self._by_eyes = deformer.restricted(self.vertices) if lookup == "eyes" else None
        self._eyes_params = np.zeros(P.N_CHANNELS)
        self._eye_channels = np.array(EYE_CHANNELS)
        self._eye_verts = np.empty((len(self.vertices), 3)) if lookup == "eyes" else None
        self.fades = np.zeros(2, np.float32)     # each eyeball's share of the shut-eye image, [right, left]
        self.fade_from = float(fade_from)

    def update(self, params: np.ndarray, vertices: np.ndarray) -> bool:
        """This frame's `weights` (N,) and `uv` (N, 2) from `params` (22,) and the
        deformed `vertices` (N, 3) (before any head pose; with lookup "eyes" unused,
        the eye channels alone place the lookup); returns whether any vertex shows the
        shut-eye image."""
        fade = np.array([fade_weight(params[ch], self.fade_from) for ch in EYE_CHANNELS], np.float32)
        self.fades[:] = [fade_weight(params[ch], EYEBALL_FADE_FROM) for ch in EYE_CHANNELS]
        idx = self.vertices
        self.weights[idx] = fade[self.side[idx]]
        if not fade.any():
            return False
        if self._by_eyes is None:
            self.uv[idx] = self.to_uv(vertices[idx, :2])
        else:
            self._eyes_params[self._eye_channels] = params[self._eye_channels]
            self.uv[idx] = self.to_uv(self._by_eyes.apply(self._eyes_params, out=self._eye_verts)[:, :2])
        return True


def lash_cover(shape: tuple[int, int], line: np.ndarray, width: float, samples: int = 200) -> np.ndarray:
    """(H, W) float in [0, 1]: how much of each pixel a lash line `width` pixels wide
    along `line` (M, 2) pixels covers: its centre's distance inside the band's edge plus
    half a pixel, clipped, so a line thinner than a pixel comes out fainter, not wider."""
    seg = np.linalg.norm(np.diff(line, axis=0), axis=1)
    s = np.r_[0.0, np.cumsum(seg)]
    t = np.linspace(0.0, s[-1], samples)
    pts = np.c_[np.interp(t, s, line[:, 0]), np.interp(t, s, line[:, 1])]
    cover = np.zeros(shape, np.float32)
    r = int(np.ceil(width)) + 2
    x0, y0 = np.maximum(np.floor(pts.min(axis=0)).astype(int) - r, 0)
    x1 = min(int(np.ceil(pts[:, 0].max())) + r, shape[1] - 1) + 1
    y1 = min(int(np.ceil(pts[:, 1].max())) + r, shape[0] - 1) + 1
    if x1 <= x0 or y1 <= y0:
        return cover
    gy, gx = np.mgrid[y0:y1, x0:x1].astype(np.float32)
    d = np.hypot(gx[..., None] - pts[:, 0], gy[..., None] - pts[:, 1]).min(axis=2) - 0.5 * width
    cover[y0:y1, x0:x1] = np.clip(0.5 - d, 0.0, 1.0)
    return cover


def lash_line(upper: np.ndarray, samples: int = 24) -> np.ndarray:
    """(samples, 2) model units: the line a shut eye's lashes make, an arc from corner
    to corner (the ends of `upper`, (K, 2), the open upper lid's row) sagging LASH_SAG
    eye distances below their chord in the middle, as a shut upper lid rests on the
    lower lid's curve."""
    a, b = upper[np.argmin(upper[:, 0])], upper[np.argmax(upper[:, 0])]
    t = np.linspace(0.0, 1.0, samples)[:, None]
    return a + t * (b - a) - [0.0, LASH_SAG] * np.sin(np.pi * t)


def eye_regions(model, deformer) -> np.ndarray:
    """(N,) int: for each skin vertex the eye (0 right, 1 left) whose sphincter moves
    it (`deformer`'s basis) or whose outer half-ellipse holds it (the band through the
    corners does not move), else -1: the region the shut-eye image fades in over."""
    sp = model.sphincters
    side = np.full(model.n_vertices, -1)
    for k, ch in enumerate(EYE_CHANNELS):
        side[deformer.moved_by(ch)] = k
    for k in range(2):
        d = model.vertices[:, :2] - sp.centre[k]
        dy = d[:, 1] - sp.slope[k] * d[:, 0]
        a, b_up, b_down = sp.outer[k]
        inside = (d[:, 0] / a) ** 2 + (dy / np.where(dy > 0, b_up, b_down)) ** 2 <= 1.0
        side[inside & (side < 0)] = k
    return side


def fade_weight(channel: float, start: float = FADE_FROM) -> float:
    """How much of the shut-eye image an eye's skin shows at eyelid `channel`: 0 up to
    `start` (FADE_FROM, or `ShutLids`' fade_from; EYEBALL_FADE_FROM for its eyeball),
    rising smoothly (smoothstep) to 1 at 1; non-finite counts as 0."""
    if not np.isfinite(channel):
        return 0.0
    return float(smoothstep((float(channel) - start) / (1.0 - start)))
