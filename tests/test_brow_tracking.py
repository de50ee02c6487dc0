"""The brow tracker: its kernel against the NumPy oracle, shifts it must recover, and
the extractor's brow heights on a photo whose brows are moved while the light changes."""
import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import shared_data as D
from streamface.points import POINT_INDEX
from streamface.solve.measures import expression_measures
from streamface.solve.normalize import normalize_points
from streamface.vision import _brow_reference as R
from streamface.vision import parts
from streamface.vision._brow_kernels import profile_shift
from streamface.vision.brow_tracking import (BROWS, HALF_WIDTH, MAX_SHIFT, NARROW_WINDOW, WIDE_WINDOW,
                                             BrowTracker, profile_columns,
                                             template_levels)
from streamface.vision.extract import Extractor

MAX = int(round(MAX_SHIFT * parts.S))


def band(n, centre, width=3.0, depth=60.0, level=150.0):
    """A bright profile (n,) with a dark band at `centre` (rows)."""
    r = np.arange(n, dtype=float)
    return level - depth * np.exp(-0.5 * ((r - centre) / width) ** 2)


@settings(max_examples=60, deadline=None)
@given(st.integers(6, 30), st.integers(0, 10), st.integers(0, 2 ** 31 - 1))
def test_kernel_agrees_with_numpy(n, max_shift, seed):
    """(Random profiles of at least 6 rows: with 2 differences every NCC is +-1, a tie.)"""
    rng = np.random.default_rng(seed)
    template = rng.uniform(0, 255, n)
    prof = rng.uniform(0, 255, n + 2 * max_shift)
    assert np.allclose(profile_shift(prof, template, max_shift), R.profile_shift(prof, template, max_shift))


def test_kernel_flat_template_and_wrong_length():
    assert profile_shift(np.arange(24.0), np.full(20, 7.0), 2) == (0.0, 0.0)
    assert profile_shift(np.arange(23.0), np.arange(20.0), 2) == (0.0, 0.0)
    assert R.profile_shift(np.arange(24.0), np.full(20, 7.0), 2) == (0.0, 0.0)


@pytest.mark.parametrize("shift", [-5.0, -2.4, 0.0, 1.3, 4.6])
def test_shift_is_recovered_whatever_the_light(shift):
    n = 20
    template = band(n, 9.0)
    for gain, offset in ((1.0, 0.0), (0.6, -30.0), (1.3, 20.0)):
        prof = gain * band(n + 2 * MAX, 9.0 + MAX + shift) + offset
        got, score = profile_shift(prof, template, MAX)
        assert got == pytest.approx(shift, abs=0.25) and score > 0.95


def synthetic_patch(brow_dy, gain=1.0, rng=None):
    """A canonical patch with a dark band through every brow point, `brow_dy` rows
    below the mean shape's brows, a lid line below them, and the light scaled by `gain`."""
    g = np.full((parts.PATCH_H, parts.PATCH_W), 170.0)
    rows = np.arange(parts.PATCH_H, dtype=float)[:, None]
    brow_v = parts.MEAN_UV[BROWS, 1].mean() + brow_dy
    g -= 70 * np.exp(-0.5 * ((rows - brow_v) / 2.5) ** 2)
    g -= 50 * np.exp(-0.5 * ((rows - parts.V0) / 2.0) ** 2)           # the eyes' line
    if rng is not None:
        g += rng.normal(0, 2.0, g.shape)
    return np.clip(gain * g, 0, 255).astype(np.uint8)


def test_tracker_follows_the_brows_not_the_light():
    rng = np.random.default_rng(1)
    tracker = BrowTracker()
    finder = np.full(6, parts.MEAN_UV[BROWS, 1].mean() + 0.7)        # the finder's (biased) rows
    for _ in range(tracker.template_frames):
        tracker.rows(synthetic_patch(0.0, rng=rng), finder + rng.normal(0, 1.0, 6))
    assert tracker.ready
    base, _ = tracker.rows(synthetic_patch(0.0, 0.7, rng), finder)
    up, score = tracker.rows(synthetic_patch(-4.0, 0.7, rng), finder + 9.0)   # the finder's rows are ignored
    assert np.allclose(up - base, -4.0, atol=0.4) and (score > 0.8).all()
    assert np.allclose(base, finder, atol=0.6)          # the level: the finder's median over the template
    tracker.reset()
    assert not tracker.ready


def crease_patch(crease_dy):
    """A patch with still brows and, in each brow's own columns, a dark crease 0.10 model
    units below that brow's mean point, moved `crease_dy` rows."""
    g = np.full((parts.PATCH_H, parts.PATCH_W), 170.0)
    rows = np.arange(parts.PATCH_H, dtype=float)
    half = int(round(HALF_WIDTH * parts.S))
    for u, v in zip(np.round(profile_columns()).astype(int), parts.MEAN_UV[BROWS, 1]):
        column = (170.0 - 40 * np.exp(-0.5 * ((rows - v) / 2.5) ** 2)
                  - 70 * np.exp(-0.5 * ((rows - v - 0.10 * parts.S - crease_dy) / 1.5) ** 2))
        g[:, u - half:u + half + 1] = column[:, None]
    return np.clip(g, 0, 255).astype(np.uint8)


