import numpy as np
import pytest

from streamface import expressions as E
from streamface import params as P


def test_presets_cover_the_expressions_and_stay_in_range():
    for name in (*E.BASIC_EXPRESSIONS, "blink", "wink_r", "wink_l", "mouth_open", "pucker"):
        p = E.preset(name)
        assert p.shape == (22,) and np.array_equal(P.clamp(p), p)
        assert np.abs(p).sum() > 0
    assert E.preset("wink_r")[P.CHANNEL_INDEX["orbicularis_oculi_r"]] == 1.0
    assert E.preset("wink_r")[P.CHANNEL_INDEX["orbicularis_oculi_l"]] == 0.0
    with pytest.raises(KeyError, match="known"):
        E.preset("smirk")


def test_basic_expressions_are_left_right_symmetric():
    for name in E.BASIC_EXPRESSIONS:
        assert np.array_equal(P.mirror(E.preset(name)), E.preset(name)), name
    assert np.array_equal(P.mirror(E.preset("wink_r")), E.preset("wink_l"))


def test_interpolation():
    a, b = E.preset("happiness"), E.preset("surprise")
    assert np.allclose(E.interpolate(a, b, 0.0), a) and np.allclose(E.interpolate(a, b, 1.0), b)
    mid = E.interpolate(a, b, 0.5)
    assert np.allclose(mid, (a + b) / 2)
    seq = E.interpolate(a, b, np.linspace(0, 1, 5))
    assert seq.shape == (5, 22) and np.allclose(seq[2], mid)
    # exaggeration beyond 1 is clamped to the ranges
    assert np.array_equal(E.interpolate(E.preset("neutral"), E.preset("blink"), 3.0), E.preset("blink"))
    assert E.smoothstep(0.0) == 0 and E.smoothstep(1.0) == 1 and E.smoothstep(0.5) == 0.5


def test_smoothstep_of_one_number_is_the_arrays_to_the_bit():
    """A float's smoothstep (plain floats, the render's fades and sinks) is the array's
    element (np.clip), NaN, the ends and a negative zero included."""
    from streamface.expressions import smoothstep
    xs = np.r_[np.random.default_rng(0).uniform(-1, 2, 500), np.nan, -0.0, 0.0, 1.0, np.inf, -np.inf]
    want = smoothstep(xs)
    got = np.array([smoothstep(float(x)) for x in xs])
    assert np.array_equal(got, want, equal_nan=True) and np.array_equal(np.signbit(got), np.signbit(want))
