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
from streamface.vision.shape import Similarity, eye_similarity  # noqa: F401 (re-exported)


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


def target_from_image(bgr: np.ndarray, name: str = "photo", points: np.ndarray | None = None,
                      zones: str = "shared") -> Target:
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
    if "mouth_cavity" in parts:
        parts["mouth_cavity"] = uv(inside_the_lips(model.parts["mouth_cavity"].vertices[:, :2], pts))
    return Target(model, cv2.cvtColor(img, cv2.COLOR_BGR2RGB), sim, uv(model.vertices[:, :2]), parts)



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


def lips_parted(points: np.ndarray) -> bool:
    """Whether normalised points (26, 2; eye distance 1, y up) show the lips apart."""
    gap = points[POINT_INDEX["lip_upper_inner"], 1] - points[POINT_INDEX["lip_lower_inner"], 1]
    return bool(np.isfinite(gap) and gap >= PARTED_LIPS)


def load_target(path: str | Path, zones: str = "shared") -> Target:
    """A target from a frontal photo: the personal model fitted to its face, textured with it.

    Parameters
    ----------
    path : str or Path
        The photo (any image OpenCV reads).
    zones : str
        "shared", "exclusive" or "overlap": the model variant to fit.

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


def target_of(photo: Path | None, video: Path | None, zones: str = "shared") -> "Target | None":
    """The target of a command's --target PHOTO or --target-video CLIP, or None for
    the generic model."""
    if video is not None:
        return load_target_video(video, zones=zones)
    return load_target(photo, zones) if photo is not None else None


def load_target_video(path: str | Path, seconds: float = 1.0, zones: str = "shared") -> Target:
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
