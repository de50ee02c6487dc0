"""The fringe test's strip means (`_brow_kernels.strip_means`) against their NumPy oracle."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from streamface.vision import _brow_reference as R
from streamface.vision._brow_kernels import strip_means

images = arrays(np.uint8, st.tuples(st.integers(1, 40), st.integers(1, 30)))
ends = st.integers(-12, 50)


@settings(max_examples=150, deadline=None)
@given(images, ends, ends, ends, ends, ends, ends)
def test_strip_means_match_the_sliced_column_means(img, c0, c1, a0, a1, b0, b1):
    img = np.ascontiguousarray(img)
    got = strip_means(img, c0, c1, a0, a1, b0, b1)
    want = R.strip_means(img, c0, c1, a0, a1, b0, b1)
    assert np.allclose(np.array(got), np.array(want), rtol=0, atol=1e-9, equal_nan=True)
