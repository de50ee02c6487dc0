"""An open mouth's corners walked out to the lips' redness's end (`mouth_corners.colour_tip`,
`_finder_kernels.colour_walk` and its NumPy oracle): synthetic windows."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from streamface.vision import _finder_kernels as FK
from streamface.vision import _finder_reference as REF
from streamface.vision import mouth_corners as MC
from streamface.vision.parts import S


def _lips(lip=160, skin=130, c0=30, c1=90, h=40, w=120):
    """A mouth window's Lab a* (h, w): skin, and lips from column c0 to c1 over rows 14-25."""
    red = np.full((h, w), skin, np.uint8)
    red[14:26, c0:c1] = lip
    return red


def test_an_open_mouths_corner_goes_out_to_the_lips_redness_end():
    red = _lips()
    v = 19.5                                                 # the corner's row (window = patch, r0 = c0 = 0)
    # the opening's end at column 35: walked out to where the three columns' mean redness
    # crosses 0.7 of the way from the skin's to the lip's (151: between columns 31 and 30)
    u, w = MC.colour_tip(red, (35.5, v), -1, 0, 0)
    assert u == pytest.approx(30.6) and w == v
    # and to the right, mirrored; the window's corner offsets the patch's columns and rows
    u, _ = MC.colour_tip(np.ascontiguousarray(red[:, ::-1]), (120 - 35.5 + 7, v + 3), +1, 3, 7)
    assert u == pytest.approx(120 - 30.6 + 7)
    # at most COLOUR_REACH * S columns (6): from column 38 the walk stops at 32
    assert MC.colour_tip(red, (38.5, v), -1, 0, 0)[0] == pytest.approx(38.5 - int(MC.COLOUR_REACH * S))
    # a corner further inside, where the "skin" COLOUR_SKIN beyond it is still lip: it stays
    assert MC.colour_tip(red, (45.5, v), -1, 0, 0) == (45.5, v)
    # lips hardly redder than the skin (pale lips, contrast 3 < COLOUR_CONTRAST): the corner stays
    assert MC.colour_tip(_lips(lip=133), (35.5, v), -1, 0, 0) == (35.5, v)
    # never inward: a corner already beyond the lips' end stays
    assert MC.colour_tip(red, (29.5, v), -1, 0, 0) == (29.5, v)


@settings(max_examples=200, deadline=None)
@given(arrays(np.uint8, st.tuples(st.integers(3, 20), st.integers(1, 40))), st.data(), st.sampled_from([-1, 1]))
def test_the_colour_walks_kernel_gives_the_numpy_end(red, data, step):
    red = np.ascontiguousarray(red)
    h, w = red.shape
    row0 = data.draw(st.integers(-1, h))
    row1 = data.draw(st.integers(row0, h + 1))
    col = data.draw(st.integers(-2, w + 1))
    args = (row0, row1, col, step, data.draw(st.integers(0, 6)), data.draw(st.integers(0, 8)),
            data.draw(st.integers(0, 16)), data.draw(st.floats(0.0, 1.0)), data.draw(st.integers(0, 10)),
            data.draw(st.floats(0.0, 20.0)))
    got, want = FK.colour_walk(red, *args), REF.colour_walk(red, *args)
    assert (np.isnan(got) and np.isnan(want)) or got == want


def test_the_extractors_open_mouth_corners_reach_the_lips_beyond_the_opening():
    # a wide-open mouth patch (the extractor's own measurement, its patch the image): the
    # dark opening 17 rows tall, narrowing to 5 rows over its last 6 columns each side
    # (columns cc -+ 22), the lips (as bright as the skin, redder) around it and running on
    # 6 columns beyond its ends at its row, where their outer contours meet (columns
    # cc -+ 28); the lips' line ends at the opening's ends, the redness's end is the corner
    from streamface.points import POINT_INDEX
    from streamface.vision import mouth
    from streamface.vision.extract import Extractor
    from streamface.vision.parts import MEAN_UV, PATCH_H, PATCH_W, U0, V0
    from streamface.vision.shape import Similarity
    mean = MEAN_UV[mouth._MOUTH6]
    row = int(round(0.5 * (mean[4, 1] + mean[5, 1])))
    cc = int(0.5 * (mean[0, 0] + mean[1, 0]))
    bgr = np.empty((PATCH_H, PATCH_W, 3), np.uint8)
    bgr[:] = (150, 170, 200)                                          # skin
    bgr[row - 14:row + 15, cc - 22:cc + 23] = (130, 160, 235)         # the lips about the opening
    bgr[row - 3:row + 4, cc - 28:cc + 29] = (130, 160, 235)           # ... and beyond its ends
    bgr[row - 8:row + 9, cc - 16:cc + 17] = (40, 40, 50)              # the opening
    bgr[row - 2:row + 3, cc - 22:cc + 23] = (40, 40, 50)              # ... narrowing to its ends
    bgr[row - 1:row + 2, cc - 22:cc + 23] = (20, 20, 25)              # its darkest rows
    identity = Similarity(S, 0.0, U0, V0)                             # patch pixels = image pixels
    found = {}
    for on in (False, True):
        for gain in (None, mouth.OPEN_CORNER_GAIN):
            pts, _, _ = Extractor(smooth=False, open_colour=on, open_corner_gain=gain)._measure(
                bgr, identity, tracking=False)
            found[on, gain] = (pts[POINT_INDEX["mouth_r_corner"], 0], pts[POINT_INDEX["mouth_l_corner"], 0],
                               pts[POINT_INDEX["lip_lower_inner"], 1] - pts[POINT_INDEX["lip_upper_inner"], 1])
    assert found[False, None][:2] == pytest.approx((cc - 22 + 0.5, cc + 22 + 0.5), abs=1.0)   # the opening's ends
    assert found[True, None][:2] == pytest.approx((cc - 28, cc + 29), abs=1.0)                 # the lips' ends
    # the gain's prior on top either way, half of it each side for the inner lips' gap
    shift = 0.5 * mouth.OPEN_CORNER_GAIN * (found[True, None][2] - mouth.OPEN_CORNER_FROM * S)
    assert shift > 0.5
    for on in (False, True):
        assert found[on, mouth.OPEN_CORNER_GAIN][0] == pytest.approx(found[on, None][0] - shift)
        assert found[on, mouth.OPEN_CORNER_GAIN][1] == pytest.approx(found[on, None][1] + shift)
