import sys
from pathlib import Path

import numpy as np
import pytest

from streamface.model.deform import Deformer
from streamface.model.face import load_generic

sys.path.insert(0, str(Path(__file__).resolve().parent))   # shared_data


@pytest.fixture(scope="session")
def model():
    return load_generic()


@pytest.fixture(scope="session")
def deformer(model):
    return Deformer(model)


@pytest.fixture(scope="session")
def mirror_index(model):
    """mirror_index[v] = the vertex at (-x, y, z) of vertex v."""
    v = model.vertices
    m = v * [-1, 1, 1]
    d = np.linalg.norm(v[:, None, :] - m[None, :, :], axis=2)
    idx = d.argmin(axis=0)
    assert d[idx, np.arange(len(v))].max() < 1e-6, "generic mesh is not mirror-symmetric"
    return idx


@pytest.fixture(scope="session")
def renderer(model):
    from streamface.render.renderer import Renderer
    r = Renderer(model, 256, 256)
    yield r
    r.close()
