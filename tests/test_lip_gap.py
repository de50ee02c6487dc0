"""The inner lips' gap low-passed on its own (`extract.LIP_GAP_CUTOFF`), about the pair's filtered middle."""
import cv2
import numpy as np
import pytest

import shared_data as D
from streamface.points import POINT_INDEX, POINT_NAMES
from streamface.vision.extract import Extractor

needs_data = pytest.mark.skipif(not D.available(), reason="../shared/data is absent")
UP, LO = POINT_INDEX["lip_upper_inner"], POINT_INDEX["lip_lower_inner"]


def run(name, n, **kw):
    """(filtered points, unfiltered points), each (n, 26, 2), of a clip's first n frames."""
    cap = cv2.VideoCapture(str(D.clip_path(name)))
    ex = Extractor(**kw)
    out, raw = [], []
    for k in range(n):
        ok, f = cap.read()
        assert ok
        fp = ex.process(f, k / 25.0)
        assert fp.found
        out.append(fp.points)
        raw.append(fp.unfiltered)
    return np.array(out), np.array(raw)


@needs_data
def test_an_unfiltered_gap_is_the_raw_gap_about_the_filtered_middle():
    old, raw_old = run("sbwe5n", 30, lip_gap_cutoff=None)
    new, raw_new = run("sbwe5n", 30, lip_gap_cutoff=np.inf)
    np.testing.assert_allclose(raw_new, raw_old)                       # the finders' points are untouched
    np.testing.assert_allclose(new[:, UP] - new[:, LO], raw_new[:, UP] - raw_new[:, LO], atol=1e-9)
    np.testing.assert_allclose(new[:, UP] + new[:, LO], old[:, UP] + old[:, LO], atol=1e-9)
    others = np.setdiff1d(np.arange(len(POINT_NAMES)), [UP, LO])
    np.testing.assert_allclose(new[:, others], old[:, others])
    # the points' filter blunts the gap: with it, the gap is not the raw one
    assert np.abs((old[:, LO] - old[:, UP]) - (raw_old[:, LO] - raw_old[:, UP]))[5:, 1].max() > 0.5


@needs_data
def test_the_opening_follows_speech_closer_than_with_the_points_filter():
    """sbwe5n (GRID, 75 frames of speech): the mouth's opening against the reference's."""
    ref = D.reference_points(D.reference("sbwe5n"), POINT_NAMES)[:75]
    ref_open = ref[:, LO, 1] - ref[:, UP, 1]
    r = {}
    for cutoff in (None, 6.0):
        pts, _ = run("sbwe5n", 75, lip_gap_cutoff=cutoff)
        r[cutoff] = np.corrcoef(pts[:, LO, 1] - pts[:, UP, 1], ref_open)[0, 1]
    assert r[6.0] > r[None] + 0.05 and r[6.0] > 0.9


def test_the_pair_low_pass_is_the_one_euro_filter_without_beta():
    from streamface.temporal.low_pass import PairLowPass
    from streamface.temporal.one_euro import OneEuro

    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.02, 0.06, 200))
    xy = np.cumsum(rng.normal(0, 1, (200, 2)), axis=0)
    for cutoff in (0.5, 4.0, 30.0):
        ours, oracle = PairLowPass(cutoff), OneEuro(cutoff, 0.0)
        for k in range(200):
            np.testing.assert_allclose(ours(*xy[k], t[k]), oracle(xy[k], t[k]), rtol=1e-12)
    f = PairLowPass(np.inf)
    assert f(1.0, 2.0, 0.0) == (1.0, 2.0) and f(5.0, -1.0, 0.04) == (5.0, -1.0)


def test_the_pair_low_pass_restarts_on_a_gap_or_a_missing_sample():
    from streamface.temporal.low_pass import PairLowPass

    f = PairLowPass(1.0)
    f(0.0, 0.0, 0.0)
    assert 0 < f(10.0, 10.0, 0.04)[0] < 10.0          # smoothed
    assert np.isnan(f(np.nan, 1.0, 0.08)[0])          # a missing sample passes
    assert f(7.0, 3.0, 0.12) == (7.0, 3.0)            # and the next starts afresh
    assert f(1.0, 1.0, 0.12) == (1.0, 1.0)            # time that did not advance restarts


MOUTH = [POINT_INDEX[n] for n in ("mouth_r_corner", "mouth_l_corner", "lip_upper_outer", "lip_lower_outer",
                                  "lip_upper_inner", "lip_lower_inner")]


@needs_data
def test_the_mouth_rows_take_their_own_cutoff_and_the_columns_keep_theirs():
    old, _ = run("sbwe5n", 30, lip_gap_cutoff=None, mouth_row_cutoff=None)
    new, raw = run("sbwe5n", 30, lip_gap_cutoff=None, mouth_row_cutoff=np.inf)
    np.testing.assert_allclose(new[:, MOUTH, 1], raw[:, MOUTH, 1])     # an infinite cutoff passes the rows
    np.testing.assert_allclose(new[:, MOUTH, 0], old[:, MOUTH, 0])     # the columns filtered as before
    others = np.setdiff1d(np.arange(len(POINT_NAMES)), MOUTH)
    np.testing.assert_allclose(new[:, others], old[:, others])


def corner_lift(pts):
    """The outer lips' middle row above the corners' mean row, (K,) pixels (image y down)."""
    return 0.5 * (pts[:, MOUTH[0], 1] + pts[:, MOUTH[1], 1]) - 0.5 * (pts[:, MOUTH[2], 1] + pts[:, MOUTH[3], 1])


@needs_data
def test_the_corner_lift_follows_speech_closer_with_the_mouth_rows_cutoff():
    ref = D.reference_points(D.reference("sbwe5n"), POINT_NAMES)[:75]
    r = {}
    for cutoff in (None, 2.0):
        pts, _ = run("sbwe5n", 75, mouth_row_cutoff=cutoff)
        r[cutoff] = np.corrcoef(corner_lift(pts), corner_lift(ref))[0, 1]
    assert r[2.0] > r[None] + 0.05
