"""A target identity: a person's personal neutral model, textured with their photo."""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import cv2
import numpy as np

from streamface.errors import StreamfaceError
from streamface.io.sources import read_image
from streamface.model.face import FaceModel, load_generic
from streamface.model.chin import with_chin
from streamface.model.fitting import fit_neutral
from streamface.model.mouth_inside import INCISAL_DISPLAY, drawn_teeth, inside_colours
from streamface.model.teeth import LOWER_TEETH, TeethBands, teeth_bands
from streamface.points import POINT_INDEX
from streamface.solve.normalize import DegenerateFrame, normalize_points
from streamface.vision.extract import Extractor, as_bgr
from streamface.vision.photo_mouth import photo_inner_lips
from streamface.vision.shape import Similarity, eye_similarity  # noqa: F401 (re-exported)
from streamface.target_points import (CLOSED_CORNERS, CLOSED_LIP_CORNERS, EYE_CORNER_WAYS, EYE_CORNERS,  # noqa: F401
                                      PARTED_LIPS, closed_lip_corners, lips_parted, photo_points)


#: How a photo target's open mouth is drawn: "teeth" (its inner lips fitted along the
#: mouth, `vision.photo_mouth`; its opening in two bands hanging from the lips and a
#: band of lower teeth rising behind the lower lip in the mouth's middle, `model.teeth`, over the cavity bowl
#: coloured as a mouth's inside, `model.mouth_inside`, which follows the corners,
#: `render.cavity`), "lit-upper-teeth" (that without the lower teeth: the lit inside reaches
#: down to the lower lip, as the shared clips' open mouths show it; the observer reads the
#: astronaut's corners' lift much better and obama.jpg's worse, docs/fidelity.md, session
#: 13), "drawn-teeth" (as "teeth", and where the photo's lips are closed a head's upper
#: teeth drawn behind them: a laugh shows teeth, but the observer reads the corners' lift
#: and the width less, docs/fidelity.md, session 12), "photo-teeth" (the photo's teeth
#: only, over the dark bowl, as before), "upper-teeth" (that without the lower teeth: the
#: dark inside reaches from the upper teeth down to the lip) or "squeezed" (the earlier
#: way: the inner lips fitted at the midline only, the photo's opening squeezed onto the
#: static bowl, `inside_the_lips`).
MOUTH_MODES = ("teeth", "lit-upper-teeth", "drawn-teeth", "photo-teeth", "upper-teeth", "squeezed")
#: The modes whose cavity is lit as a mouth's inside (`model.mouth_inside`).
LIT_INSIDE = ("teeth", "lit-upper-teeth", "drawn-teeth")
#: The modes drawn without the band of lower teeth behind the lower lip.
WITHOUT_LOWER_TEETH = ("upper-teeth", "lit-upper-teeth")


def lower_teeth_share(mouth: str) -> float:
    """The band of lower teeth's height (`model.teeth.teeth_bands`' lower_teeth) a mouth mode draws."""
    return 0.0 if mouth in WITHOUT_LOWER_TEETH else LOWER_TEETH


@dataclass(frozen=True)
class Target:
    """model: personal neutral model (model units); image: the photo (H, W, 3) RGB;
    to_image: model (x, y up) -> photo pixels; texcoords (N, 2) and part_texcoords;
    teeth: the photo's opening as bands hanging from the lips (`streamface.model.teeth`;
    also `model.parts["teeth"]`), None where the photo's lips are closed; there, in the
    "drawn-teeth" mouth mode, `model.parts["drawn_teeth"]` holds a head's upper teeth
    (`streamface.model.mouth_inside`)."""
    model: FaceModel
    image: np.ndarray
    to_image: Similarity
    texcoords: np.ndarray
    part_texcoords: dict
    teeth: TeethBands | None = None
    mouth: str = "squeezed"


