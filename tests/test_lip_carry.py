"""The outer lip rows drawn carried with the mouth's corners (`render.lip_carry`)."""
import numpy as np
import pytest

from streamface import params as P
from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.model.fitting import fit_neutral
from streamface.points import POINT_INDEX
from streamface.render.lip_carry import CARRIED_ROWS, LipCarry
from streamface.vision.shape import MEAN_SHAPE


@pytest.fixture(scope="module")
def model():
    return fit_neutral(load_generic(), MEAN_SHAPE)


def _corner(model, side):
    return int(model.feature_points[POINT_INDEX[f"mouth_{side}_corner"]])


def test_a_stretch_carries_the_lips_outline_out_with_the_corners(model):
    deformer = Deformer(model)
    stretched = deformer.apply(P.from_dict({"orbicularis_oris_radial": -1.0}))
    carry = LipCarry(model)
    carried = carry.apply(stretched.copy())
    r = _corner(model, "r")
    row = np.asarray(model.rows["lip_upper_outer"])
    assert model.vertices[row[0], 0] < 0 and model.vertices[r, 0] < 0       # both at the right end
    next_to_corner = row[1]
    own = stretched[next_to_corner, 0] - model.vertices[next_to_corner, 0]
    now = carried[next_to_corner, 0] - model.vertices[next_to_corner, 0]
    corner = stretched[r, 0] - model.vertices[r, 0]
    assert corner < -0.03 and abs(own) < 0.5 * abs(corner)           # the muscles leave the outline behind
    assert now < 0.8 * corner                                         # carried: most of the corner's way out
    assert np.array_equal(carried[model.feature_points], stretched[model.feature_points])   # points stay
    others = np.setdiff1d(np.arange(len(model.vertices)), carry.vertices)
    assert np.array_equal(carried[others], stretched[others])


def test_an_opening_keeps_the_lower_lip_dropping_and_the_rest_pose_stays(model):
    deformer = Deformer(model)
    carry = LipCarry(model)
    rest = deformer.apply(P.zeros())
    assert np.allclose(carry.apply(rest.copy()), rest)               # nothing moved: nothing carried
    opened = deformer.apply(P.from_dict({"orbicularis_oris_vertical": 1.0}))
    carried = carry.apply(opened.copy())
    lower = np.asarray(model.rows["lip_lower_outer"])[1:-1]
    assert np.allclose(carried[lower], opened[lower], atol=1e-6)     # the corners stay: the lip drops as before
    assert set(carry.vertices) <= set(np.concatenate([model.rows[n] for n in CARRIED_ROWS]))
