"""The mouth finder (thesis §3.4, adapted to video): corners and the four midline lip
points in the canonical patch (see `streamface.vision.parts` for the patch geometry).

Two cues: the dark line between the lips (the darkest band of each column, walked out
to the corners) and the lips' colour (Lab a*, its reddest p-tile, labelled). The
corners come from whichever cue holds both lips; the outer lip points are the lips'
edges in their redness profile at the midline; the inner lip points bound the opening.
"""
from __future__ import annotations

import numpy as np

from streamface.vision import _finder_kernels as FK
from streamface.vision import _kernels as K
from streamface.vision import _track_kernels as TK
from streamface.vision.median import median_of
from streamface.vision.mouth_opening import _inner_lips, midline_band
from streamface.vision.mouth_corners import (OPEN_COLOUR_FROM, PARTED_CORNERS, colour_tip, corner_wedge,  # noqa: F401
                                             valley_tip)
from streamface.vision.mouth_line import (LINE_FOLLOW, LINE_INSIDE, LINE_LOCAL_END, MOUTH_TILT,  # noqa: F401
                                          _corners_ok, _dark_line, _followed_line, inside_holds, walk_dark_band,
                                          walk_dark_band_reference)
from streamface.vision.parts import MEAN_UV, S, _idx, _window

# The finder's constants (fractions and model units), chosen on benchmarks/accuracy_extract.py.
LIP_ON_LINE = 0.10                        # how far the colour's corners may lie off the lips' line
LIP_EDGE_CONTRAST = 4.0                   # a lip's redness above the skin beyond it (Lab a* levels)
WINDOW_BELOW = 0.30                       # the colour window reaches this far below the lower lip
LIP_REACH, SKIN_BEYOND = 0.15, 0.16      # where a lip's reddest row is looked for; the skin beyond it
#: A closed mouth's lower lip where its profile shows no edge: the colour's bottom
#: only within this many times the mean lip's thickness of the lips' line, else the
#: mean thickness (franck's pressed, pale lips: the colour's bottom at the chin's crease,
#: 0.2-0.3 eye distances low in 3% of his closed frames; his corner lift r 0.78 -> 0.87).
CLOSED_LIP_MAX = 2.0
PARTED = 0.05                             # lips this far apart (model units) show a parted mouth's corners
#: The outer lips' edges between rows, where the redness crosses halfway (`lip_edge`'s
#: `subpixel`), not on the row boundary nearest it: a patch row is 0.0125 eye distances,
#: about twice the reference's own sd of the upper lip's thickness at rest (0.004-0.007).
#: Stage (a) corner lift r up on 10 of the 14 clips, by 0.007 on the mean of the 13
#: besides franck (bbaf2n 0.50 -> 0.54), down on brbk7n (0.01) and lrwp9a (0.03).
SUBPIXEL_LIPS = True
#: Which cue gives the corners first. "line": the ends of the dark line between the
#: lips wherever they make a mouth, the colour's ends only where there is no line. The
#: colour's ends come from a p-tile of the window's redness, which moves with what
#: else the window holds (teeth, the opening, the light); the line's ends follow the
#: corners. Against the reference (r of the mouth width, 14 clips): colour first
#: 0.29 on mean, line first 0.48 (cap13 0.33 -> 0.56, cap12 0.47 -> 0.51, franck 0.79
#: -> 0.80); corner lift 0.57 -> 0.65. "colour": the colour's ends first (the earlier way).
CORNER_CUES = ("line", "colour")
#: ...unless the line is this much shorter than a colour that holds both lips: a faint
#: line fading out before the corners (the shaded generic model's mouth: the line
#: under 0.7 of the colour's width in 95% of its frames, the real clips' in 1-2%, but
#: swiz3n's 33%). Every switch between the cues jumps the corners (the line's ends lie
#: about 0.03 eye distances further out), so the threshold is low: at 0.85 cap13's
#: width r fell from 0.56 to 0.39 with 5% of its frames switched.
LINE_SPAN = 0.7
#: With the line first, where the colour's corners are taken (no line that makes a mouth,
#: or one short of the colour) each is placed at the height of the line's end if that lies
#: within 0.1 eye distances of it and the line's ends are about level (within
#: `MOUTH_TILT`), not at the colour's mean row of its end column: that is the mean of
#: whichever lip is redder there (swiz3n's lower lip, under an upper lip as dark as his
#: moustache: 5-6 patch pixels under the corners), and a switch between the cues jumped
#: the corners by it. Further in, the line's end says nothing of a corner's height: taken
#: anyway (stage (a) corner lift of the 13 clips besides franck 0.680 -> 0.707), it
#: lowered the shaded generic face's smiling corners, whose line fades well inside them
#: (tests/test_params_csv_and_commands.py's smiling start read 0.46 of the smile); the
#: line's end height moved by the colour's rise from the line's end column to its end
#: cost swiz3n (corner lift 0.43 -> 0.33). Stage (a), LINE_INSIDE alone -> with this:
#: corner lift swiz3n 0.43 -> 0.47, lbax4n 0.49 -> 0.56, sbia1a 0.82 -> 0.83; the other
#: clips within 0.01. False: the colour's rows, the earlier way.
COLOUR_ON_LINE = True
#: The right corner's offset (model units; the left one mirrored) with "colour": its
#: row of `parts.POINT_OFFSETS` before the line came first (those rows are the line's:
#: this row moved by the change `accuracy_extract.py --measure-offsets` measured
#: between the two, (+0.0299, -0.0084): the line's ends lie further out, a little higher).
COLOUR_CORNER_OFFSET = (-0.0267, +0.0211)
#: An open mouth's corners, where the lips meet, lie beyond the opening's ends, further
#: the wider it opens; where our corners are the ends of the dark opening (the lips'
#: line, the valley walk finding no thin valley beside a tall opening) the width read
#: narrower as the mouth opened (our width minus the reference's, patch px, by our
#: opening: franck -1.8 at 8-12 px, -3.9 at 12-18, -7.3 at 18-30; cap13 +1.5, -1.2, -6.7;
#: cap12 +1.0, -2.1, -4.5). So, like `parts.LOWER_LID_GAIN`, each corner moves out by
#: half of `OPEN_CORNER_GAIN` times the inner lips' gap beyond `OPEN_CORNER_FROM` (model
#: units). Chosen on the stored patches of the 14 clips (docs/extraction.md, session 15).
OPEN_CORNER_FROM, OPEN_CORNER_GAIN = 0.125, 0.4


