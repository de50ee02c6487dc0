"""The finders' mask and profile kernels against their NumPy oracles (`_finder_reference.py`)."""
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from streamface.vision import _finder_kernels as FK
from streamface.vision import _finder_reference as REF

gray_images = arrays(np.uint8, st.tuples(st.integers(1, 30), st.integers(1, 30)))
label_images = arrays(np.int32, st.tuples(st.integers(1, 25), st.integers(1, 25)), elements=st.integers(0, 3))


@settings(max_examples=80, deadline=None)
@given(gray_images, st.integers(0, 255))
def test_label_dark_is_labelling_the_thresholded_image(img, thr):
    img = np.ascontiguousarray(img)
    a, b = np.empty(img.shape, np.int32), np.empty(img.shape, np.int32)
    na, sa, ca = FK.label_dark(img, thr, a)
    nb, sb, cb = REF.label_dark(img, thr, b)
    assert na == nb and np.array_equal(a, b) and np.array_equal(sa, sb) and np.array_equal(ca, cb)
    assert np.array_equal(a > 0, img <= thr)


@settings(max_examples=100, deadline=None)
@given(label_images, st.integers(0, 3))
def test_column_ends_match(labels, k):
    got, want = FK.column_ends(labels, k), REF.column_ends(labels, k)
    assert got[:2] == tuple(int(x) for x in want[:2])
    assert np.array_equal(np.array(got[2:]), np.array(want[2:], float), equal_nan=True)
    on_mask = FK.column_ends(labels == k, True)              # a bool mask, as the mouth passes it
    assert on_mask[:2] == got[:2] and np.array_equal(np.array(on_mask[2:]), np.array(got[2:]), equal_nan=True)


@settings(max_examples=100, deadline=None)
@given(label_images, st.integers(0, 3), st.integers(0, 30), st.integers(0, 30))
def test_row_span_matches(labels, k, c0, c1):
    assert FK.row_span(labels, k, c0, c1) == tuple(int(x) for x in REF.row_span(labels, k, c0, c1))


@settings(max_examples=100, deadline=None)
@given(gray_images, st.integers(-3, 30), st.integers(0, 35))
def test_column_means_equal_numpys(img, c0, c1):
    want = REF.column_means(img, c0, c1) if c1 > max(c0, 0) and max(c0, 0) < img.shape[1] else \
        np.full(img.shape[0], np.nan)
    assert np.array_equal(FK.column_means(img, c0, c1), want, equal_nan=True)
    view = img[:, ::-1]                                          # a strided view, as the mouth window is
    if c1 > max(c0, 0) and max(c0, 0) < img.shape[1]:
        assert np.array_equal(FK.column_means(view, c0, c1), REF.column_means(view, c0, c1))


@settings(max_examples=150, deadline=None)
@given(st.data(), st.integers(3, 40), st.integers(0, 4), st.floats(0.5, 6.0))
def test_walk_band_matches(data, n, max_gap, max_step):
    strong = np.array(data.draw(st.lists(st.booleans(), min_size=n, max_size=n)))
    rows = np.array(data.draw(st.lists(st.floats(0, 30), min_size=n, max_size=n)))
    ic = data.draw(st.integers(0, n - 1))
    assert FK.walk_band(strong, rows, ic, max_gap, max_step) == REF.walk_band(strong, rows, ic, max_gap, max_step)


def test_walk_band_follows_a_band_across_a_gap():
    strong = np.array([0, 1, 1, 0, 1, 1, 1, 0, 0, 0, 0, 1], bool)
    rows = np.array([5, 5, 5, 5, 6, 6, 7, 7, 7, 7, 7, 7], float)
    assert FK.walk_band(strong, rows, 5, 1, 2.0) == (1, 6)      # the far column is beyond a gap of 4
    assert FK.walk_band(strong, rows, 5, 4, 2.0) == (1, 11)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-1e6, 1e6), min_size=1, max_size=12))
def test_median_of_is_numpys_median(values):
    from streamface.vision.median import median_of

    assert median_of(values) == float(np.median(values))
    assert median_of(np.array(values)) == float(np.median(values))


