"""The opening between the lips at the mouth's midline (see `streamface.vision.mouth`):
the rows of the inner lips, from the lips' redness (teeth and the inside are less red
than the lips), the dark inside next to it, and bright teeth under a pale upper lip.
"""
from __future__ import annotations

import numpy as np

from streamface.vision import _finder_kernels as FK
from streamface.vision import _kernels as K
from streamface.vision.parts import S

OPENING_CONTRAST = 8.0                    # the lips' redness above the opening's (Lab a* levels)
OPENING_HALF_W = 2                        # the opening's redness profile: columns each side of the midline
OPENING_ABOVE, OPENING_BELOW = 0.04, 0.10 # where the least red row between the lips is looked for
TEETH_GAP, TEETH_CONTRAST = 0.06, 30.0    # how far above the teeth the lip's edge may lie; the teeth's brightness over it
CAVITY_CONTRAST = 30.0                    # the dark inside below both lips' brightness (gray levels)
DARK_TOUCH = 2                            # rows beside the opening's run where that dark inside may start
#: Teeth between two dark lines (`_teeth_between_lines`): the lines this far apart (model
#: units), the rows between them this much less red than the lips (Lab a* levels).
TEETH_BAND, TEETH_PALER = (0.04, 0.15), 4.0


def _inner_lips(gray, redness, col, vc, r0, c0, teeth=False):
    """Patch rows (upper, lower) of the inner lips at patch column `col`, the corners
    at row `vc`: the opening from the darkest row, or from the least red one near the
    lips' line (bright teeth are not dark), or with `teeth` from the brightest one
    there (`_teeth_opening`) or teeth between the darkest row and a second dark line
    (`_teeth_between_lines`), the widest; both on the darkest row for closed lips.
    redness: the mouth window, whose corner is patch (r0, c0)."""
    row, _ = K.column_profile_min(gray, col, 2, int(vc - 0.1 * S), int(vc + 0.12 * S))
    if row < 0:
        row = vc
    h, w = redness.shape
    if not 0 <= col - c0 < w:
        return row + 0.5, row + 0.5
    red, lum = midline_profiles(redness, gray[r0:r0 + h, c0:c0 + w], col - c0)
    gaps = [_opening(red, lum, int(row) - r0)]
    lo, hi = int(vc - OPENING_ABOVE * S) - r0, int(vc + OPENING_BELOW * S) - r0
    if 0 <= lo < hi <= h:
        gaps.append(_opening(red, lum, lo + int(np.argmin(red[lo:hi]))))
        if teeth:
            gaps.append(_teeth_opening(red, lum, lo, hi))
            gaps.append(_teeth_between_lines(red, lum, int(row) - r0))
    gaps = [g for g in gaps if g is not None]
    if not gaps:
        return row + 0.5, row + 0.5
    a, b = max(gaps, key=lambda g: g[1] - g[0])
    return a + r0, b + r0


def midline_band(col: int) -> tuple[int, int]:
    """The columns [first, end) a profile at window column `col` averages: OPENING_HALF_W
    either side of it, cut at the window's left edge."""
    return max(col - OPENING_HALF_W, 0), col + OPENING_HALF_W + 1


def midline_profiles(redness: np.ndarray, gray: np.ndarray, col: int) -> tuple[np.ndarray, np.ndarray]:
    """The mouth window's redness (Lab a*) and luminance (H, W) as (H,) float64 profiles
    at window column `col`: each row's mean over OPENING_HALF_W columns either side."""
    cols = midline_band(col)
    return FK.column_means(redness, *cols), FK.column_means(gray, *cols)


def _opening(red, lum, row):
    """Rows (top, bottom) of the opening between the lips in the midline's profiles
    (`midline_profiles`): the run around row `row`, between the two lips' reddest rows,
    that is less red than both lips (the teeth, the inside), cut halfway between its
    redness and the paler lip's, and widened by the dark inside next to it
    (`_dark_inside`); None if the column is as red there as the lips (closed lips) or
    `row` is not inside the profile."""
    h = len(red)
    if not 0 < row < h - 1:
        return None
    up, down = int(np.argmax(red[:row])), row + 1 + int(np.argmax(red[row + 1:]))
    lip = min(red[up], red[down])                              # the paler lip
    near = slice(max(row - 1, 0), row + 2)
    inside = red[near].min()
    if lip - inside < OPENING_CONTRAST:
        return None
    start = max(row - 1, 0) + int(np.argmin(red[near]))
    a, b = K.opening_bounds(np.ascontiguousarray(red[up:down + 1]), start - up, 0.5 * (lip + inside))
    a, b = a + up, b + up
    if b > a:
        a, b = _dark_inside(lum, a, b, up, down)
        a = _above_the_teeth(lum, a, up)
    return (a, b) if b - a >= 2 else None


