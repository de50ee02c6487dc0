"""Filling a photo's eye opening with skin, for its shut-eye image (`render.closed_lids`).

`cv2.inpaint` fills a region smoothly from its whole border. Over an eye whose brow
sits close above it (obama) the border's top is brow, and the fill came out a flat
brown block hanging from the brow. Here each column of the region is instead a blend
from the lid skin above to the skin below, both taken from a thin band (above: the
pixels no darker than the skin below by SKIN_DROP, so not brow hair or lashes; where a
column has none, the skin below) and smoothed along the eye, plus the fine texture
of the skin below the eye, mirrored upward, so the shut lid is not a flat patch; toward
the eye's corners it fades into the inpainted fill, which meets the skin beside it.
"""
from __future__ import annotations

import cv2
import numpy as np

#: The bands above and below the region its colours come from, eye distances tall.
BAND = 0.04
#: A pixel above the region is lid skin (not brow hair or lashes) if it is at most this
#: much darker (grey levels) than the skin below.
SKIN_DROP = 40.0
#: The colours' smoothing along the eye (Gaussian sigma, eye distances).
ALONG = 0.04
#: Toward the region's sides the fill fades into `cv2.inpaint`'s, which meets the skin
#: beside it: over this far (eye distances).
SIDE_RAMP = 0.06
#: The texture kept: detail finer than this Gaussian sigma (eye distances).
DETAIL = 0.012


def inpaint_radius(eye_px: float) -> int:
    """`cv2.inpaint`'s neighbourhood radius (pixels) for a face `eye_px` pixels between
    the outer eye corners."""
    return max(3, int(round(0.05 * eye_px)))


def _skin_colour(pixels: np.ndarray, gray: np.ndarray, floor: float | None = None) -> np.ndarray:
    """(3,) float: the mean colour of `pixels` (K, 3) at least `floor` in `gray` (K,)
    (default: the lighter half); NaN if there are none."""
    if len(gray) == 0:
        return np.full(3, np.nan, np.float32)
    keep = gray >= (np.median(gray) if floor is None else floor)
    if not keep.any():
        return np.full(3, np.nan, np.float32)
    return pixels[keep].astype(np.float32).mean(axis=0)


def _smooth_along(colours: np.ndarray, sigma: float) -> np.ndarray:
    """(C, 3) colours smoothed along C by a Gaussian of `sigma` samples (NaNs filled from
    their neighbours first)."""
    c = colours.copy()
    for k in range(3):
        bad = ~np.isfinite(c[:, k])
        if bad.all():
            c[:, k] = 0.0
        elif bad.any():
            c[bad, k] = np.interp(np.flatnonzero(bad), np.flatnonzero(~bad), c[~bad, k])
    r = max(1, int(3 * sigma))
    kernel = np.exp(-0.5 * (np.arange(-r, r + 1) / max(sigma, 1e-3)) ** 2)
    kernel /= kernel.sum()
    padded = np.pad(c, ((r, r), (0, 0)), mode="edge")
    return np.stack([np.convolve(padded[:, k], kernel, mode="valid") for k in range(3)], axis=1)


def skin_fill(image: np.ndarray, mask: np.ndarray, eye_px: float, lit: bool = True) -> np.ndarray:
    """The image with `mask`'s pixels filled with skin.

    Parameters
    ----------
    image : (H, W, 3) uint8
        The photo (any channel order).
    mask : (H, W) uint8 or bool
        The region to fill (nonzero inside), e.g. `closed_lids.eye_mask`.
    eye_px : float
        The face's outer-eye-corner distance, pixels (sets the bands and smoothing).
    lit : bool
        The fill's top colour no darker than the skin below it: a shut lid bulges over
        the eyeball and catches the light, where the skin above the eye (a shaded
        socket) is darker (the observer read sbia1a's shut right eye, filled from the
        dark socket, as half open). False: the lid skin above, as before.

    Returns
    -------
    (H, W, 3) uint8: outside the mask the image unchanged.
    """
    inside = np.asarray(mask) > 0
    cols = np.flatnonzero(inside.any(axis=0))
    out = image.copy()
    if cols.size == 0:
        return out
    h = image.shape[0]
    band = max(3, int(round(BAND * eye_px)))
    gray = cv2.cvtColor(np.ascontiguousarray(image), cv2.COLOR_RGB2GRAY)
    spans, above, below = [], [], []
    for x in cols:
        ys = np.flatnonzero(inside[:, x])
        top, bot = ys[0], ys[-1]
        a, b = slice(max(top - band, 0), top), slice(bot + 1, min(bot + 1 + band, h))
        spans.append(ys)
        below.append(_skin_colour(image[b, x], gray[b, x]))
        floor = np.median(gray[b, x]) - SKIN_DROP if bot + 1 < h else 0.0
        above.append(_skin_colour(image[a, x], gray[a, x], floor))
    above, below = np.array(above), np.array(below)
    no_skin = ~np.isfinite(above).all(axis=1)
    above[no_skin] = below[no_skin]
    if lit:             # a shut lid bulges over the eyeball: no darker than the skin below
        above = np.where((below.sum(axis=1) > above.sum(axis=1))[:, None], below, above)
    sigma = ALONG * eye_px
    above, below = _smooth_along(above, sigma), _smooth_along(below, sigma)
    img = image.astype(np.float32)
    detail = img - cv2.GaussianBlur(img, (0, 0), max(1.0, DETAIL * eye_px))
    filled = img.copy()
    for x, ys, ca, cb in zip(cols, spans, above, below):
        t = ((ys - ys[0]) / max(ys[-1] - ys[0], 1))[:, None]        # 0 at the top, 1 at the bottom
        mirrored = np.clip(2 * ys[-1] + 1 - ys, 0, h - 1)            # the skin below, upside down
        filled[ys, x] = (1.0 - t) * ca + t * cb + detail[mirrored, x]
    edge = cv2.inpaint(np.ascontiguousarray(image), inside.astype(np.uint8) * 255,
                       inpaint_radius(eye_px), cv2.INPAINT_TELEA).astype(np.float32)
    alpha = _from_the_sides(inside, max(2.0, SIDE_RAMP * eye_px))[..., None]
    blended = edge + alpha * (filled - edge)
    out[inside] = np.clip(blended[inside], 0, 255).astype(np.uint8)
    return out


def _from_the_sides(inside: np.ndarray, ramp: float) -> np.ndarray:
    """(H, W) float in [0, 1]: each inside pixel's distance (pixels) to its row's run's
    nearer end, over `ramp`, clipped; 0 outside."""
    alpha = np.zeros(inside.shape, np.float32)
    for y in np.flatnonzero(inside.any(axis=1)):
        xs = np.flatnonzero(inside[y])
        starts = np.r_[0, np.flatnonzero(np.diff(xs) > 1) + 1]
        ends = np.r_[starts[1:] - 1, len(xs) - 1]
        for a, b in zip(starts, ends):
            run = xs[a:b + 1]
            alpha[y, run] = np.minimum(run - run[0] + 1, run[-1] - run + 1) / ramp
    return np.minimum(alpha, 1.0)
