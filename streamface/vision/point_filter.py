"""The extractor's output filter: the 26 points' One Euro filter, with each lid pair's raw
gap and the inner lips' own low-passed gap kept about the pairs' filtered middles.

    f = PointFilter()                    # streamface's cutoffs; see `extract.Extractor`
    pts = f(raw, t, scale)               # raw (26, 2) image pixels, t seconds, scale pixels per eye distance
"""
from __future__ import annotations

import numpy as np

from streamface.points import N_POINTS, POINT_INDEX
from streamface.temporal.low_pass import PairLowPass
from streamface.temporal.one_euro import OneEuro
from streamface.vision._track_kernels import lid_gaps

SMOOTH_MIN_CUTOFF, SMOOTH_BETA = 1.0, 2.0   # chosen on the accuracy benchmark: jitter, NME, blinks
#: The inner lips' gap (upper minus lower inner lip, both coordinates) low-passed on its own at this
#: cutoff (Hz) about the pair's filtered middle, as the lids keep their raw gaps: the points' filter
#: (1 Hz at rest) blunted speech. Stage (a) mouth open r / slope (`accuracy_extract.py`), the gap
#: filtered with the points -> at 4 Hz: swiz3n 0.74 / 0.52 -> 0.83 / 0.62, lwbsza 0.75 -> 0.86, pwij3p
#: 0.79 -> 0.89, sbwe5n 0.78 -> 0.92; raw (inf) franck 0.89 -> 0.87, at 4 Hz 0.89 (docs/extraction.md).
LIP_GAP_CUTOFF = 4.0
#: The mouth's six points' image rows filtered at rest at this cutoff (Hz), not the points' 1 Hz:
#: the lips' and corners' heights in speech (their columns keep 1 Hz: at 3 Hz for both, cap12's width
#: r fell 0.633 -> 0.613). Stage (a) corner lift r on 10 of the 11 GRID clips up (sbwe5n 0.64 -> 0.73,
#: lbbc2a 0.72 -> 0.79), cap12 0.845 -> 0.839, franck 0.861 -> 0.859 (docs/extraction.md).
MOUTH_ROW_CUTOFF = 2.0
MOUTH = np.array([POINT_INDEX[n] for n in ("mouth_r_corner", "mouth_l_corner", "lip_upper_outer",
                                           "lip_lower_outer", "lip_upper_inner", "lip_lower_inner")])
#: (upper, lower) lid point pairs of each eye column
LID_COLUMNS = [(POINT_INDEX[f"eye_{e}_upper_{c}"], POINT_INDEX[f"eye_{e}_lower_{c}"])
               for e in "rl" for c in ("inner", "outer")]
LID_U, LID_L = (np.array(ids) for ids in zip(*LID_COLUMNS))
_LIPS_IN = [POINT_INDEX["lip_upper_inner"], POINT_INDEX["lip_lower_inner"]]


def unfiltered_lid_gaps(filtered: np.ndarray, raw: np.ndarray) -> np.ndarray:
    """`filtered` (26, 2) with each (upper, lower) lid pair moved to its middle there
    plus half its gap in `raw`: positions filtered, openings not; returns a new array."""
    return lid_gaps(filtered, raw, LID_U, LID_L, np.empty_like(filtered, dtype=float))


class PointFilter:
    """min_cutoff Hz and beta Hz per eye distance per second: the points' One Euro filter, so a still face
    gives still points and fast motion passes; each lid pair keeps its raw gap about its filtered middle
    (the filter's lag would blunt blinks); lip_gap_cutoff: the inner lips' gap low-passed on its own at this
    cutoff (Hz; inf: raw) about the pair's filtered middle (None: filtered with the points, the earlier way);
    mouth_row_cutoff: the mouth's points' image rows at this cutoff at rest (None: at min_cutoff)."""

    def __init__(self, min_cutoff: float = SMOOTH_MIN_CUTOFF, beta: float = SMOOTH_BETA,
                 lip_gap_cutoff: float | None = LIP_GAP_CUTOFF, mouth_row_cutoff: float | None = MOUTH_ROW_CUTOFF):
        cutoffs = np.full((N_POINTS, 2), float(min_cutoff))
        if mouth_row_cutoff is not None:
            cutoffs[MOUTH, 1] = mouth_row_cutoff
        self.points = OneEuro(cutoffs.reshape(-1), 0.0)
        self.lip_gap = PairLowPass(lip_gap_cutoff) if lip_gap_cutoff is not None else None
        self.beta = beta

    def reset(self) -> None:
        """Forget the state: the next points pass unfiltered."""
        self.points.reset()
        if self.lip_gap is not None:
            self.lip_gap.reset()

    def __call__(self, raw: np.ndarray, t: float, scale: float) -> np.ndarray:
        """The filtered points (26, 2) image pixels of `raw` (26, 2) at time t (s), the face `scale` pixels per
        eye distance (beta's unit); a new array."""
        self.points.beta = self.beta / max(scale, 1e-6)
        pts = self.points(raw.reshape(-1), t).reshape(raw.shape)
        if self.lip_gap is not None:
            up, lo = _LIPS_IN
            (ux, uy), (lx, ly) = raw[up].tolist(), raw[lo].tolist()
            gx, gy = self.lip_gap(ux - lx, uy - ly, t)
            (ux, uy), (lx, ly) = pts[up].tolist(), pts[lo].tolist()
            mx, my = 0.5 * (ux + lx), 0.5 * (uy + ly)
            pts[up] = (mx + 0.5 * gx, my + 0.5 * gy)
            pts[lo] = (mx - 0.5 * gx, my - 0.5 * gy)
        return unfiltered_lid_gaps(pts, raw)
