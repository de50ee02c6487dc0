"""The feature points a photo target is fitted to: extracted, then parts looked for again."""
from __future__ import annotations

import numpy as np

from streamface.errors import StreamfaceError
from streamface.points import POINT_INDEX
from streamface.solve.normalize import DegenerateFrame, normalize_points
from streamface.vision.extract import Extractor
from streamface.vision.photo_brows import photo_brows
from streamface.vision.photo_eyes import photo_eye_corners

PARTED_LIPS = 0.03     # inner lip gap (eye distances) from which a photo shows its teeth
#: Where a photo with closed lips has its mouth's corners (`target_from_image`'s
#: closed_corners): "line", the dark line's ends between the lips (`vision.mouth`'s
#: "line" cue); "colour", the lips' colour's, as a smile with teeth keeps (the way
#: before). By the colour, franck_neutral.png's corners lay 0.043 eye distances out
#: beyond both of MediaPipe's, at the ends of the crease past his lips, and moving them
#: moved the photo's visible corners about 0.7 as far (`benchmarks/fidelity.py`,
#: franck-self's corner lift slope 0.55; docs/fidelity.md, session 15).
CLOSED_LIP_CORNERS = "line"
CLOSED_CORNERS = ("line", "colour")
#: Where a photo target's eye corners sit (`target_from_image`'s eye_corners): "blob", the
#: extractor's (the ends of the eye's dark blob in the finders' patch: obama.jpg's 2.5-5.0 px
#: below MediaPipe's); "valley", a corner that has slid down to its lower lid raised to where
#: the photo's lids meet just inward of it, at the photo's own resolution (`vision.photo_eyes`:
#: obama's within 0.6 px of MediaPipe's). Off: the observer reads cap13 -> obama's right eye
#: better (r 0.743 -> 0.772) and its left worse (0.775 -> 0.757), franck-self's brows
#: 0.01 worse (docs/extraction.md, "The photo target's eye corners", session 16).
EYE_CORNERS = "blob"
EYE_CORNER_WAYS = ("valley", "blob")


def photo_points(img: np.ndarray, name: str = "photo", points: np.ndarray | None = None,
                 closed_corners: str = CLOSED_LIP_CORNERS, fringe_brows: bool = True,
                 eye_corners: str = EYE_CORNERS) -> np.ndarray:
    """The feature points (26, 2), photo pixels, a target is fitted to: `points` if given,
    else extracted from the photo img (H, W, 3) BGR; then its brows (fringe_brows,
    `photo_brows`) and eye corners (eye_corners "valley", `photo_eye_corners`) looked for
    again. closed_corners, fringe_brows, eye_corners: as `target_from_image`'s."""
    if points is None:
        # a photo's corners by the lips' colour first (with the wedges of a smile with
        # teeth), as its fit was measured; a clip's frames take the dark line's first.
        # Its brows as the finder's darkest bands, photo_brows then judges them (the
        # finder's own fringe check left the astronaut's left brow 0.07-0.11 eye
        # distances above MediaPipe's, photo_brows after the plain finder within 0.05)
        options = dict(smooth=False, fringe_brows=False, parted_corners="wedge", upper_lip="colour",
                       teeth_opening=False, subpixel_lips=False, line_inside=False, line_follow=False,
                       line_local_end=False, open_corner_gain=None, settle_acquisition=False,
                       closed_valley=None, open_colour=False, lash_trace=False,
                       eye_below_brow=False)
        fp = Extractor(mouth_corners="colour", **options).process(img)
        if not fp.found:
            raise StreamfaceError(f"no face found in the target {name}")
        points = fp.points
        if closed_corners == "line":
            points = closed_lip_corners(points, Extractor(mouth_corners="line", **options).process(img))
    try:
        if fringe_brows:
            points = photo_brows(img, points)
        if eye_corners == "valley":
            points = photo_eye_corners(img, points)
    except DegenerateFrame:
        raise StreamfaceError(f"the target {name}'s eyes could not be located") from None
    return points


def closed_lip_corners(points: np.ndarray, line) -> np.ndarray:
    """points (26, 2) of a photo (pixels), with the two mouth corners of `line` (the
    `FramePoints` of the "line" cue) where both photo and line show the lips closed and
    line found both corners; else points unchanged (a copy either way)."""
    out = np.array(points, float, copy=True)
    corners = [POINT_INDEX["mouth_r_corner"], POINT_INDEX["mouth_l_corner"]]
    if not line.found or not np.isfinite(line.points[corners]).all():
        return out
    try:
        closed = not lips_parted(normalize_points(out)) and not lips_parted(normalize_points(line.points))
    except DegenerateFrame:
        return out
    if closed:
        out[corners] = line.points[corners]
    return out


def lips_parted(points: np.ndarray) -> bool:
    """Whether normalised points (26, 2; eye distance 1, y up) show the lips apart."""
    gap = points[POINT_INDEX["lip_upper_inner"], 1] - points[POINT_INDEX["lip_lower_inner"], 1]
    return bool(np.isfinite(gap) and gap >= PARTED_LIPS)
