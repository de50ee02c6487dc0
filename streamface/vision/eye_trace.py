"""The eye finder's dark blob (`eye_blob_ends`: the p-tile fractions tried in turn), and its
outer corner traced along the lash line when the blob at a lighter fraction joined the brow.

As the head nods down the brow comes down onto the eye in the image and the eye's p-tile
blob at the first fraction (`eyes.EYE_PTILES`) joins it and grows too wide; the finder
then takes a darker fraction, whose blob keeps the iris and the lashes' dark middle but
ends short of the outer corner, where the foreshortened lids leave a thin, fainter line
(cap12_edit's frames 565-590, nodding down 12-15 degrees: the right outer corner came
0.14 eye distances in from where it sits face-on). `traced_outer` follows the
accepted blob's outer end on along the wider blob's thin line.
"""
from __future__ import annotations

import numpy as np

from streamface.vision import _finder_kernels as FK
from streamface.vision._track_kernels import eye_blob
from streamface.vision.parts import S

# The blob finder's constants (fractions and model units), chosen on
# benchmarks/accuracy_extract.py over the shared clips.
EYE_PTILES = (0.20, 0.14, 0.10, 0.07, 0.27)  # p-tile fractions tried for the eye, in order
EYE_MAX_WIDTH = 0.40                      # wider dark blobs have spilled into the lids' skin

#: The outer end of a blob accepted after a wider one was refused, traced on along the
#: wider one's thin line (`traced_outer`). `eyes.find_eye(trace=)`, `Extractor(lash_trace=)`;
#: False: the accepted blob's end, the earlier way. Off: on cap12 it takes the deep nod's
#: right corner back out, on cap13 and franck it moves face-on corners outward (docs/extraction.md).
LASH_TRACE = False
TRACE_REACH = 0.12          # how far the end may move on, model units
TRACE_THIN = 0.06           # a column whose dark run is longer (model units) is a shadow: the end


def traced_outer(wide, side: str, ul: int, ur: int, row_l: float, row_r: float):
    """The blob's ends (ul, ur, row_l, row_r), window pixels, with its outer one (the left
    for side 'r') traced on along `wide` = (labels (H, W), label) of the wider blob refused
    at a lighter fraction (`FK.trace_end`)."""
    labels, k = wide
    if side == "r":
        col, row = FK.trace_end(labels, k, ul, row_l, -1, int(TRACE_REACH * S), TRACE_THIN * S)
        return col, ur, row, row_r
    col, row = FK.trace_end(labels, k, ur, row_r, 1, int(TRACE_REACH * S), TRACE_THIN * S)
    return ul, col, row_l, row


def _eye_blob(sub, p, cx, cy, labels):
    """The eye's dark component at p-tile fraction p near (cx, cy) window pixels:
    (label, stats), label -1 when there is none."""
    return eye_blob(sub, p, cx, cy, 0.12 * S, 0.08 * S, 0.12 * S, labels)      # the three kernels in one call


def eye_blob_ends(sub: np.ndarray, cx: float, cy: float, side: str, trace: bool = LASH_TRACE):
    """The eye's dark blob in the eye window `sub` (H, W) uint8 near (cx, cy) window pixels:
    the first of EYE_PTILES whose blob is neither too narrow nor too wide (spilled into the
    skin, or joined to the brow), and (trace) its outer end traced on along the first too
    wide one's thin line (`traced_outer`). Returns (labels (H, W) int32, its label, its ends
    (first column, last column, their mean rows) as `FK.column_ends`), or None."""
    labels = np.empty(sub.shape, np.int32)
    wide = None                       # the first blob refused as too wide (trace: its labels)
    for p in EYE_PTILES:
        k, stats = _eye_blob(sub, p, cx, cy, labels)
        if k < 0:
            continue
        left, top, width, height, area = stats[k]
        if width < 0.15 * S:
            continue                  # too little: try a larger fraction
        if width > EYE_MAX_WIDTH * S or area < 0.004 * S * S:
            if trace and wide is None and width > EYE_MAX_WIDTH * S:
                wide = (labels.copy(), k)
            continue                  # spilled into the skin: try a darker fraction
        break
    else:
        return None
    ends = FK.column_ends(labels, k)       # the blob's end columns, their mean rows
    if wide is not None:              # joined to the brow at the lighter fraction: the lash line on
        ends = traced_outer(wide, side, *ends)
    return labels, k, ends
