"""The dark line between the lips (see `streamface.vision.mouth`): the darkest band of
each column of the lips' window, walked out from the centre to the corners.
"""
from __future__ import annotations

import numpy as np

from streamface.vision import _finder_kernels as FK
from streamface.vision import _kernels as K
from streamface.vision import _track_kernels as TK
from streamface.vision.parts import S

LINE_KEEP = 0.3                           # the lips' line is walked while this share of its darkness holds
LINE_END_SHARE = 0.6                      # and its corners are where it is still this share of its darkest
MOUTH_TILT = 0.10                         # how much higher one corner may be than the other
#: The line between the lips only where a column's darkest row lies inside the line's
#: window (`walk_dark_band`'s `inside`): a darkest row on the window's first or last row
#: is shading running out of it, a moustache's edge above or the lower lip's shadow
#: below, not a band. On swiz3n (GRID: a moustache over a dark upper lip, the closed
#: mouth's line faint) the walk took such columns: the line's length jumped between
#: 5 and 71 patch pixels from frame to frame (the colour's 31-40), and the corners
#: between the cues; stage (a) width r 0.35 -> 0.74. Not while the expected opening is
#: `LINE_INSIDE_OPEN` (model units) or more: a wide-open mouth's dark opening fills the
#: window (cap13's width r fell 0.62 -> 0.56 with the rule on open mouths too). False:
#: every column's darkest row, the earlier way (the published method's).
LINE_INSIDE = True
LINE_INSIDE_OPEN = 0.12
#: A line with an end within 0.1 eye distances of the mouth's centre (its walk could not
#: leave the centre on that side: no mouth's line ends there) is looked for once more in
#: a window centred on its own row (the mean of its ends' rows), not on the expected
#: inner lips' middle, `LINE_FOLLOW_HALF` (model units) high each side, and taken if that
#: one makes a mouth within `LINE_FOLLOW_WIDTH` of the expected width (a rescue of the
#: tracked mouth, not another: without it swiz3n's width r fell 0.74 -> 0.71, one frame's
#: line running 54 patch pixels for the reference's 36); only where `LINE_INSIDE` holds
#: (a closed mouth expected), whose refusals it undoes. Retried only on lines that made
#: no mouth, franck kept 10 of his 26 frames with a mouth point 20 patch px off: at 1273
#: the half line (the right corner to the centre) was 25 px long, a mouth's width.
#: franck's pressed, arched lips (frames 1003-1034): the arch's top is faint, and in the
#: window about the expected lips its columns had their darkest row on the window's top
#: row (the shade under his nose, 8-9 patch rows above the line), so
#: `LINE_INSIDE` cut the line at the centre; the colour's corners then took his chin,
#: the next window followed them down and the lips' line ran along its top row. False:
#: the one window, the earlier way (the published method's).
LINE_FOLLOW = True
LINE_FOLLOW_HALF = 0.08
LINE_FOLLOW_WIDTH = 0.1
#: Each end of the line at `LINE_END_SHARE` of the line's darkest within `LINE_END_REACH`
#: (model units) of the walk's end on its side, not of the whole side's darkest: the
#: darkest column of a side is the centre's, and where the line is darker there (lips
#: pressed, shaded; cap12's closed mouths: 50 grey levels at the centre, a fade of
#: 15-30 over the 15 columns to the corner) the side's share stopped 7-9 patch columns
#: inside the corner in 19% of cap12's closed frames. The darkness near the end moves
#: with the corner's own contrast. Off until session 15: the shaded generic face (a line
#: fading well inside its corners) read its neutral frames as mouth expression 0.37-0.60
#: (tests/test_params_csv_and_commands.py), its acquired frame's corners the line's and the
#: tracked frames' the colour's (`LINE_SPAN`), which `extract.SETTLE_ACQUISITION` ends. With
#: it and `mouth.OPEN_CORNER_GAIN`, the observer's (c) width r cap12 0.740 -> 0.773, cap13
#: 0.629 -> 0.679 (docs/extraction.md, session 15). False: of the whole side's darkest.
LINE_LOCAL_END = True
LINE_END_REACH = 0.25

def walk_dark_band(gray, col0, col1, centre_col, v0, v1, keep=0.3, max_gap=3, max_step=0.05,
                   end_share=0.0, inside=False, end_reach=0.0):
    """Ends of a dark band running across columns col0..col1 (rows v0..v1): from its
    darkest column near `centre_col`, walked outward while each column's darkest row
    stays dark (contrast above `keep` times the start's) and continuous (within
    `max_step` * S rows), allowing gaps of up to `max_gap` columns; with `end_share`,
    each end then comes back to the outermost column at that share of its side's
    darkest contrast; with `inside`, a column whose darkest row is the window's first or
    last row is no part of the band (shading running out of the window; see `LINE_INSIDE`),
    unless no column near `centre_col` has its darkest row inside (then every column);
    with `end_reach` > 0 (model units), each side's darkest is read only within that of
    the walk's end (`LINE_LOCAL_END`). Returns ((u, v) left end, (u, v) right end) or None. In one kernel
    (`_track_kernels.walk_dark_band`); `walk_dark_band_reference` is its NumPy way."""
    ends = np.empty(4)
    found = TK.walk_dark_band(gray, int(col0), int(col1), float(centre_col), int(v0), int(v1), keep, max_gap,
                              max_step * S, end_share, 0.1 * S, bool(inside), ends, end_reach * S)
    if found >= 0:
        return ((ends[0], ends[1]), (ends[2], ends[3])) if found else None
    return walk_dark_band_reference(gray, col0, col1, centre_col, v0, v1, keep, max_gap, max_step, end_share,
                                    inside, end_reach)


