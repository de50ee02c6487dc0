import numpy as np
import pytest

from streamface.model.deform import Deformer
from streamface.model.face import load_generic


@pytest.fixture(scope="session")
def model():
    return load_generic()


@pytest.fixture(scope="session")
def deformer(model):
    d = Deformer(model)
    d.apply(np.zeros(22))      # compile / load the kernels outside the timing
    return d
