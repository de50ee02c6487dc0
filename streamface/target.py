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


def target_from_image(bgr: np.ndarray, name: str = "photo") -> Target:
    """Extract the face of a frontal photo, fit the generic model to it, texture it."""
    img = as_bgr(bgr)
    if img is None:
        raise StreamfaceError(f"cannot use {name} as a target: not an image")
    fp = Extractor(smooth=False).process(img)
    if not fp.found:
        raise StreamfaceError(f"no face found in the target {name}")
    try:
        pts = normalize_points(fp.points)
    except DegenerateFrame:
        raise StreamfaceError(f"the target {name}'s eyes could not be located") from None
    model = fit_neutral(load_generic(), pts)
    sim = eye_similarity(fp.points)
    h, w = img.shape[:2]
    uv = lambda xy: sim.to_image(xy) / [w, h]   # noqa: E731
    parts = {n: uv(p.vertices[:, :2]) for n, p in model.parts.items() if n.startswith("eyeball")}
    return Target(model, cv2.cvtColor(img, cv2.COLOR_BGR2RGB), sim, uv(model.vertices[:, :2]), parts)


def load_target(path: str | Path) -> Target:
    path = Path(path)
    if not path.is_file():
        raise StreamfaceError(f"no such target photo: {path}")
    img = read_image(path)
    if img is None:
        raise StreamfaceError(f"cannot read the target photo {path}")
    return target_from_image(img, str(path))
