"""How open an eye is, from the window kernel's rows and the subject's open-eye levels
(`eyes.EyeOpenness` reads the windows; `_eye_kernels.eye_opening` measures them)."""
from __future__ import annotations

import numpy as np

#: A closed eye's dark band (its lash line and shadow) against the open eye's: the band's
#: height is mapped to openness 0 at BAND_FLOOR times the open level and 1 at the open level.
BAND_FLOOR = 0.5
#: The lid edges give the openness while the band says at least BLEND[1] open, the band
#: below BLEND[0], a mix in between.
BLEND = (0.3, 0.7)
MAX_OPENNESS = 1.8
#: The band's height over the dark width caps the openness only once it falls below this
#: share of its open level: the dark width flips between the iris alone and the whole
#: eye (25 and 31 px on the shaded model, 13 and 30 on cap13) while the eye stays open.
SHAPE_MARGIN = 0.9


def openness(rows: np.ndarray, levels: np.ndarray, shape_cap: bool = True) -> float:
    """How open an eye is (1: this subject's open eye, 0: closed).

    Parameters
    ----------
    rows : (5,) array or sequence of float
        The kernel's measures of one eye window (`_eye_kernels.eye_opening`).
    levels : (3,) array or sequence of float
        This subject's open-eye band height, edge distance and band height over dark
        width (`shape`).
    shape_cap : bool
        Whether the dark region's shape may cap the reading (False where the lid edges
        come from the registered window, `lid_register`).

    Returns
    -------
    The lesser of two readings: the lid edges' distance while the band says the eye
    is open, the band's height as it closes (a mix in between); and the dark region's
    height over its width, once under SHAPE_MARGIN of its open level (a downcast or
    closed lid's crescent is long and low).
    """
    band, edges, shape = measures(rows)
    band_open, edges_open, shape_open = levels
    b = (band - BAND_FLOOR * band_open) / max((1.0 - BAND_FLOOR) * band_open, 1e-6)
    w = min(max((b - BLEND[0]) / (BLEND[1] - BLEND[0]), 0.0), 1.0)
    v = w * edges / max(edges_open, 1e-6) + (1.0 - w) * b
    if shape_cap:
        v = min(v, shape / max(SHAPE_MARGIN * shape_open, 1e-6))
    return min(max(v, 0.0), MAX_OPENNESS)


def measures(rows: np.ndarray) -> tuple[float, float, float]:
    """(band height, edge distance, band height / dark width) from the kernel's rows."""
    top, bottom, up, down, width = rows
    return bottom - top, down - up, (bottom - top) / max(width, 1.0)
