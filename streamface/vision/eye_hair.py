"""The eye finder's outer corner where a strand of hair joins the eye's dark blob.

At the temple a strand of hair (brbk7n's right eye) or an eyeliner's wing running into
it joins the eye's p-tile blob (`eyes.find_eye`), whose end column then lies on the
strand, 0.12 eye distances out; the tracked face's similarity, fitted to the corners,
grew with it (1.14 times the reference's outer-corner distance on brbk7n). `hair_end`
finds the strand and the lids' loop inward of it.
"""
from __future__ import annotations

import numpy as np

from streamface.vision import _finder_kernels as FK
from streamface.vision.parts import S

#: A strand of hair joined to the eye's dark blob at the temple: its outer corner at the lids'
#: loop inward of the strand (`hair_end`; brbk7n's right eye). `eyes.find_eye(hair=)`,
#: `Extractor(hair_strands=)`; False: the blob ends at the strand, the earlier way.
HAIR_STRANDS = True
HAIR_END_COLUMNS = 3          # the blob's temple-end columns looked at for a strand
HAIR_ROWS = 0.5               # a strand holds the blob in more of the window's rows (a corner tapers)
HAIR_REACH = 0.10             # how far in from the blob's end the strand may run, model units
HAIR_LOOP = 0.15              # how far in from the strand the lids' loop may open, model units


def hair_end(labels: np.ndarray, k: int, ul: int, ur: int, side: str):
    """The outer end of an eye blob (label k in `labels` (H, W) window pixels, end columns
    ul..ur; side 'r' or 'l') that a strand of hair joined at the temple, or None where none
    did. A strand: the blob's HAIR_END_COLUMNS temple-end columns hold it in more than
    HAIR_ROWS of the window's rows (a corner tapers to a point). Inward of the strand's last
    such column (within HAIR_REACH of the end) the eyeliner's wing runs on to the lids'
    loop; the end is the first column (within HAIR_LOOP) where the loop opens, holding the
    blob above and below a row it does not hold, else the one next to the strand.
    Returns (column, mean row of the blob there)."""
    h = labels.shape[0]
    step, end = (1, ul) if side == "r" else (-1, ur)
    first = end if side == "r" else end - HAIR_END_COLUMNS + 1
    if FK.row_span(labels, k, first, first + HAIR_END_COLUMNS)[2] <= HAIR_ROWS * h:
        return None
    c = end
    for j in range(int(HAIR_REACH * S) + 1):
        col = end + step * j
        if not ul <= col <= ur:
            break
        if FK.row_span(labels, k, col, col + 1)[2] > HAIR_ROWS * h:
            c = col + step
    for j in range(int(HAIR_LOOP * S) + 1):
        col = c + step * j
        if not ul <= col <= ur:
            break
        top, bottom, count = FK.row_span(labels, k, col, col + 1)
        if count and bottom - top + 1 > count:
            c = col
            break
    if not ul <= c <= ur:
        return None
    rows = np.flatnonzero(labels[:, c] == k)
    return (c, float(rows.mean())) if rows.size else None
