"""The lips' rising and falling smoothed along each lip (`render.lip_smooth`)."""
import numpy as np
import pytest

from streamface import params as P
from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.model.fitting import fit_neutral
from streamface.render.lip_smooth import SMOOTHED_ROWS, LipSmooth
from streamface.vision.shape import MEAN_SHAPE


@pytest.fixture(scope="module")
def model():
    return fit_neutral(load_generic(), MEAN_SHAPE)


def test_a_step_in_a_lips_drop_is_spread_along_the_lip_and_the_ends_stay(model):
    rest = model.vertices.copy()
    row = np.asarray(model.rows["lip_lower_inner"])
    deformed = rest.copy()
    deformed[row[2:-2], 1] -= 0.2                     # the lip drops but beside the corners: a wall
    smoothed = LipSmooth(model).apply(deformed.copy())
    drop = rest[row, 1] - smoothed[row, 1]
    assert drop[0] == 0 and drop[-1] == 0             # the corners stay
    assert 0.02 < drop[1] < 0.15 and 0.02 < drop[-2] < 0.15      # the corners' neighbours go part way
    assert drop[1] < drop[2] < 0.2 + 1e-9             # and the drop grows toward the middle
    points = np.isin(row, model.feature_points)
    assert np.allclose(smoothed[row[points]], deformed[row[points]])            # the points stay
    assert np.array_equal(smoothed[:, [0, 2]], deformed[:, [0, 2]])           # across and in depth: as they were
    others = np.setdiff1d(np.arange(len(rest)), np.concatenate([model.rows[n] for n in SMOOTHED_ROWS]))
    assert np.array_equal(smoothed[others], deformed[others])


def test_a_smooth_motion_and_the_rest_pose_stay_as_they_are(model):
    smooth = LipSmooth(model)
    rest = Deformer(model).apply(P.zeros())
    assert np.allclose(smooth.apply(rest.copy()), rest)
    lifted = model.vertices.copy()
    lifted[:, 1] += 0.03                               # the whole mouth up: nothing to smooth
    assert np.allclose(smooth.apply(lifted.copy()), lifted)
    assert np.array_equal(LipSmooth(model, passes=0).apply(lifted.copy() - 0.01), lifted - 0.01)