def target_from_image(bgr: np.ndarray, name: str = "photo", points: np.ndarray | None = None,
                      zones: str = "shared", mouth: str = "teeth", fringe_brows: bool = True,
                      chin: bool = True, lower_teeth_taper: float | None = None,
                      tongue_at: str | None = None, closed_corners: str | None = None,
                      upper_teeth_hold: float | None = None, eye_corners: str | None = None) -> Target:
    """Fit the generic model (with `zones`, see `load_generic`) to a frontal photo's
    face and texture it with the photo.

    points (26, 2): the face's points in the photo, if already known (else extracted);
    mouth: one of `MOUTH_MODES`; fringe_brows: brow points found on the edge of a
    fringe of hair are looked for again below it (`vision.photo_brows`; False: as
    the extractor found them); chin: the face below the lower lip kept at least as deep
    as the generic face's (`with_chin`; False: as the fit leaves it); lower_teeth_taper:
    `model.teeth.teeth_bands`' taper (None: `LOWER_TEETH_TAPER`; 0: the way before); tongue_at:
    where the lit inside's tongue lies (`model.mouth_inside.TONGUE_AT`; None: that; "bowl":
    the way before); closed_corners: where extracted closed lips' corners are taken from
    (`CLOSED_CORNERS`; None: `CLOSED_LIP_CORNERS`; "colour": the way before); upper_teeth_hold:
    `teeth_bands`' upper_hold (None: `UPPER_TEETH_HOLD`; 0: the upper teeth rise with the upper
    lip, the way before); eye_corners: where the eye corners' heights are taken from
    (`EYE_CORNER_WAYS`; None: `EYE_CORNERS`, "blob", the extractor's; "valley": raised to where
    the photo's lids meet, `vision.photo_eyes`)."""
    eye_corners = EYE_CORNERS if eye_corners is None else eye_corners
    if eye_corners not in EYE_CORNER_WAYS:
        raise ValueError(f"eye_corners must be one of {', '.join(EYE_CORNER_WAYS)}, got {eye_corners!r}")
    closed_corners = CLOSED_LIP_CORNERS if closed_corners is None else closed_corners
    if closed_corners not in CLOSED_CORNERS:
        raise ValueError(f"closed_corners must be one of {', '.join(CLOSED_CORNERS)}, got {closed_corners!r}")
    if mouth not in MOUTH_MODES:
        raise ValueError(f"mouth must be one of {', '.join(MOUTH_MODES)}, got {mouth!r}")
    img = as_bgr(bgr)
    if img is None:
        raise StreamfaceError(f"cannot use {name} as a target: not an image")
    points = photo_points(img, name, points, closed_corners, fringe_brows, eye_corners)
    try:
        pts = normalize_points(points)
    except DegenerateFrame:
        raise StreamfaceError(f"the target {name}'s eyes could not be located") from None
    model = fit_neutral(load_generic(zones), pts)
    if chin:
        model = with_chin(model)
    sim = eye_similarity(points)
    h, w = img.shape[:2]
    uv = lambda xy: sim.to_image(xy) / [w, h]   # noqa: E731
    # the eyeballs show the photo's eyes; the mouth cavity shows the photo's teeth where
    # its lips are parted (else it stays dark: the photo's closed lips would show
    # through an opening mouth)
    textured = [n for n in model.parts if n.startswith("eyeball") or (n == "mouth_cavity" and lips_parted(pts))]
    parts = {n: uv(model.parts[n].vertices[:, :2]) for n in textured}
    teeth = None
    if "mouth_cavity" in parts and mouth != "squeezed":
        model = _with_photo_inner_lips(img, sim, pts, model)
        teeth = teeth_bands(model, opening_split(cv2.cvtColor(img, cv2.COLOR_BGR2GRAY), sim, model),
                            lower_teeth=lower_teeth_share(mouth), taper=lower_teeth_taper, upper_hold=upper_teeth_hold)
        model = replace(model, parts={**model.parts, "teeth": teeth.part})
        parts = {n: uv(model.parts[n].vertices[:, :2]) for n in textured if n != "mouth_cavity"}
        parts["teeth"] = uv(teeth.texture_xy)
    elif "mouth_cavity" in parts:
        parts["mouth_cavity"] = uv(inside_the_lips(model.parts["mouth_cavity"].vertices[:, :2], pts))
    model = ordered_lip_rows(model)
    if mouth in LIT_INSIDE and "mouth_cavity" in model.parts:
        model = _with_drawn_inside(img, sim, model, drawn=teeth is None and mouth == "drawn-teeth", tongue_at=tongue_at)
    return Target(model, cv2.cvtColor(img, cv2.COLOR_BGR2RGB), sim, uv(model.vertices[:, :2]), parts, teeth,
                  mouth)


