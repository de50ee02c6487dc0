import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from streamface.samples import CLIP as SAMPLE_CLIP
from streamface.vision import _kernels as K


def real_gray_crops():
    cap = cv2.VideoCapture(str(SAMPLE_CLIP))                 # a GRID speaker, shipped in the package
    ok, frame = cap.read()
    assert ok
    g = cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)
    return [np.ascontiguousarray(g[60:140, 120:240]), np.ascontiguousarray(g)]


def same_partition(a, b):
    """Two label images describe the same components (up to relabelling)."""
    assert np.array_equal(a == 0, b == 0)
    pairs = np.unique(np.c_[a[a > 0], b[b > 0]], axis=0)
    return len(pairs) == len(np.unique(a[a > 0])) == len(np.unique(b[b > 0]))


binary_images = arrays(np.uint8, st.tuples(st.integers(1, 40), st.integers(1, 40)),
                       elements=st.sampled_from([0, 255]))
gray_images = arrays(np.uint8, st.tuples(st.integers(1, 30), st.integers(1, 30)))


@settings(max_examples=80, deadline=None)
@given(gray_images, st.floats(0.01, 0.99))
def test_ptile_matches_the_quantile_definition(img, p):
    t = K.ptile_threshold(np.ascontiguousarray(img), p)
    assert (img <= t).mean() >= p - 1e-12
    assert t == 0 or (img <= t - 1).mean() < p
    assert np.array_equal(K.histogram(np.ascontiguousarray(img)), np.bincount(img.ravel(), minlength=256))


@settings(max_examples=80, deadline=None)
@given(binary_images)
def test_labels_agree_with_opencv(img):
    img = np.ascontiguousarray(img)
    labels = np.empty(img.shape, np.int32)
    n, stats, cent = K.label_components(img, labels)
    n_cv, lab_cv, stats_cv, cent_cv = cv2.connectedComponentsWithStats(img, connectivity=8)
    assert n == n_cv - 1
    assert same_partition(labels, lab_cv)
    # statistics agree per component (match components by one of their pixels)
    for k in range(1, n + 1):
        i, j = np.argwhere(labels == k)[0]
        kc = lab_cv[i, j]
        assert np.array_equal(stats[k], stats_cv[kc])
        assert np.allclose(cent[k], cent_cv[kc])


def test_kernels_on_real_frames():
    for g in real_gray_crops():
        t = K.ptile_threshold(g, 0.1)
        binary = np.where(g <= t, 255, 0).astype(np.uint8)
        labels = np.empty(g.shape, np.int32)
        n, _, _ = K.label_components(binary, labels)
        n_cv, lab_cv = cv2.connectedComponents(binary, connectivity=8)
        assert n == n_cv - 1 and same_partition(labels, lab_cv)


from streamface.vision import _reference as R  # noqa: E402


@settings(max_examples=80, deadline=None)
@given(arrays(np.uint8, st.tuples(st.integers(6, 30), st.integers(3, 20))), st.data())
def test_column_searches_match_numpy_oracles(img, data):
    img = np.ascontiguousarray(img)
    h, w = img.shape
    col = data.draw(st.integers(0, w - 1))
    r0 = data.draw(st.integers(0, h - 3))
    r1 = data.draw(st.integers(r0 + 3, h))
    half = data.draw(st.integers(0, 3))
    assert np.allclose(K.column_profile_min(img, col, half, r0, r1), R.column_profile_min(img, col, half, r0, r1))
    assert np.allclose(K.dark_band_centre(img, col, half, r0, r1), R.dark_band_centre(img, col, half, r0, r1))
    gap = data.draw(st.integers(0, 2))
    assert np.allclose(K.dark_run(img, col, r0, r1, gap), R.dark_run(img, col, r0, r1, gap))
    rows, contrast = np.empty(w), np.empty(w)
    K.column_band_minima(img, 0, w, half, r0, r1, rows, contrast)
    for c in range(w):
        assert np.allclose((rows[c], contrast[c]), R.column_profile_min(img, c, half, r0, r1))