#: the mouth's points (corners, outer lips; then the inner lips), indices into the 26
_MOUTH4 = _idx("mouth_r_corner", "mouth_l_corner", "lip_upper_outer", "lip_lower_outer")
_MOUTH6 = _MOUTH4 + _idx("lip_upper_inner", "lip_lower_inner")
_NAN6 = np.full((6, 2), np.nan)              # copied per frame: a fraction of np.full's cost


def mouth_window(expect: np.ndarray = MEAN_UV, below: float = WINDOW_BELOW):
    """(row0, row1, col0, col1) of the mouth's colour window in the patch: the lips'
    window (`below` = 0.12, what the colour blob and the opening read) and, by default,
    the skin under the lower lip (`lip_edge`)."""
    mean = expect[_MOUTH4]
    return _window(mean[0, 0] - 0.2 * S, mean[1, 0] + 0.2 * S, mean[2, 1] - 0.12 * S, mean[3, 1] + below * S)


def _lip_blob(redness, expect):
    """Mask of the lips (the reddest p-tile of the mouth window, labelled) and its offset.

    `redness` is the Lab a* of the mouth window only (see `mouth_window`)."""
    mean = expect[_MOUTH6]
    r0, r1, c0, c1 = mouth_window(expect, 0.12)
    sub = np.ascontiguousarray(255 - redness[:r1 - r0])
    if sub.size < 100:
        return None, r0, c0
    thr = K.ptile_threshold(sub, 0.17)
    labels = np.empty(sub.shape, np.int32)
    n, stats, cent = FK.label_dark(sub, thr, labels)
    if n == 0:
        return None, r0, c0
    # mean.mean(axis=0) - (c0, r0) on plain floats: np.mean's sums along that axis are in row order
    us, vs = mean[:, 0].tolist(), mean[:, 1].tolist()
    cu, cv = us[0], vs[0]
    for u, v in zip(us[1:], vs[1:]):
        cu += u
        cv += v
    centre = (cu / len(us) - c0, cv / len(vs) - r0)
    d = np.hypot((cent[1:, 0] - centre[0]) / 2.0, cent[1:, 1] - centre[1])
    k = int(np.argmax(stats[1:, 4] * np.exp(-(d / (0.12 * S)) ** 2))) + 1
    # with it, the components at least 0.15 of its size and within 0.2 eye distances of it
    # (one kernel; `kept_components_reference` is its NumPy way)
    return TK.kept_components(labels, stats, cent, k, 0.15, 0.2 * S, np.empty(labels.shape, np.bool_)), r0, c0


