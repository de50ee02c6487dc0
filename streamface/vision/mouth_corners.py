"""A parted mouth's corners (see `streamface.vision.mouth`): taken out from the ends
of the lips' line, which lie at the opening's ends, to where the lips meet.
"""
from __future__ import annotations

import numpy as np

from streamface.vision import _finder_kernels as FK
from streamface.vision import _kernels as K
from streamface.vision.parts import S

WEDGE_COLS, WEDGE_ROWS = 0.12, 0.12       # where a parted mouth's dark corner is looked for, about the corner found
WEDGE_OUT = 0.00                          # how far beyond the corner found its darkest column may lie
WEDGE_KEEP = 0.7                          # the wedge is walked while this share of its darkness holds
WEDGE_CONTRAST = 30.0                     # how dark (gray levels below its column's median) a corner wedge is
#: A parted mouth's corner by the valley where the lips meet (`valley_tip`): its depth
#: below the rows above and below it (grey levels), held at this share of its first
#: column's, these rows either side skipped, walked at most this far (model units) and
#: not more than this far beyond the lips' colour.
VALLEY_DEPTH, VALLEY_KEEP, VALLEY_HALF = 8.0, 0.3, 2
VALLEY_REACH, VALLEY_PAST_COLOUR = 0.10, 0.04
#: How a parted mouth's corners are taken out from the lips' line: "valley", along the
#: thin dark valley where the lips meet (`valley_tip`); "wedge", to the end of the dark
#: corner wedge only (`corner_wedge`, the earlier way, which photo targets keep). The
#: line's ends lie at the opening's ends, inside the corners where the lips meet: with
#: the wedges only the width read narrower as the mouth opened (the width's error
#: against the reference correlated with the opening at r -0.30 on cap12, -0.55 on
#: cap13 and franck).
PARTED_CORNERS = ("valley", "wedge")
#: A closed mouth's corners walked out the same way from the line's ends, along a valley
#: at least this deep (grey levels; not beyond the lips' colour): the thin dark seam of
#: pressed lips runs on to the corner where its contrast against the whole column (the
#: line's end share, `mouth_line.LINE_END_SHARE`) has faded (cap12's closed frames, the
#: subject's right corner 1.5 patch px inside the reference's with `LINE_LOCAL_END`).
#: On the stored patches (width r against the reference's, with `LINE_LOCAL_END` and
#: `mouth.OPEN_CORNER_GAIN`): cap12 0.716 -> 0.758, cap13 0.708 -> 0.712, franck 0.846,
#: lwbsza 0.758 -> 0.747, the other GRID clips unchanged; 12 levels: cap12 0.757, franck 0.824,
#: cap13 0.688; 30: cap12 0.719.
CLOSED_VALLEY_DEPTH = 20.0


def corner_wedge(gray, corner, step, limit):
    """A parted mouth's corner (u, v patch pixels) taken out to the end of its dark
    wedge: near the corner found (not more than WEDGE_OUT * S beyond it), the column whose darkest row (within WEDGE_ROWS * S of
    the corner's row) is darkest, walked `step` (-1 left, +1 right) while each column
    stays dark (WEDGE_KEEP of that contrast) and its darkest row continuous, up to the
    column `limit` (the lips' colour's end: the dark runs on into the cheeks' creases). A smile
    with teeth has no dark line between the lips and its lip colour ends short of the
    corners (the astronaut's corners were found 0.06-0.08 eye distances inside and 0.1
    below MediaPipe's), but the mouth's corners are the darkest spots beside the teeth.
    Returns the corner unchanged where no dark wedge is found, or it ends inside it."""
    u, v = corner
    c0, c1 = int(u - WEDGE_COLS * S), int(u + WEDGE_COLS * S) + 1
    if c0 < 0 or c1 > gray.shape[1]:
        return corner
    rows = np.empty(c1 - c0)
    contrast = np.empty(c1 - c0)
    K.column_band_minima(gray, c0, c1, 1, int(v - WEDGE_ROWS * S), int(v + WEDGE_ROWS * S) + 1, rows, contrast)
    cols = np.arange(c0, c1)
    inward = np.flatnonzero((cols - u) * step <= WEDGE_OUT * S)     # not beyond the corner: a cheek's crease
    i = int(inward[np.argmax(contrast[inward])])
    if contrast[i] < WEDGE_CONTRAST:
        return corner
    peak = contrast[i]
    while (0 <= i + step < len(rows) and (c0 + i + step - limit) * step <= 0
           and contrast[i + step] >= WEDGE_KEEP * peak and abs(rows[i + step] - rows[i]) <= 2):
        i += step
    if (c0 + i + 0.5 - u) * step < 0:          # a darker spot inside: the corner found stays
        return corner
    return (c0 + i + 0.5, rows[i] + 0.5)