def _photo_colour(img: np.ndarray, sim: Similarity, xy: np.ndarray) -> np.ndarray:
    """The photo's median colour (3,), RGB in [0, 1], at model points xy (K, 2)."""
    rows, cols = _pixels_at(sim, xy, img.shape)
    if not len(rows):
        return np.full(3, 0.5)
    return np.median(img[rows, cols, ::-1].astype(float) / 255.0, axis=0)


def _with_drawn_inside(img: np.ndarray, sim: Similarity, model: FaceModel, drawn: bool,
                       tongue_at: str | None = None) -> FaceModel:
    """The model with its cavity bowl coloured as a mouth's inside, in the photo's lip
    colour, its tongue where `tongue_at` says (`inside_colours`' at), and (drawn) a head's
    upper teeth behind its mouth, their biting edge `INCISAL_DISPLAY` below the upper inner
    lip (`model.mouth_inside`)."""
    v = model.vertices
    lips = np.concatenate([model.rows[f"lip_{s}_mid"][1:-1] for s in ("upper", "lower")])
    cavity = model.parts["mouth_cavity"]
    colours = inside_colours(cavity, _photo_colour(img, sim, v[lips, :2]), v[model.rows["lip_lower_inner"], :2],
                             at=tongue_at)
    parts = {**model.parts, "mouth_cavity": replace(cavity, colors=colours)}
    if drawn:
        parts["drawn_teeth"] = drawn_teeth(model, v[model.rows["lip_upper_inner"], 1] - INCISAL_DISPLAY)
    return replace(model, parts=parts)


def _pixels_at(sim: Similarity, xy: np.ndarray, shape: tuple) -> tuple[np.ndarray, np.ndarray]:
    """(rows, cols) of the photo's pixels at model points xy (K, 2), those inside the photo."""
    px = np.round(sim.to_image(xy)).astype(int)
    ok = (px[:, 0] >= 0) & (px[:, 0] < shape[1]) & (px[:, 1] >= 0) & (px[:, 1] < shape[0])
    return px[ok, 1], px[ok, 0]


def _with_photo_inner_lips(img: np.ndarray, sim: Similarity, pts: np.ndarray, model: FaceModel) -> FaceModel:
    """A fitted model with its inner lip rows where the photo shows its inner lips
    (`photo_inner_lips`) and the lips' middle rows moved half as far, each inner row
    kept 0.005 inside its middle row; the outer rows, the feature points and the rest
    of the face stay (the lips are these six rows)."""
    v = model.vertices.copy()
    up, lo = (np.asarray(model.rows[n]) for n in ("lip_upper_inner", "lip_lower_inner"))
    heights = photo_inner_lips(img, sim, pts, v[up, :2], v[lo, :2])
    for k, (side, sign) in enumerate((("upper", 1.0), ("lower", -1.0))):
        inner, middle = np.asarray(model.rows[f"lip_{side}_inner"]), np.asarray(model.rows[f"lip_{side}_mid"])
        # the middle row moves half as far: the inner one stays inside it while
        # h <= 2 mid - inner (upper; mirrored for the lower), less a margin
        bound = 2.0 * v[middle, 1] - v[inner, 1] - sign * 0.01
        h = np.minimum(heights[:, k], bound) if sign > 0 else np.maximum(heights[:, k], bound)
        heights[1:-1, k] = h[1:-1]
        moved = heights[:, k] - v[inner, 1]
        v[middle[1:-1], 1] += 0.5 * moved[1:-1]           # the rows' ends are the corners
        v[inner[1:-1], 1] = heights[1:-1, k]
    return replace(model, vertices=v)


#: The share of a lip's height (inner row to outer row, per column) its middle row keeps
#: from each of the two in `ordered_lip_rows`.
MID_ROW_MARGIN = 0.25


