"""The speck clearing's numba openings against cv2's (`_morphology_kernels.max_of_openings_cv2`)."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from streamface.vision import eyes
from streamface.vision._morphology_kernels import max_of_openings_cv2


def _cv2(win):
    return max_of_openings_cv2(win, *eyes.SPECK_BOX)

windows = arrays(np.float32, st.tuples(st.integers(1, 45), st.integers(1, 45)),
                 elements=st.floats(0, 255, width=32))


@settings(max_examples=150, deadline=None)
@given(windows)
def test_the_openings_are_cv2s_to_the_bit(win):
    win = np.ascontiguousarray(win)
    got, want = eyes.without_specks(win), _cv2(win)
    assert got.dtype == want.dtype == np.float32 and np.array_equal(got, want)


def test_on_eye_windows_with_catchlights():
    rng = np.random.default_rng(2)
    for _ in range(50):
        win = rng.integers(0, 256, (40, 44)).astype(np.float32)
        win[rng.integers(0, 40, 30), rng.integers(0, 44, 30)] = 255.0      # specks
        assert np.array_equal(eyes.without_specks(win), _cv2(win))