@settings(max_examples=150, deadline=None)
@given(arrays(np.uint8, st.tuples(st.integers(8, 30), st.integers(2, 30))), st.data(), st.sampled_from([-1, 1]),
       st.integers(0, 12), st.floats(0.0, 40.0), st.floats(0.0, 1.0), st.integers(0, 3))
def test_valley_walk_matches(img, data, step, n_cols, depth_min, keep, half):
    img = np.ascontiguousarray(img)
    h, w = img.shape
    col, row = data.draw(st.integers(-2, w + 1)), data.draw(st.integers(0, h - 1))
    limit = data.draw(st.integers(-5, w + 5))
    got = FK.valley_walk(img, col, row, step, n_cols, limit, depth_min, keep, half)
    assert tuple(int(x) for x in got) == REF.valley_walk(img, col, row, step, n_cols, limit, depth_min, keep, half)


@given(gray_images, st.integers(0, 32), st.integers(0, 32), st.integers(-35, 34), st.integers(-35, 34),
       st.sampled_from([1, -1]))
def test_column_means_of_the_transpose_at_columns_equal_numpys_rows_mean(img, r0, r1, c0, c1, step):
    # blob_lids' darkness: gray[r0:r1, cols].mean(axis=0) as column_means of gray.T at cols
    img = np.ascontiguousarray(img)
    cols = np.arange(c0, c1, step)                   # as blob_lids makes them
    lo, hi, _ = slice(r0, r1).indices(img.shape[0])
    try:
        with np.errstate(invalid="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            want = img[r0:r1, cols].mean(axis=0)
    except IndexError:
        with pytest.raises(IndexError):
            FK.column_means(img.T, lo, hi)[cols]
        return
    assert np.array_equal(FK.column_means(img.T, lo, hi)[cols], want, equal_nan=True)


finite_or_not = st.floats(allow_nan=True, allow_infinity=True, width=64) | st.sampled_from([0.0, -0.0, 1.0, 2.0])


@settings(max_examples=400, deadline=None)
@given(finite_or_not, st.floats(-1e6, 1e6), st.floats(-1e6, 1e6), finite_or_not, finite_or_not)
def test_interp2_is_numpys_interp(x, a, b, y0, y1):
    from streamface.vision.numpy_exact import interp2
    xs = [min(a, b), max(a, b)]
    for x_ in (x, xs[0], xs[1], 0.5 * (xs[0] + xs[1])):
        want = float(np.interp(x_, xs, [y0, y1]))
        got = interp2(x_, xs, [y0, y1])
        assert (got == want and np.signbit(got) == np.signbit(want)) or (np.isnan(got) and np.isnan(want)), (x_, xs, y0, y1)


@settings(max_examples=150, deadline=None)
@given(label_images, st.integers(0, 3), st.integers(0, 24), st.floats(0, 24), st.sampled_from([-1, 1]),
       st.integers(0, 12), st.sampled_from([0.0, 2.0, 4.8]))
def test_trace_end_matches(labels, k, col, row, step, reach, thin):
    col = min(col, labels.shape[1] - 1)
    got = FK.trace_end(labels, k, col, row, step, reach, thin)
    want = REF.trace_end(labels, k, col, row, step, reach, thin)
    assert got[0] == want[0] and got[1] == want[1]


def test_trace_end_follows_a_thin_line_and_stops_at_a_thick_run():
    labels = np.zeros((12, 20), np.int32)
    labels[5:7, 10:16] = 1           # the blob's end at column 10
    labels[6, 4:10] = 1              # a thin line on to column 4, one row lower
    labels[2:10, 2:4] = 1            # a thick run (a shadow) beyond it
    assert FK.trace_end(labels, 1, 10, 5.5, -1, 12, 4.8) == (4, 6.0)
    assert FK.trace_end(labels, 1, 10, 5.5, -1, 12, 0.0)[0] == 2     # no limit: into the shadow
    assert FK.trace_end(labels, 1, 10, 5.5, -1, 3, 4.8) == (7, 6.0)  # reach