def kept_components_reference(labels, stats, cent, k, share, reach):
    """`_track_kernels.kept_components` in NumPy (the expressions `_lip_blob` used): its oracle."""
    n = len(stats) - 1
    kept = np.zeros(n + 1, bool)
    kept[1:] = ((stats[1:n + 1, 4] >= share * stats[k, 4]) & (np.abs(cent[1:n + 1, 0] - cent[k, 0]) < reach)
                & (np.abs(cent[1:n + 1, 1] - cent[k, 1]) < reach))
    kept[k] = True
    return kept[labels]


def lip_edge(redness, col, row, step, subpixel=False, profile=None):
    """Patch row of a lip's outer edge at window column `col`: from the lip's inner edge
    at window row `row`, going `step` (+1 down, the lower lip; -1 up), the lip's
    reddest row within its thickest extent, then outward to where the redness is
    halfway down to the skin's (the median of the rows beyond the lip); None if the lip
    is not LIP_EDGE_CONTRAST redder than that skin or the window misses it. A
    profile's edge, not the lips' colour blob, whose bottom wandered into the chin's
    shading on pale lips (franck's lower lip thickness: r -0.02 against the reference).
    The edge is the outer boundary of the last row above halfway, or with `subpixel`
    where the profile crosses halfway between that row's centre and the next's (the
    same row boundary where it crosses midway; see `SUBPIXEL_LIPS`). profile: the
    column's `lip_profile` if already computed (both lips read the same column).
    """
    h, w = redness.shape
    if not (0 <= row < h and 0 <= col < w):
        return None
    # plain floats and ranges: the same arithmetic as on the NumPy arrays, without their overhead
    red = lip_profile(redness, col) if profile is None else profile
    rows = range(row, h) if step > 0 else range(row, -1, -1)
    near = rows[:int(LIP_REACH * S)]
    if len(near) < 3:
        return None
    lip = max(near, key=red.__getitem__)             # the first reddest, as np.argmax
    lo, hi = int(SKIN_BEYOND * S), int((SKIN_BEYOND + 0.1) * S)
    beyond = _rows_between(red, (row, h - 1) if step > 0 else (0, row), lip, lo, hi)
    if len(beyond) < 3:
        return None
    skin = median_of(beyond)
    if red[lip] - skin < LIP_EDGE_CONTRAST:
        return None
    level = 0.5 * (red[lip] + skin)
    k = rows.index(lip)
    while k + 1 < len(rows) and red[rows[k + 1]] > level:
        k += 1
    if subpixel and k + 1 < len(rows):
        inside, beyond_edge = red[rows[k]], red[rows[k + 1]]       # inside > level >= beyond_edge
        return float(rows[k]) + 0.5 + step * (inside - level) / (inside - beyond_edge)
    return float(rows[k]) + (1.0 if step > 0 else 0.0)


def lip_profile(redness, col):
    """The redness profile (H,) list of floats of window column `col` (0 <= col < W): each
    row's mean over the OPENING_HALF_W columns each side of it, what `lip_edge` reads."""
    return FK.column_means(redness, *midline_band(col)).tolist()