def valley_tip(gray, corner, step, limit, depth=None, past=None):
    """A parted mouth's corner (u, v patch pixels) walked `step` (-1 left, +1 right)
    along the thin dark valley where the lips meet beyond the opening's end: each
    column's darkest row within a row of the last, while it lies VALLEY_DEPTH grey
    levels (and VALLEY_KEEP of the first column's depth) below the mean of two rows
    above and two below it, VALLEY_HALF rows away; at most VALLEY_REACH * S columns and
    not beyond column `limit` + VALLEY_PAST_COLOUR * S (the lips' colour's end: the
    cheeks' creases run on beyond the lips); `depth`, `past`: other values of
    VALLEY_DEPTH and VALLEY_PAST_COLOUR (`CLOSED_VALLEY_DEPTH`). Returns the corner
    unchanged where the first column is no valley."""
    depth = VALLEY_DEPTH if depth is None else depth
    reach = int(VALLEY_REACH * S)
    end = limit + step * (VALLEY_PAST_COLOUR if past is None else past) * S
    last = int(np.floor(end)) if step > 0 else int(np.ceil(end))
    c, r = FK.valley_walk(gray, int(corner[0]), int(round(corner[1] - 0.5)), step, reach, last,
                          depth, VALLEY_KEEP, VALLEY_HALF)
    return corner if c < 0 else (c + 0.5, r + 0.5)


#: An open mouth's corners, where the lips' outer contours meet, lie beyond the dark
#: opening's ends (session 15: cap13's wide-open frames' corners 4-7 patch px inside the
#: reference's). From the inner lips' gap `OPEN_COLOUR_FROM` (model units; `mouth.OPEN_CORNER_FROM`)
#: on, each corner is first walked out (`colour_tip`) along the band of `COLOUR_BAND` rows
#: either side of it while the lips' redness (each column's reddest in that band) stays above
#: `COLOUR_SHARE` of the way from the skin's (`COLOUR_SKIN`, model units beyond the corner)
#: to the lip's (the `COLOUR_INSIDE` columns inside it), at most `COLOUR_REACH`; then
#: `mouth.OPEN_CORNER_GAIN`'s prior as before. Chosen on the stored patches of the 14
#: clips (docs/extraction.md, session 16).
#: Off by default: at the observer on the rendered targets cap12-astronaut's width fell
#: (0.792 -> 0.782) and grid-swiz3n-bbaf2n's mean r (0.214 -> 0.176), cap13-obama's width
#: rose 0.688 -> 0.693 only (session 16). `Extractor(open_colour=True)`, `--open-colour`.
OPEN_COLOUR = False
OPEN_COLOUR_FROM = 0.125
COLOUR_BAND, COLOUR_INSIDE, COLOUR_SKIN, COLOUR_SHARE = 3, 4, (0.12, 0.20), 0.7
COLOUR_REACH, COLOUR_CONTRAST = 0.08, 4.0


def colour_tip(redness, corner, step, r0, c0):
    """An open mouth's corner (u, v patch px) walked `step` (-1 left, +1 right) out to
    where the lips' redness ends (`FK.colour_walk` on `redness`, the mouth window's Lab
    a* (H, W) whose corner is at patch (r0, c0)); never inward; unchanged where the lip
    is not `COLOUR_CONTRAST` redder than the skin beyond it or the windows miss."""
    v = int(round(corner[1] - r0))
    u = FK.colour_walk(redness, v - COLOUR_BAND, v + COLOUR_BAND + 1, int(np.floor(corner[0] - c0)), step,
                       COLOUR_INSIDE, int(COLOUR_SKIN[0] * S), int(COLOUR_SKIN[1] * S), COLOUR_SHARE,
                       int(COLOUR_REACH * S), COLOUR_CONTRAST)
    if not np.isfinite(u) or (u + c0 - corner[0]) * step <= 0.0:
        return corner
    return (u + c0, corner[1])