def walk_dark_band_reference(gray, col0, col1, centre_col, v0, v1, keep=0.3, max_gap=3, max_step=0.05,
                             end_share=0.0, inside=False, end_reach=0.0):
    """`walk_dark_band` in NumPy: the oracle of its kernel, and its way where a contrast is NaN."""
    cols = np.arange(int(col0), int(col1) + 1)
    if cols.size < 3:
        return None
    rows = np.empty(len(cols))
    contrast = np.empty(len(cols))
    K.column_band_minima(gray, int(cols[0]), int(cols[-1]) + 1, 1, int(v0), int(v1), rows, contrast)
    inner = np.ones(len(cols), bool)
    if inside:                   # the darkest row on the profiles' first or last row: no band there
        inner = (rows != max(int(v0), 1)) & (rows != min(int(v1), gray.shape[0] - 1) - 1)
    near = np.abs(cols - centre_col) < 0.1 * S
    if not (near & inner).any():     # the line itself along the window's edge: every column
        inner[:] = True
    central = np.flatnonzero(near & inner)
    if central.size == 0:
        return None
    ic = central[np.argmax(contrast[central])]
    if contrast[ic] < 6:
        return None
    strong = (contrast > keep * contrast[ic]) & inner
    a, b = FK.walk_band(strong, rows, int(ic), max_gap, max_step * S)
    if end_share > 0:
        # each end back to the outermost column still at end_share of that side's
        # darkest: the band fades out past its ends (a mouth's line into the cheeks)
        left, right = contrast[a:ic + 1], contrast[ic:b + 1]
        la, rb = ic, ic              # each side's darkest over its strong columns in a..la, rb..b
        if end_reach > 0:            # (near the walk's end only: LINE_LOCAL_END)
            la, rb = min(a + int(end_reach * S), ic), max(b - int(end_reach * S), ic)
        left_max = contrast[a:la + 1][strong[a:la + 1]].max()
        right_max = contrast[rb:b + 1][strong[rb:b + 1]].max()
        a += int(np.flatnonzero(strong[a:ic + 1] & (left >= end_share * left_max))[0])
        b = ic + int(np.flatnonzero(strong[ic:b + 1] & (right >= end_share * right_max))[-1])
    return (cols[a] + 0.5, rows[a] + 0.5), (cols[b] + 0.5, rows[b] + 0.5)


def inside_holds(mean: np.ndarray, inside: bool) -> bool:
    """`LINE_INSIDE` for the expected mouth points mean (6, 2) (patch pixels): on, and
    the expected opening under `LINE_INSIDE_OPEN` (a closed mouth expected)."""
    return bool(inside and mean[5, 1] - mean[4, 1] < LINE_INSIDE_OPEN * S)


def _dark_line(gray, mean, v0, v1, inside=False, local_end=False):
    """The line between the lips (see `walk_dark_band`); `inside` (see `LINE_INSIDE`, and
    `inside_holds`): only columns whose darkest row lies inside the window; `local_end`:
    each end by the line's darkness near it (`LINE_LOCAL_END`)."""
    return walk_dark_band(gray, mean[0, 0] - 0.18 * S, mean[1, 0] + 0.18 * S,
                          0.5 * (mean[0, 0] + mean[1, 0]), v0, v1, keep=LINE_KEEP, end_share=LINE_END_SHARE,
                          inside=inside, end_reach=LINE_END_REACH if local_end else 0.0)


def _followed_line(gray, mean, line, inside, local_end=False):
    """`line` (`walk_dark_band`'s ends) or, where it ends near the mouth's centre and
    `_dark_line`'s `inside` holds (a closed mouth expected), the line looked for again in
    a window centred on its own row, if that one makes a mouth about as wide as the
    expected (`LINE_FOLLOW`); `local_end` as `_dark_line`'s."""
    if line is None or not inside:
        return line
    centre = 0.5 * (mean[0, 0] + mean[1, 0])
    if min(abs(line[0][0] - centre), abs(line[1][0] - centre)) > 0.1 * S:
        return line          # walked out on both sides: not cut at the centre
    v_own = 0.5 * (line[0][1] + line[1][1])
    again = _dark_line(gray, mean, int(v_own - LINE_FOLLOW_HALF * S), int(v_own + LINE_FOLLOW_HALF * S), inside,
                       local_end)
    if again is None or not _corners_ok(*again):
        return line
    # a rescue of the tracked mouth, not another one: about as wide as the expected
    expected = mean[1, 0] - mean[0, 0]
    return again if abs(again[1][0] - again[0][0] - expected) < LINE_FOLLOW_WIDTH * S else line


def _corners_ok(a, b) -> bool:
    """A mouth's width, and its corners level in the upright patch."""
    return 0.3 * S < b[0] - a[0] < 0.85 * S and abs(b[1] - a[1]) < MOUTH_TILT * S
