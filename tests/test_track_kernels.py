"""The tracker's kernels against their NumPy oracles (`_track_reference.py`)."""
import numpy as np

from streamface.vision import _track_kernels as TK
from streamface.vision import _track_reference as REF
from streamface.vision import parts
from streamface.vision.extract import ADAPT, _FROZEN
from streamface.vision.shape import MEAN_SHAPE


def test_expected_uv_gives_the_numpy_numbers_to_the_bit():
    rng = np.random.default_rng(5)
    for k in range(300):
        prev = MEAN_SHAPE + rng.normal(0, rng.choice([0.01, 0.05, 0.3]), MEAN_SHAPE.shape)
        prev[rng.random(len(prev)) < 0.15, rng.integers(0, 2)] = np.nan
        has_prev = k % 10 != 0
        args = (MEAN_SHAPE, prev, has_prev, _FROZEN, ADAPT, parts.S, parts.U0, parts.V0)
        got = TK.expected_uv(*args, np.empty((len(prev), 2)))
        want = REF.expected_uv(*args, np.empty((len(prev), 2)))
        assert np.array_equal(got, want)
    assert np.array_equal(TK.expected_uv(MEAN_SHAPE, MEAN_SHAPE, False, _FROZEN, ADAPT, parts.S, parts.U0, parts.V0,
                                         np.empty((len(MEAN_SHAPE), 2))), parts.MEAN_UV)