def ordered_lip_rows(model: FaceModel) -> FaceModel:
    """The model with each lip's middle row between its inner and outer rows, column by column.

    The fit bends the generic lip rows through the named lip points; where a photo's
    lip is thin (the astronaut's upper lip over her teeth, 0.011 eye distances at the
    middle) the middle row passed its outer row there (and the lower lip's middle
    row its outer one): 10 of her skin triangles lay folded at rest, and the folds
    grew as the mouth moved (the drawn lips showed dark specks). Each middle-row
    vertex (not the corners) is held within the band from
    `MID_ROW_MARGIN` of the lip's height above its inner row to as much below its
    outer row (at the middle of the two where they cross). At rest the photo looks
    the same: each vertex still shows the photo where it lies."""
    v = model.vertices.copy()
    for side in ("upper", "lower"):
        inner, mid, outer = (np.asarray(model.rows[f"lip_{side}_{k}"])[1:-1] for k in ("inner", "mid", "outer"))
        a, b = v[inner, 1], v[outer, 1]
        lo = np.minimum(a, b) + MID_ROW_MARGIN * np.abs(b - a)
        hi = np.maximum(a, b) - MID_ROW_MARGIN * np.abs(b - a)
        v[mid, 1] = np.clip(v[mid, 1], lo, hi)
    return replace(model, vertices=v)


#: Where the photo's opening is cut between the bands that hang from the upper and the
#: lower lip: the darkest row of each column in the lower part of the opening (this span
#: of the way down: the gap under the upper teeth; the upper lip's shadowed edge above
#: the teeth is darker still, and cut there the upper teeth went down with the lower
#: lip), and where no row there is this much darker than the column's median (gray
#: levels), the lower lip (the teeth all stay with the upper lip).
SPLIT_SPAN, SPLIT_CONTRAST = (0.4, 1.0), 20.0