def test_band_centre_finds_a_painted_band():
    img = np.full((40, 10), 200, np.uint8)
    img[12:18] = 40                                   # a dark band from row 12 to 17
    centre, contrast = K.dark_band_centre(img, 5, 2, 0, 40)
    assert centre == pytest.approx(15.0, abs=0.6) and contrast > 100
    a, b = K.dark_run(img, 5, 0, 40)
    assert a == pytest.approx(11.5, abs=0.6) and b == pytest.approx(18.0, abs=0.6)


def test_band_centre_prefers_a_band_to_a_slope_out_of_the_window():
    # hair darkening toward the window's top edge, and a fainter brow band lower down
    col = np.r_[np.linspace(90, 150, 12), [150, 120, 115, 120, 150], np.full(8, 150)]
    img = np.repeat(col[:, None], 7, axis=1).astype(np.uint8)
    for kernel in (K.dark_band_centre, R.dark_band_centre):
        centre, _ = kernel(img, 3, 2, 0, len(col))
        assert centre == pytest.approx(14.0, abs=1.0)
    img[12:17] = 150                                  # no band: the darkest row is taken
    assert K.dark_band_centre(img, 3, 2, 0, len(col))[0] < 4


@settings(max_examples=80, deadline=None)
@given(binary_images, st.floats(0, 40), st.floats(0, 40))
def test_eye_component_choice_matches_its_oracle(img, cx, cy):
    img = np.ascontiguousarray(img)
    labels = np.empty(img.shape, np.int32)
    n, stats, cent = K.label_components(img, labels)
    assert K.pick_eye_component(stats, cent, cx, cy, 9.6, 6.4, 9.6) == \
        R.pick_eye_component(stats, cent, cx, cy, 9.6, 6.4, 9.6)


@settings(max_examples=120, deadline=None)
@given(arrays(np.float64, st.integers(1, 30), elements=st.floats(100, 180)), st.data())
def test_opening_bounds_matches_numpy_oracle(profile, data):
    start = data.draw(st.integers(-1, len(profile)))
    level = data.draw(st.floats(100, 180))
    assert tuple(K.opening_bounds(profile, start, level)) == R.opening_bounds(profile, start, level)


def test_opening_bounds_spans_the_teeth_between_the_lips():
    profile = np.array([140, 158, 160, 131, 129, 128, 133, 157, 159, 141], float)   # skin lip teeth lip skin
    assert tuple(K.opening_bounds(profile, 4, 145.0)) == (3, 7)
    assert tuple(K.opening_bounds(profile, 1, 145.0)) == (1, 1)                         # on a lip: closed


@settings(max_examples=150, deadline=None)
@given(arrays(np.uint8, st.tuples(st.integers(1, 30), st.integers(1, 30))), st.data())
def test_band_minima_give_each_columns_own_search_exactly(img, data):
    """column_band_minima shares its sums between columns: the numbers stay those of
    column_profile_min column by column, bit for bit, windows off the image included."""
    img = np.ascontiguousarray(img)
    h, w = img.shape
    c0 = data.draw(st.integers(-4, w + 2))
    c1 = data.draw(st.integers(c0, c0 + w + 4))
    r0 = data.draw(st.integers(-3, h + 1))
    r1 = data.draw(st.integers(r0, r0 + h + 3))
    half = data.draw(st.integers(0, 3))
    rows, contrast = np.empty(c1 - c0), np.empty(c1 - c0)
    K.column_band_minima(img, c0, c1, half, r0, r1, rows, contrast)
    want = [K.column_profile_min(img, c, half, r0, r1) for c in range(c0, c1)]
    assert [(float(a), float(b)) for a, b in zip(rows, contrast)] == [(float(a), float(b)) for a, b in want]


@settings(max_examples=150, deadline=None)
@given(arrays(np.float64, st.integers(1, 40), elements=st.floats(-1e3, 1e3)))
def test_middle_value_is_the_sorted_middle(prof):
    assert K._middle_value(prof, np.empty(prof.size)) == np.sort(prof)[prof.size // 2]