@pytest.mark.parametrize("window, moves", [(NARROW_WINDOW, False), (WIDE_WINDOW, True)])
def test_the_window_sets_the_rows_the_profile_holds(window, moves):
    """A crease 0.10 below the brows lies outside the narrow window (0.08 below) and
    inside the wide one (0.12): only there does its motion move the inner and outer
    brows' rows (the profiles' row differences match the crease's as well as the brow's)."""
    tracker = BrowTracker(template_frames=3, window=window)
    finder = parts.MEAN_UV[BROWS, 1].copy()
    for _ in range(3):
        tracker.rows(crease_patch(0.0), finder)
    still, _ = tracker.rows(crease_patch(0.0), finder)
    moved, _ = tracker.rows(crease_patch(3.0), finder)
    change = np.abs(moved - still)[[0, 2, 3, 5]]
    assert (change > 2.0).all() if moves else (change < 1.0).all()


def test_a_single_frame_gives_the_finders_rows():
    finder = parts.MEAN_UV[BROWS, 1] + np.array([0.5, -1.0, 0.2, 0.0, 1.5, np.nan])
    rows, _ = BrowTracker().rows(synthetic_patch(0.0), finder)
    assert np.allclose(rows[:5], finder[:5], atol=1e-9) and np.isnan(rows[5])


def test_outer_profiles_lie_between_middle_and_outer_brow():
    u, mean = profile_columns(), parts.MEAN_UV[BROWS, 0]
    assert np.array_equal(u[[0, 1, 3, 4]], mean[[0, 1, 3, 4]])
    for outer, mid in ((2, 1), (5, 4)):
        assert min(mean[mid], mean[outer]) < u[outer] < max(mean[mid], mean[outer])


def test_unknown_brows_mode_is_an_error():
    with pytest.raises(ValueError, match="brows"):
        Extractor(brows="edge")


def moved_brows(img, fp, dy_px, gain):
    """`img` with everything above the eyes moved down by dy_px (a smooth ramp to no
    motion just above the eye line) and its light scaled by gain."""
    p = fp.points
    eye_y = 0.5 * (p[POINT_INDEX["eye_r_outer"], 1] + p[POINT_INDEX["eye_l_outer"], 1])
    ed = np.hypot(*(p[POINT_INDEX["eye_l_outer"]] - p[POINT_INDEX["eye_r_outer"]]))
    h, w = img.shape[:2]
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    ramp = np.clip((eye_y - 0.08 * ed - yy) / (0.12 * ed), 0, 1).astype(np.float32)   # 1 from the brows up
    out = cv2.remap(img, xx, yy - np.float32(dy_px) * ramp, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    return np.clip(out.astype(float) * gain, 0, 255)


@pytest.mark.skipif(not D.available(), reason="../shared/data is absent")
def test_extracted_brow_heights_follow_moved_brows_under_changing_light():
    img = cv2.imread(str(D.DATA / "photos" / "franck_neutral.png"))
    fp0 = Extractor(smooth=False).process(img)
    assert fp0.found
    ed = np.hypot(*(fp0.points[POINT_INDEX["eye_l_outer"]] - fp0.points[POINT_INDEX["eye_r_outer"]]))
    rng = np.random.default_rng(0)
    ex = Extractor(smooth=False)
    heights = []
    # still frames, then the brows raised by 0.04 eye distances, then at rest again, as the light dims
    for k, (rise, gain) in enumerate([(0.0, 1.0)] * 50 + [(0.04, 0.85)] * 10 + [(0.0, 0.7)] * 10):
        frame = moved_brows(img, fp0, -rise * ed, gain) + rng.normal(0, 1.5, img.shape)
        fp = ex.process(np.clip(frame, 0, 255).astype(np.uint8), k / 25)
        assert fp.found
        heights.append(expression_measures(normalize_points(fp.points))[3:5].mean())
    h = np.array(heights)
    rest, raised, dim_rest = np.median(h[30:50]), np.median(h[50:60]), np.median(h[60:70])
    assert raised - rest == pytest.approx(0.04, abs=0.01)
    assert abs(dim_rest - rest) < 0.006


def test_a_point_missed_in_most_template_frames_is_placed_by_its_brow():
    mean_v = parts.MEAN_UV[BROWS, 1]
    rows = np.tile(mean_v + 2.0, (10, 1))               # every point 2 rows below the mean shape
    rows[:, 2] = np.nan                                 # the right outer brow found in 3 frames of 10,
    rows[:3, 2] = mean_v[2] - 9.0                       # and there on the hair
    rows[:, 3:] = np.nan                                # the left brow never
    level = template_levels(rows)
    assert np.allclose(level[:2], mean_v[:2] + 2.0)
    assert level[2] == pytest.approx(mean_v[2] + 2.0)   # by the inner and middle points, not the hits
    assert np.isnan(level[3:]).all()