def opening_split(gray: np.ndarray, sim: Similarity, model: FaceModel, samples: int = 32) -> np.ndarray:
    """Per column of the model's inner lip rows, where the photo's opening is darkest
    between them: the share (C,) of the way from the upper inner lip to the lower.

    gray: the photo (H, W) uint8; sim: model -> photo pixels; samples: rows per column."""
    up = model.vertices[model.rows["lip_upper_inner"], :2]
    lo = model.vertices[model.rows["lip_lower_inner"], :2]
    t = np.linspace(0.0, 1.0, samples)
    xy = up[:, None] + t[None, :, None] * (lo - up)[:, None]                # (C, S, 2) model units
    px = sim.to_image(xy.reshape(-1, 2)).astype(np.float32).reshape(len(up), samples, 2)
    lum = cv2.remap(cv2.GaussianBlur(gray, (3, 3), 0).astype(np.float32), px[..., 0], px[..., 1],
                    cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    span = (t >= SPLIT_SPAN[0]) & (t <= SPLIT_SPAN[1])
    k = np.flatnonzero(span)[np.argmin(lum[:, span], axis=1)]
    dark = lum[np.arange(len(up)), k]
    split = np.where(np.median(lum[:, span], axis=1) - dark >= SPLIT_CONTRAST, t[k], 1.0)
    padded = np.r_[split[:1], split, split[-1:]]                             # a 3-column median
    return np.median(np.stack([padded[:-2], padded[1:-1], padded[2:]]), axis=0)



def inside_the_lips(xy: np.ndarray, points: np.ndarray, share: float = 0.8) -> np.ndarray:
    """Where the mouth cavity's vertices (K, 2) look up the photo: squeezed vertically
    into the photo's own opening between the inner lips (`share` of its height, about
    its middle), so an opening wider than the photo's shows the photo's teeth and
    inside stretched, not its lips again (the observer then saw the lips hardly part).
    points: the photo's normalised points (26, 2)."""
    up, lo = points[POINT_INDEX["lip_upper_inner"], 1], points[POINT_INDEX["lip_lower_inner"], 1]
    y0, y1 = float(xy[:, 1].min()), float(xy[:, 1].max())
    t = (xy[:, 1] - y0) / max(y1 - y0, 1e-9)                  # 0 at the cavity's bottom, 1 at its top
    mid, half = 0.5 * (up + lo), 0.5 * share * (up - lo)
    # toward the corners the photo's opening narrows to its corners (a smile's curve up):
    # the band follows it, so the corners show the photo's dark corners, not its teeth
    r, l = points[POINT_INDEX["mouth_r_corner"]], points[POINT_INDEX["mouth_l_corner"]]
    reach = 0.5 * abs(l[0] - r[0])
    if np.isfinite(reach) and reach > 1e-6 and np.isfinite(r[1] + l[1]):     # corners known
        toward = np.clip(np.abs(xy[:, 0] - 0.5 * (r[0] + l[0])) / reach, 0.0, 1.0)
        mid = mid + (0.5 * (r[1] + l[1]) - mid) * toward
        half = half * (1.0 - toward)
    return np.c_[xy[:, 0], mid - half + 2 * half * t]


def load_target(path: str | Path, zones: str = "shared", mouth: str = "teeth",
                lower_teeth_taper: float | None = None, tongue_at: str | None = None,
                closed_corners: str | None = None, upper_teeth_hold: float | None = None,
                eye_corners: str | None = None) -> Target:
    """A target from a frontal photo: the personal model fitted to its face, textured with it.

    Parameters
    ----------
    path : str or Path
        The photo (any image OpenCV reads).
    zones : str
        "shared", "exclusive" or "overlap": the model variant to fit.
    mouth : str
        How its open mouth is drawn, one of `MOUTH_MODES`.
    lower_teeth_taper : float or None
        How the lower teeth's lag tapers toward the corners (`model.teeth.LOWER_TEETH_TAPER`;
        None: that; 0: the same lag across, the way before).
    tongue_at : str or None
        Where the lit inside's tongue lies, one of `model.mouth_inside.TONGUE_PLACES`
        ("opening": under the rest lower lip; "bowl": the bowl's bottom, the way before;
        None: `TONGUE_AT`).
    closed_corners : str or None
        Where closed lips' corners are taken from, one of `CLOSED_CORNERS` ("line": the
        dark line's ends; "colour": the lips' colour's, the way before; None:
        `CLOSED_LIP_CORNERS`).
    upper_teeth_hold : float or None
        How far the upper lip rises before the upper teeth's biting edge follows it
        (`model.teeth.UPPER_TEETH_HOLD`; None: that; 0: all the way, the way before).
    eye_corners : str or None
        Where the eye corners' heights are taken from, one of `EYE_CORNER_WAYS` ("valley": a
        corner slid down to its lower lid raised to where the photo's lids meet just inward of
        it, `vision.photo_eyes`; "blob": the extractor's; None: `EYE_CORNERS`, blob).

    Returns
    -------
    Target

    Raises
    ------
    StreamfaceError
        The file is missing or unreadable, or shows no face (one line).
    """
    path = Path(path)
    if not path.is_file():
        raise StreamfaceError(f"no such target photo: {path}")
    img = read_image(path)
    if img is None:
        cap = cv2.VideoCapture(str(path))
        hint = " (a video: a clip as the target is --target-video CLIP)" if cap.read()[0] else ""
        cap.release()
        raise StreamfaceError(f"cannot read the target photo {path}{hint}")
    return target_from_image(img, str(path), zones=zones, mouth=mouth, lower_teeth_taper=lower_teeth_taper,
                             tongue_at=tongue_at, closed_corners=closed_corners,
                             upper_teeth_hold=upper_teeth_hold, eye_corners=eye_corners)


def target_of(photo: Path | None, video: Path | None, zones: str = "shared", mouth: str = "teeth"
              ) -> "Target | None":
    """The target of a command's --target PHOTO or --target-video CLIP, or None for
    the generic model; mouth: one of `MOUTH_MODES`."""
    if video is not None:
        return load_target_video(video, zones=zones, mouth=mouth)
    return load_target(photo, zones, mouth) if photo is not None else None


def load_target_video(path: str | Path, seconds: float = 1.0, zones: str = "shared", mouth: str = "teeth"
                      ) -> Target:
    """A target from a clip: the neutral is the median of the points of its first
    `seconds`, the texture the frame whose points lie nearest to that median; mouth:
    one of `MOUTH_MODES`."""
    from streamface.io.sources import open_source

    ex = Extractor()
    frames, points = [], []
    with open_source(str(path)) as src:
        n = max(1, round(seconds * src.fps))
        for frame in src:
            fp = ex.process(frame.image, frame.time_s)
            if fp.found:
                frames.append(frame.image)
                points.append(fp.points)
            if frame.index + 1 >= n:
                break
    if not points:
        raise StreamfaceError(f"no face found in the first {seconds:g} s of the target video {path}")
    pts = np.array(points)
    neutral = np.median(pts, axis=0)
    best = int(np.argmin(np.nanmean(np.linalg.norm(pts - neutral, axis=2), axis=1)))
    return target_from_image(frames[best], str(path), pts[best], zones, mouth)