def _rows_between(red, bounds, lip, lo, hi):
    """The values red[r] of the rows r in `bounds` (first, last) with lo <= |r - lip| < hi
    (lo >= 0): the two runs either side of `lip`, ascending (the median reads no order)."""
    first, last = bounds
    a0, a1 = max(lip - hi + 1, first), min(lip - lo, last)          # above the lip (|r - lip| >= lo)
    b0, b1 = max(lip + max(lo, 1), first), min(lip + hi - 1, last)  # below it (r = lip once, if lo = 0)
    return (red[a0:a1 + 1] if a1 >= a0 else []) + (red[b0:b1 + 1] if b1 >= b0 else [])


def _cols(img, start, stop):
    """(first, stop) of the columns `img[:, start:stop]` takes (Python's slicing)."""
    first, stop, _ = slice(start, stop).indices(img.shape[1])
    return first, max(stop, first)

def _on_line(corner, line_end):
    """The colour's `corner` (u, v) patch pixels at the height of the line's end `line_end`
    if that lies within 0.1 eye distances of it, else as it is (`COLOUR_ON_LINE`)."""
    if abs(corner[0] - line_end[0]) > 0.1 * S:
        return corner
    return corner[0], line_end[1]


def _corners(lips, line, ends, r0, c0, v_line, prefer, on_line=False):
    """(right corner, left corner, confidence) from the two cues, or None: `line` (the
    dark line's ends, patch pixels, or None), the lips' colour mask `lips` with its end
    columns and mean rows `ends` (window pixels; the window's corner at patch (r0, c0)).
    prefer "line": the line's ends wherever they make a mouth and span the lips'
    colour (see `CORNER_CUES`, `LINE_SPAN`); "colour": the colour's ends wherever the
    colour holds both lips; `on_line`, with "line": the colour's corners at the height of
    the line's ends (`COLOUR_ON_LINE`)."""
    line_ok = line is not None and _corners_ok(*line)
    blob_ends = None
    lip_c0, lip_c1, lip_v0, lip_v1 = ends
    if lip_c0 >= 0:                                # the colour's end columns and their mean rows
        cand = [(lip_c0 + c0 + 0.5, lip_v0 + r0 + 0.5), (lip_c1 + c0 + 0.5, lip_v1 + r0 + 0.5)]
        if _corners_ok(*cand):
            blob_ends = cand
    # the colour gives the corners when it holds both lips: lip colour above and below
    # the line at the midline; otherwise (lips hardly redder than the skin) the line does
    both_lips = False
    if blob_ends is not None:
        uc = int(round(0.5 * (blob_ends[0][0] + blob_ends[1][0]))) - c0
        first, last, n_rows = FK.row_span(lips, True, *_cols(lips, max(uc - 1, 0), uc + 2))
        v_gap = line[0][1] * 0.5 + line[1][1] * 0.5 if line is not None else v_line
        both_lips = n_rows > 0 and first + r0 < v_gap - 0.03 * S and last + r0 > v_gap + 0.03 * S
    if blob_ends is not None and both_lips and line_ok:
        # and the colour's corners must lie near the line between the lips: with weak
        # colour the reddest pixels can be one lip and the chin
        both_lips = abs(0.5 * (blob_ends[0][1] + blob_ends[1][1]) - 0.5 * (line[0][1] + line[1][1])) < LIP_ON_LINE * S
    if prefer == "line" and line_ok and (blob_ends is None or not both_lips or
                                         line[1][0] - line[0][0] >= LINE_SPAN * (blob_ends[1][0] - blob_ends[0][0])):
        return line[0], line[1], 0.7
    if blob_ends is not None and (both_lips or not line_ok):
        if on_line and prefer == "line" and line is not None and abs(line[1][1] - line[0][1]) < MOUTH_TILT * S:
            return _on_line(blob_ends[0], line[0]), _on_line(blob_ends[1], line[1]), 0.7
        return blob_ends[0], blob_ends[1], 0.7
    if line_ok:
        return line[0], line[1], 0.6
    return None


