"""The named feature-point set shared by the face model, the extractor and every CSV.

26 points, named by the SUBJECT's side (in a frontal, non-mirrored image the
subject's right eye is on the image's left). The six points of each eye are the
p1..p6 of the Soukupova-Cech eye aspect ratio: corner, two upper-lid points,
corner, two lower-lid points. Brow points lie on the brow's centre line.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

POINT_NAMES: tuple[str, ...] = (
    "brow_r_inner", "brow_r_mid", "brow_r_outer",
    "brow_l_inner", "brow_l_mid", "brow_l_outer",
    "eye_r_outer", "eye_r_upper_outer", "eye_r_upper_inner",
    "eye_r_inner", "eye_r_lower_inner", "eye_r_lower_outer",
    "eye_l_outer", "eye_l_upper_outer", "eye_l_upper_inner",
    "eye_l_inner", "eye_l_lower_inner", "eye_l_lower_outer",
    "nostril_r", "nostril_l",
    "mouth_r_corner", "mouth_l_corner",
    "lip_upper_outer", "lip_lower_outer", "lip_upper_inner", "lip_lower_inner",
)
N_POINTS = len(POINT_NAMES)
POINT_INDEX: dict[str, int] = {name: i for i, name in enumerate(POINT_NAMES)}

#: The EAR points p1..p6 of each eye, as indices into POINT_NAMES.
EYE_R = tuple(POINT_INDEX[f"eye_r_{s}"] for s in
              ("outer", "upper_outer", "upper_inner", "inner", "lower_inner", "lower_outer"))
EYE_L = tuple(POINT_INDEX[f"eye_l_{s}"] for s in
              ("outer", "upper_outer", "upper_inner", "inner", "lower_inner", "lower_outer"))

EYES = np.array([EYE_R, EYE_L])                 # (2, 6) each eye's six EAR points, right then left

#: Parts of the face, for per-part error reports.
PARTS: dict[str, tuple[int, ...]] = {
    "brows": tuple(range(0, 6)),
    "eyes": EYE_R + EYE_L,
    "nose": (POINT_INDEX["nostril_r"], POINT_INDEX["nostril_l"]),
    "mouth": tuple(range(20, 26)),
}


def mirror_name(name: str) -> str:
    """The name of the same point on the other side (midline points map to themselves)."""
    for a, b in (("_r_", "_l_"), ("_l_", "_r_")):
        if a in name:
            return name.replace(a, b)
    for a, b in (("_r", "_l"), ("_l", "_r")):
        if name.endswith(a):
            return name[: -len(a)] + b
    return name


def csv_columns() -> list[str]:
    """`<name>_x, <name>_y` for the 26 names in order."""
    return [f"{n}_{axis}" for n in POINT_NAMES for axis in ("x", "y")]




@dataclass(frozen=True)
class FacePoints:
    """The extractor's output for one frame.

    Attributes
    ----------
    points : ndarray, shape (26, 2), float64
        Pixels (x right, y down) in `POINT_NAMES` order; NaN where not found.
    confidence : ndarray, shape (26,)
        In [0, 1].
    found : bool
        A face was tracked in this frame.
    ear : ndarray, shape (2,)
        Eye aspect ratio [subject's right, left]; NaN if not measured.
    unfiltered : ndarray, shape (26, 2), or None
        The points as measured, before the extractor's temporal filter (pixels; the
        head pose is solved from them, see `streamface.temporal.head_motion`); None:
        `points` are unfiltered.
    """
    points: np.ndarray
    confidence: np.ndarray
    found: bool
    ear: np.ndarray
    unfiltered: np.ndarray | None = None

    @property
    def measured(self) -> np.ndarray:
        """(26, 2) pixels: the points before the temporal filter (`unfiltered`, else `points`)."""
        return self.points if self.unfiltered is None else self.unfiltered

    @staticmethod
    def missing() -> "FacePoints":
        """The points of a frame without a face: NaN points and EARs, zero confidence."""
        return FacePoints(np.full((N_POINTS, 2), np.nan), np.zeros(N_POINTS), False, np.full(2, np.nan))


def eye_aspect_ratio(points: np.ndarray) -> np.ndarray:
    """EAR = (|p2 - p6| + |p3 - p5|) / (2 |p1 - p4|) per eye (Soukupova & Cech 2016).

    Parameters
    ----------
    points : ndarray, shape (26, 2)
        The feature points, any units.

    Returns
    -------
    ndarray, shape (2,)
        [right, left]; NaN where a point is missing or the corners coincide.
    """
    p = np.asarray(points, float)[EYES]                          # (2, 6, 2)
    d = np.hypot(*(p[:, [1, 2, 0]] - p[:, [5, 4, 3]]).transpose(2, 0, 1))   # (2, 3)
    with np.errstate(invalid="ignore", divide="ignore"):
        ear = (d[:, 0] + d[:, 1]) / (2.0 * d[:, 2])
    return np.where(np.isfinite(p).all(axis=(1, 2)) & (d[:, 2] > 1e-9), ear, np.nan)