def _teeth_between_lines(red, lum, row):
    """Rows (top, bottom) of an opening on teeth between two dark lines in the midline's
    profiles (`midline_profiles`): the darkest row `row` and the darkest row TEETH_BAND
    above or below it, if the rows between them are TEETH_CONTRAST brighter than both lines and
    TEETH_PALER a* levels less red than the reddest rows within TEETH_BAND[1] beyond
    each (the lips); from the upper line (the upper lip's shadowed edge) to where the
    lower line is halfway back to the lower lip's brightness; None otherwise. Teeth
    together under a parted mouth (franck laughing) are about as bright as lit lips
    and 6-7 a* levels less red, under `_opening`'s 8 and `_teeth_opening`'s
    brightness; the two lines show them (a closed mouth has one, the lips red above and
    below it)."""
    h = len(red)
    if not 0 < row < h - 1:
        return None
    # plain floats and lists: the same arithmetic as on the NumPy arrays, without their overhead
    red, lum = red.tolist(), lum.tolist()
    g0, g1 = int(TEETH_BAND[0] * S), int(TEETH_BAND[1] * S)
    best, best_contrast = None, 0.0
    for lo, hi in ((row - g1, row - g0 + 1), (row + g0, row + g1 + 1)):     # the other line above, below
        lo, hi = max(lo, 1), min(hi, h - 1)
        if hi <= lo:
            continue
        other = min(range(lo, hi), key=lum.__getitem__)                    # the first darkest, as np.argmin
        top, bot = min(row, other), max(row, other)
        if bot - top < 3:
            continue
        contrast = max(lum[top + 1:bot]) - max(lum[top], lum[bot])
        lip_up = max(red[max(top - g1, 0):top + 1])
        lower = max(range(bot, min(bot + g1, h)), key=red.__getitem__)     # the lower lip's reddest row
        band = red[top + 1:bot]
        if (contrast < TEETH_CONTRAST or contrast <= best_contrast
                or sum(band) / len(band) > min(lip_up, red[lower]) - TEETH_PALER):
            continue
        b = bot + 1
        while b < lower and lum[b] < 0.5 * (lum[bot] + lum[lower]):
            b += 1
        best, best_contrast = (top, b), contrast
    return best


def _teeth_opening(red, lum, lo, hi):
    """Rows (top, bottom) of an opening on bright teeth in the midline's profiles
    (`midline_profiles`): the brightest of rows lo..hi-1, if it is TEETH_CONTRAST brighter than both lips (their
    reddest rows above and below it) and OPENING_CONTRAST less red than the redder lip,
    widened to halfway in brightness to the brighter lip, then to the lips' shadowed
    edges (`_above_the_teeth`, `_below_the_teeth`); None otherwise. A pale upper lip
    (under a moustache) is hardly redder than the teeth, and `_opening`, which wants
    the teeth less red than both lips, read the mouth as closed (swiz3n: mouth open r
    0.50, slope 0.23 against the reference)."""
    if not 0 < lo < hi < len(red) - 1:
        return None
    t = lo + int(np.argmax(lum[lo:hi]))
    up, down = int(np.argmax(red[:t])), t + 1 + int(np.argmax(red[t + 1:]))
    lip_lum = max(lum[up], lum[down])
    if lum[t] - lip_lum < TEETH_CONTRAST or max(red[up], red[down]) - red[t] < OPENING_CONTRAST:
        return None
    a, b = K.opening_bounds(np.ascontiguousarray(-lum[up:down + 1]), t - up, -0.5 * (lum[t] + lip_lum))
    a, b = _above_the_teeth(lum, a + up, up), _below_the_teeth(lum, b + up, down)
    return (a, b) if b - a >= 2 else None


def _below_the_teeth(lum, b, down):
    """`_above_the_teeth` for the opening's bottom: its end row `b` (exclusive) moved
    down to the lower lip's shadowed edge, between the teeth and the lip's reddest row
    `down`, if that is TEETH_CONTRAST darker than the teeth; else `b`."""
    bottom = min(down, b + int(TEETH_GAP * S))
    if bottom <= b or lum[b - 1] - lum[down] < TEETH_CONTRAST:
        return b
    k = b + int(np.argmin(lum[b:bottom]))
    return k + 1 if lum[b - 1] - lum[k] >= TEETH_CONTRAST else b


def _above_the_teeth(lum, a, up):
    """The opening's top row `a` moved up to the upper lip's edge where it opens on
    bright teeth: the darkest row between the lip's reddest row `up` and the teeth, if
    it is TEETH_CONTRAST darker than the teeth (the lip's shadowed edge, which
    MediaPipe's inner lip follows); else `a`. lum: the column's luminance."""
    top = max(up, a - int(TEETH_GAP * S))
    if top >= a or lum[a] - lum[up] < TEETH_CONTRAST:
        return a
    k = top + int(np.argmin(lum[top:a]))
    return k if lum[a] - lum[k] >= TEETH_CONTRAST else a


def _dark_inside(lum, a, b, up, down):
    """The opening rows a..b-1 widened by the dark inside of the mouth that touches
    them: a wide-open mouth's inside is dark but about as red as pale lips, so the
    redness alone stops inside it (franck laughing: the lower lip found halfway down
    the gap). The darkest row of the run or of the DARK_TOUCH rows next to it (the
    redness's run can stop a row short of a cavity whose top is as red as the lips:
    franck's opening slope 0.61 -> 0.68 against the reference), if it is CAVITY_CONTRAST below both lips'
    brightness (at their reddest rows `up`, `down`), is walked out on each side while
    the column stays darker than halfway to that lip. lum: the column's luminance."""
    lo, hi = max(a - DARK_TOUCH, up + 1), min(b + DARK_TOUCH, down)
    dark = lo + int(np.argmin(lum[lo:hi]))
    if min(lum[up], lum[down]) - lum[dark] < CAVITY_CONTRAST:
        return a, b
    prof = np.ascontiguousarray(lum[up:down + 1])
    top, _ = K.opening_bounds(prof, dark - up, 0.5 * (lum[dark] + lum[up]))
    _, bottom = K.opening_bounds(prof, dark - up, 0.5 * (lum[dark] + lum[down]))
    return min(a, top + up), max(b, bottom + up)