def _open_corners(gray, out, gap, colour_ends, parted, open_gain, closed_depth=0.0, colour=None):
    """A parted mouth's corners out[0], out[1] (patch px, in place) walked out from the
    line's ends (`parted` "valley" or "wedge"; not beyond the lips' colour's end columns
    `colour_ends`, None: no colour, no walk), then, with `open_gain`, moved apart for
    the inner lips' `gap` (patch px; `_opened_corners`); a closed mouth's, with
    `closed_depth` > 0, along a valley that deep (`mouth_corners.CLOSED_VALLEY_DEPTH`);
    `colour` (redness, r0, c0: the mouth window's Lab a* and its corner), an open mouth's
    (gap from `OPEN_COLOUR_FROM`) first out to the lips' redness's end (`colour_tip`)."""
    if gap < PARTED * S and closed_depth > 0.0 and colour_ends is not None:
        out[0] = valley_tip(gray, out[0], -1, colour_ends[0], closed_depth, 0.0)
        out[1] = valley_tip(gray, out[1], +1, colour_ends[1], closed_depth, 0.0)
    elif gap >= PARTED * S and colour_ends is not None:     # no corner beyond the lips' colour
        if parted == "valley":
            out[0] = valley_tip(gray, out[0], -1, colour_ends[0])
            out[1] = valley_tip(gray, out[1], +1, colour_ends[1])
        else:
            out[0] = corner_wedge(gray, out[0], -1, colour_ends[0])
            out[1] = corner_wedge(gray, out[1], +1, colour_ends[1] + 1)
    if colour is not None and gap >= OPEN_COLOUR_FROM * S:
        out[0] = colour_tip(colour[0], out[0], -1, colour[1], colour[2])
        out[1] = colour_tip(colour[0], out[1], +1, colour[1], colour[2])
    if open_gain > 0.0:
        out[0, 0], out[1, 0] = _opened_corners(out[0, 0], out[1, 0], gap, open_gain)


def _opened_corners(u_right, u_left, gap, gain):
    """The corners' columns (patch px) moved apart by `gain` times the inner lips' `gap`
    (patch px) beyond `OPEN_CORNER_FROM` (see `OPEN_CORNER_GAIN`), half to each side."""
    out = 0.5 * gain * max(gap - OPEN_CORNER_FROM * S, 0.0)
    return u_right - out, u_left + out


