"""The lips' kernels (`render._lip_kernels`): the corners' carry moves every carried vertex
to the bit as `CornerCarry.apply_reference`'s NumPy expressions do, for the lips' rows and
the mouth's skin, across only and up and down, on random deformations and on ones with
vertices not moved, NaN and infinite; the lips' smoothing as `LipSmooth.apply_reference`."""
import numpy as np
import pytest

from streamface.model.face import load_generic
from streamface.render.lip_carry import LipCarry
from streamface.render.mouth_skin import MouthSkin


@pytest.fixture(scope="module")
def model():
    return load_generic()


@pytest.mark.parametrize("make", [lambda m: LipCarry(m), lambda m: LipCarry(m, vertical=False),
                                  lambda m: LipCarry(m, down=0.0), lambda m: LipCarry(m, down=0.5),
                                  lambda m: LipCarry(m, down=1.0),
                                  lambda m: MouthSkin(m), lambda m: MouthSkin(m, vertical=True)])
def test_the_kernel_carries_as_the_numpy_expressions(model, make):
    carry = make(model)
    rng = np.random.default_rng(0)
    rest = np.asarray(model.vertices, float)
    for trial in range(20):
        d = rest + rng.normal(0, 0.02, rest.shape) * (trial % 3 > 0)       # every third: the rest pose
        if trial % 5 == 4:
            d[carry.vertices[::7], rng.integers(0, 2)] = [np.nan, np.inf, -np.inf][trial % 3]
        with np.errstate(invalid="ignore"):     # the oracle's inf * 0 on the non-finite trials
            got, want = carry.apply(d.copy()), carry.apply_reference(d.copy())
        assert np.array_equal(got, want, equal_nan=True)
        assert not np.array_equal(got, d, equal_nan=True) or trial % 3 == 0 or not len(carry.vertices)


def test_the_lips_smoothing_kernel_smooths_as_the_numpy_expressions(model):
    from streamface.render.lip_smooth import LipSmooth
    rng = np.random.default_rng(1)
    rest = np.asarray(model.vertices, float)
    for passes in (0, 1, 3):
        smooth = LipSmooth(model, passes=passes)
        for trial in range(10):
            d = rest + rng.normal(0, 0.02, rest.shape) * (trial > 0)
            if trial == 9:
                d[smooth._groups[0][0][0, 2], 1] = np.nan
            got, want = smooth.apply(d.copy()), smooth.apply_reference(d.copy())
            assert np.array_equal(got, want, equal_nan=True)
            assert passes == 0 or trial == 0 or not np.array_equal(got, d)
