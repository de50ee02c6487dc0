"""An open mouth's corners beyond the opening's ends (`mouth.OPEN_CORNER_GAIN`)."""
import numpy as np
import pytest

from streamface.points import POINT_INDEX
from streamface.vision import mouth, mouth_corners
from streamface.vision.parts import MEAN_UV, PATCH_H, PATCH_W, S, U0, V0
from streamface.vision.shape import Similarity

R, L = POINT_INDEX["mouth_r_corner"], POINT_INDEX["mouth_l_corner"]
UP, LO = POINT_INDEX["lip_upper_inner"], POINT_INDEX["lip_lower_inner"]


def test_the_corners_move_apart_by_the_gain_times_the_gap_beyond_its_start():
    start = mouth.OPEN_CORNER_FROM * S
    assert mouth._opened_corners(60.0, 100.0, start - 3, 0.4) == (60.0, 100.0)      # under it: as found
    right, left = mouth._opened_corners(60.0, 100.0, start + 10, 0.4)
    assert right == pytest.approx(58.0) and left == pytest.approx(102.0)           # 0.4 * 10, half each side
    assert mouth._opened_corners(60.0, 100.0, start + 10, 0.0) == (60.0, 100.0)


def _mouth_patch(opening):
    """A frontal mouth in the extractor's patch (BGR, the patch its own image): red lips
    about a dark opening `opening` rows high (0: a closed mouth's dark line)."""
    mean = MEAN_UV[mouth._MOUTH6]
    row = int(round(0.5 * (mean[4, 1] + mean[5, 1])))
    right, left = int(mean[0, 0]), int(mean[1, 0])
    bgr = np.empty((PATCH_H, PATCH_W, 3), np.uint8)
    bgr[:] = (150, 170, 200)                                          # skin
    bgr[row - 7 - opening // 2:row + 8 + opening // 2, right + 2:left - 1] = (120, 110, 210)   # the lips
    if opening:
        bgr[row - opening // 2:row + opening // 2 + 1, right + 4:left - 3] = (30, 30, 40)      # the opening
    else:
        bgr[row - 1:row + 2, right:left + 1] = (70, 70, 70)          # the line between the lips
    return bgr


@pytest.mark.parametrize("opening", [0, 20])
def test_only_a_wide_open_mouth_reads_wider_with_the_gain(opening):
    from streamface.vision.extract import Extractor
    identity = Similarity(S, 0.0, U0, V0)                             # patch pixels = image pixels
    bgr = _mouth_patch(opening)
    got = {}
    for gain in (None, 0.4):
        pts, _, _ = Extractor(smooth=False, open_corner_gain=gain)._measure(bgr, identity, tracking=False)
        got[gain] = pts
    gap = got[None][LO, 1] - got[None][UP, 1]
    assert np.allclose(got[None][[UP, LO]], got[0.4][[UP, LO]])      # the lips' middle points do not move
    wider = (got[0.4][L, 0] - got[0.4][R, 0]) - (got[None][L, 0] - got[None][R, 0])
    if opening:
        assert gap > mouth.OPEN_CORNER_FROM * S + 5
        assert wider == pytest.approx(0.4 * (gap - mouth.OPEN_CORNER_FROM * S), abs=1e-6)
        assert got[0.4][R, 1] == got[None][R, 1]                     # out along the row, not up or down
    else:
        assert gap < mouth.OPEN_CORNER_FROM * S and wider == 0.0


def test_a_closed_mouths_corner_goes_out_along_a_deep_seam_only():
    # pressed lips: the line's end found at column 60, the seam between the lips running on
    # as a thin valley 30 grey levels deep to column 52, then 12 deep (a crease) to 44
    gray = np.full((int(1.2 * S), int(2 * S)), 170, np.uint8)
    v = int(0.6 * S)
    gray[v - 1:v + 2, 60:110] = 60                        # the line
    gray[v, 52:60] = 140                                  # the deep seam
    gray[v, 44:52] = 158                                  # the shallow crease beyond it
    out = np.array([[60.5, v + 0.5], [109.5, v + 0.5]] + [[np.nan, np.nan]] * 4)
    closed = 0.0                                          # the inner lips' gap of a closed mouth
    walked = out.copy()
    mouth._open_corners(gray, walked, closed, (30, 140), "valley", 0.0, mouth_corners.CLOSED_VALLEY_DEPTH)
    assert walked[0, 0] == pytest.approx(52.5) and walked[0, 1] == pytest.approx(v + 0.5)
    kept = out.copy()
    mouth._open_corners(gray, kept, closed, (30, 140), "valley", 0.0, 0.0)          # off: the line's end
    assert np.array_equal(kept[:2], out[:2])
    # not beyond the lips' colour's end column
    held = out.copy()
    mouth._open_corners(gray, held, closed, (56, 140), "valley", 0.0, mouth_corners.CLOSED_VALLEY_DEPTH)
    assert held[0, 0] == pytest.approx(56.5)