def find_mouth(gray: np.ndarray, redness: np.ndarray, expect: np.ndarray = MEAN_UV, corners: str = "line",
               parted: str = "valley", upper_edge: bool = True, teeth: bool = True, subpixel: bool = False,
               line_inside: bool = False, colour_on_line: bool = False, line_follow: bool = False,
               local_end: bool = False, open_gain: float = 0.0, closed_valley: float = 0.0,
               open_colour: bool = False):
    """Mouth corners and the four midline lip points.

    Two cues: the dark line between the lips (the darkest band of each column) and
    the lips' colour (`redness`, the Lab a* channel of `mouth_window`: its reddest
    p-tile, labelled). The corners are the ends of the dark line, or of the lips'
    colour where the line is not found (`corners` "line", see `CORNER_CUES`;
    "colour": the colour's ends first wherever it holds both lips, the earlier way);
    a parted mouth's corners are then taken out along the valley where the lips meet
    (`parted` "valley") or to the end of the dark corner wedge ("wedge", see
    `PARTED_CORNERS`); the outer lip points are the lips' edges in their redness
    profile at the midline (`lip_edge`; `upper_edge` False: the upper one at the top
    of the lips' colour, the earlier way, which photo targets keep);
    the inner lip points bound the gap between the lips (or sit on the line for a
    closed mouth; with `teeth` also teeth under a pale upper lip or between two dark
    lines, `mouth_opening._teeth_opening` and `_teeth_between_lines`; False: the
    redness's and the darkness's gaps only, the earlier way, which photo targets keep);
    `subpixel`: the outer lips' edges between rows (`lip_edge`; the video extractor's
    `SUBPIXEL_LIPS`; photo targets keep the row boundaries); `line_inside`: the line's
    columns only where their darkest row lies inside its window (`LINE_INSIDE`);
    `colour_on_line`: the colour's corners at the line's height (`COLOUR_ON_LINE`);
    `line_follow`: a line cut at the centre looked for again about its own row (`LINE_FOLLOW`);
    `local_end`: each end of the line by its darkness near that end (`LINE_LOCAL_END`);
    `open_gain`: each corner out by half this times the inner lips' gap beyond
    `OPEN_CORNER_FROM` (`OPEN_CORNER_GAIN`; 0: the corners found, the earlier way);
    `closed_valley` > 0: a closed mouth's corners out along a valley that deep
    (`mouth_corners.CLOSED_VALLEY_DEPTH`; 0: the line's ends, the earlier way); `open_colour`: an open
    mouth's corners out to the lips' redness's end first (`colour_tip`; False: the gain alone, as before)."""
    mean = expect[_MOUTH6]
    out = _NAN6.copy()
    conf = np.zeros(6)
    below = redness                              # with the skin under the lower lip
    lips, r0, c0 = _lip_blob(redness, expect)
    redness = redness[:mouth_window(expect, 0.12)[1] - r0]
    v_line = 0.5 * (mean[4, 1] + mean[5, 1])
    line_inside = inside_holds(mean, line_inside)
    line = _dark_line(gray, mean, int(v_line - 0.12 * S), int(v_line + 0.12 * S), line_inside, local_end)
    if line_follow:
        line = _followed_line(gray, mean, line, line_inside, local_end)
    lip_c0, lip_c1, lip_v0, lip_v1 = FK.column_ends(lips, True) if lips is not None else (-1, -1, 0.0, 0.0)
    chosen = _corners(lips, line, (lip_c0, lip_c1, lip_v0, lip_v1), r0, c0, v_line, corners, colour_on_line)
    if chosen is None:
        return out, conf
    out[0], out[1], conf[0:2] = chosen[0], chosen[1], chosen[2]
    uc = 0.5 * (out[0, 0] + out[1, 0])
    vc = 0.5 * (out[0, 1] + out[1, 1])
    col = int(round(uc))
    # the gap between the lips at the midline: darker (or, with teeth, not red) rows
    upper_in, lower_in = _inner_lips(gray, redness, col, vc, r0, c0, teeth)
    _open_corners(gray, out, lower_in - upper_in, (lip_c0 + c0, lip_c1 + c0) if lip_c0 >= 0 else None, parted,
                  open_gain, closed_valley, (below, r0, c0) if open_colour else None)
    top = bot = None
    if lips is not None:
        first, last, n_rows = FK.row_span(lips, True, *_cols(lips, max(col - c0 - 1, 0), col - c0 + 2))
        if n_rows >= 3:
            top, bot = first + r0, last + 1 + r0
    # outer lips: the colour's top and bottom, if they lie on the right side of the gap;
    # else the mean lip thickness
    thick_up = (mean[4, 1] - mean[2, 1])
    thick_lo = (mean[3, 1] - mean[5, 1])
    # both lips' edges read the midline column's one profile
    profile = lip_profile(below, col - c0) if 0 <= col - c0 < below.shape[1] else None
    if upper_edge:               # the upper lip's edge from its profile, as the lower lip's
        edge = lip_edge(below, col - c0, int(upper_in) - r0 - 1, -1, subpixel, profile)
        top = edge + r0 if edge is not None else top
    out[2] = (uc, top if top is not None and top < upper_in - 0.02 * S else upper_in - thick_up)
    edge = lip_edge(below, col - c0, int(lower_in) - r0, +1, subpixel, profile)
    if edge is not None:
        bot = edge + r0
    elif bot is not None and bot - lower_in > CLOSED_LIP_MAX * thick_lo and lower_in - upper_in < PARTED * S:
        bot = None                # no lip that thick on a closed mouth: the colour ran into the chin's shading
    out[3] = (uc, bot if bot is not None and bot > lower_in + 0.02 * S else lower_in + thick_lo)
    out[4], out[5] = (uc, upper_in), (uc, lower_in)
    conf[2:6] = 0.6
    return out, conf
