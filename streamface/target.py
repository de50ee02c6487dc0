"""A target identity: a person's personal neutral model, textured with their photo."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from streamface.errors import StreamfaceError
from streamface.io.sources import read_image
from streamface.model.face import FaceModel, load_generic
from streamface.model.fitting import fit_neutral
from streamface.points import POINT_INDEX
from streamface.solve.normalize import DegenerateFrame, normalize_points
from streamface.vision.extract import Extractor, as_bgr
from streamface.vision.shape import Similarity


PARTED_LIPS = 0.03     # inner lip gap (eye distances) from which a photo shows its teeth


@dataclass(frozen=True)
class Target:
    """model: personal neutral model (model units); image: the photo (H, W, 3) RGB;
    to_image: model (x, y up) -> photo pixels; texcoords (N, 2) and part_texcoords."""
    model: FaceModel
    image: np.ndarray
    to_image: Similarity
    texcoords: np.ndarray
    part_texcoords: dict


def eye_similarity(points: np.ndarray) -> Similarity:
    """The similarity taking normalised model units back to the image of these points."""
    r, l = points[POINT_INDEX["eye_r_outer"]], points[POINT_INDEX["eye_l_outer"]]
    v = l - r
    return Similarity(float(np.hypot(*v)), float(np.arctan2(v[1], v[0])), *((r + l) / 2))


def target_from_image(bgr: np.ndarray, name: str = "photo", points: np.ndarray | None = None,
                      zones: str = "exclusive") -> Target:
    """Fit the generic model (with `zones`, see `load_generic`) to a frontal photo's
    face and texture it with the photo.

    points (26, 2): the face's points in the photo, if already known (else extracted)."""
    img = as_bgr(bgr)
    if img is None:
        raise StreamfaceError(f"cannot use {name} as a target: not an image")
    if points is None:
        fp = Extractor(smooth=False).process(img)
        if not fp.found:
            raise StreamfaceError(f"no face found in the target {name}")
        points = fp.points
    try:
        pts = normalize_points(points)
    except DegenerateFrame:
        raise StreamfaceError(f"the target {name}'s eyes could not be located") from None
    model = fit_neutral(load_generic(zones), pts)
    sim = eye_similarity(points)
    h, w = img.shape[:2]
    uv = lambda xy: sim.to_image(xy) / [w, h]   # noqa: E731
    # the eyeballs show the photo's eyes; the mouth cavity shows the photo's teeth where
    # its lips are parted (else it stays dark: the photo's closed lips would show
    # through an opening mouth)
    textured = [n for n in model.parts if n.startswith("eyeball") or (n == "mouth_cavity" and lips_parted(pts))]
    parts = {n: uv(model.parts[n].vertices[:, :2]) for n in textured}
    return Target(model, cv2.cvtColor(img, cv2.COLOR_BGR2RGB), sim, uv(lids_on_margins(model)), parts)


#: How far (share of the eye's opening) the lids' texture is taken beyond the lid rows:
#: the rows sit a little inside the photo's lid margins (where the EAR's points are), and a
#: closing lid that carried the eye's own pixels down showed a slit of iris when shut.
LID_TEXTURE_OUT = (0.25, 0.12)              # upper, lower


def lids_on_margins(model) -> np.ndarray:
    """The model's vertices (N, 2), x and y, with each lid row moved away from its eye's
    centre line by LID_TEXTURE_OUT of the opening there: where the lids' texture is read."""
    xy = model.vertices[:, :2].copy()
    for side in "rl":
        up, low = model.rows[f"lid_upper_{side}"], model.rows[f"lid_lower_{side}"]
        gap = xy[up, 1] - np.interp(xy[up, 0], *zip(*sorted(xy[low].tolist())))
        xy[up[1:-1], 1] += LID_TEXTURE_OUT[0] * gap[1:-1]
        gap_low = np.interp(xy[low, 0], *zip(*sorted(model.vertices[up, :2].tolist()))) - xy[low, 1]
        xy[low[1:-1], 1] -= LID_TEXTURE_OUT[1] * gap_low[1:-1]
    return xy


def lips_parted(points: np.ndarray) -> bool:
    """Whether normalised points (26, 2; eye distance 1, y up) show the lips apart."""
    gap = points[POINT_INDEX["lip_upper_inner"], 1] - points[POINT_INDEX["lip_lower_inner"], 1]
    return bool(np.isfinite(gap) and gap >= PARTED_LIPS)


def load_target(path: str | Path, zones: str = "exclusive") -> Target:
    """A target from a frontal photo: the personal model fitted to its face, textured with it.

    Parameters
    ----------
    path : str or Path
        The photo (any image OpenCV reads).
    zones : str
        "exclusive" or "overlap": the model variant to fit.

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
        raise StreamfaceError(f"cannot read the target photo {path}")
    return target_from_image(img, str(path), zones=zones)


def target_of(photo: Path | None, video: Path | None, zones: str = "exclusive") -> "Target | None":
    """The target of a command's --target PHOTO or --target-video CLIP, or None for
    the generic model."""
    if video is not None:
        return load_target_video(video, zones=zones)
    return load_target(photo, zones) if photo is not None else None


def load_target_video(path: str | Path, seconds: float = 1.0, zones: str = "exclusive") -> Target:
    """A target from a clip: the neutral is the median of the points of its first
    `seconds`, the texture the frame whose points lie nearest to that median."""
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
    return target_from_image(frames[best], str(path), pts[best], zones)
