"""Framing a target photo: the whole photo, or a steady crop to the head and shoulders.

`face` framing crops the photo once, from the target's neutral fitted model, never
per frame, so the view does not move with the expression. The crop is as wide as
`FACE_WIDTH_EYES` outer-eye-corner distances (the outer eye corners then lie 30% of
the frame's width apart), its centre `CENTER_BELOW_EYES` eye distances below the eye
line: in a square frame the hair above, the chin, neck and the top of the shoulders
below; a wide frame (16:9) shows the face from the brows' top to the chin. It keeps
the output's aspect ratio and is shifted, where it would leave the photo, back
inside it (and shrunk to the photo if it is larger than the photo).
"""
from __future__ import annotations

import numpy as np

FACE_WIDTH_EYES = 1.0 / 0.30
CENTER_BELOW_EYES = 0.30


def face_crop(eye_center, eye_distance: float, photo_size: tuple[int, int],
              out_size: tuple[int, int]) -> tuple[float, float, float, float]:
    """The head-and-shoulders crop of a photo.

    Parameters
    ----------
    eye_center : (2,) midpoint of the outer eye corners, photo pixels (x right, y down)
    eye_distance : outer-eye-corner distance, photo pixels
    photo_size : (width, height) of the photo, pixels
    out_size : (width, height) of the output frame (the crop takes its aspect ratio)

    Returns
    -------
    (x0, y0, x1, y1) in photo pixels, x1 - x0 : y1 - y0 = out_size's aspect
    """
    pw, ph = photo_size
    aspect = out_size[0] / out_size[1]
    w = FACE_WIDTH_EYES * eye_distance
    h = w / aspect
    if w > pw:
        w, h = pw, pw / aspect
    if h > ph:
        w, h = ph * aspect, ph
    x0 = float(eye_center[0]) - w / 2
    y0 = float(eye_center[1]) + CENTER_BELOW_EYES * eye_distance - h / 2
    x0 = min(max(x0, 0.0), pw - w)
    y0 = min(max(y0, 0.0), ph - h)
    return x0, y0, x0 + w, y0 + h


def crop_affine(crop, out_size: tuple[int, int], to_photo: np.ndarray | None = None) -> np.ndarray:
    """The 2x3 affine taking photo pixels to output pixels for a crop (x0, y0, x1, y1);
    with `to_photo` (2x3, e.g. model -> photo pixels), that map followed by the crop's."""
    x0, y0, x1, y1 = crop
    sx, sy = out_size[0] / (x1 - x0), out_size[1] / (y1 - y0)
    m = np.array([[sx, 0.0, -sx * x0], [0.0, sy, -sy * y0]])
    if to_photo is None:
        return m
    return np.c_[m[:, :2] @ np.asarray(to_photo)[:, :2], m[:, :2] @ np.asarray(to_photo)[:, 2] + m[:, 2]]


def texture_rect(crop, photo_size: tuple[int, int]) -> tuple[float, float, float, float]:
    """A crop (x0, y0, x1, y1) in photo pixels as texture coordinates (u0, v0, u1, v1) in [0, 1]."""
    pw, ph = photo_size
    x0, y0, x1, y1 = crop
    return x0 / pw, y0 / ph, x1 / pw, y1 / ph
