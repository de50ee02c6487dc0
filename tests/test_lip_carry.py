"""The outer lip rows drawn carried with the mouth's corners (`render.lip_carry`)."""
import numpy as np
import pytest

import shared_data as D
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


def test_carried_across_only_the_rows_keep_their_own_heights(model):
    smile = Deformer(model).apply(P.from_dict({"zygomatic_major_r": 1.0, "zygomatic_major_l": 1.0}))
    both = LipCarry(model).apply(smile.copy())
    across = LipCarry(model, vertical=False).apply(smile.copy())
    idx = LipCarry(model).vertices
    assert np.array_equal(across[idx, 1], smile[idx, 1]) and np.allclose(across[idx, 0], both[idx, 0])
    assert np.abs(both[idx, 1] - smile[idx, 1]).max() > 0.005      # up and down, the rows rise with the corners


def test_a_falling_corner_carries_the_rows_down_by_its_share_a_rising_one_whole(model):
    deformer = Deformer(model)
    fall = deformer.apply(P.from_dict({"orbicularis_oris_vertical": 1.0, "angular_depressor_r": 0.8,
                                       "angular_depressor_l": 0.8}))
    rise = deformer.apply(P.from_dict({"zygomatic_major_r": 1.0, "zygomatic_major_l": 1.0}))
    whole, half, none = (LipCarry(model, down=k) for k in (1.0, 0.5, 0.0))
    upper = np.setdiff1d(np.asarray(model.rows["lip_upper_outer"])[1:-1], model.feature_points)
    own = fall[upper, 1] - model.vertices[upper, 1]
    by = {k: c.apply(fall.copy())[upper, 1] - model.vertices[upper, 1] for k, c in (("1", whole), ("0.5", half), ("0", none))}
    assert (by["1"] < own - 1e-3).any()                      # the way before: carried down with the corners
    np.testing.assert_allclose(by["0"], own, atol=1e-12)    # none of the drop: the muscles' own heights
    assert np.all(by["0.5"] <= own + 1e-12) and np.all(by["0.5"] >= by["1"] - 1e-12)
    assert (by["0.5"] > by["1"] + 1e-4).any() and (by["0.5"] < own - 1e-4).any()
    idx = whole.vertices                                     # a smile: every share carries the rise whole
    np.testing.assert_array_equal(none.apply(rise.copy())[idx], whole.apply(rise.copy())[idx])


@pytest.mark.skipif(not D.available(), reason="../shared/data is absent")
def test_the_renderers_lip_options_reach_the_lip_layers():
    from streamface.render import lip_carry, lip_smooth
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    target = load_target(D.DATA / "photos" / "astronaut.png")
    plain = TargetRenderer((64, 64), target, samples=0)
    assert plain.lip_carry.vertical == lip_carry.CARRY_VERTICAL and plain.lip_smooth.passes == lip_smooth.PASSES
    assert plain.lip_carry.down == lip_carry.CARRY_DOWN
    flat = TargetRenderer((64, 64), target, samples=0, lip_options={"vertical": False, "passes": 5})
    assert flat.lip_carry.vertical is False and flat.lip_smooth.passes == 5
    assert TargetRenderer((64, 64), target, samples=0, lip_options={"down": 0.25}).lip_carry.down == 0.25
    # across only, the upper lip beside a dropped corner keeps the muscles' own height
    opened = Deformer(target.model).apply(P.from_dict({"orbicularis_oris_vertical": 1.0, "angular_depressor_r": 0.8,
                                                       "angular_depressor_l": 0.8}))
    row = np.asarray(target.model.rows["lip_upper_outer"])[2]
    down = plain.lip_carry.apply(opened.copy()) if plain.lip_carry.vertical else None
    kept = flat.lip_carry.apply(opened.copy())
    assert kept[row, 1] == opened[row, 1]
    if down is not None:
        assert down[row, 1] < opened[row, 1] - 1e-3        # carried down with the corner
