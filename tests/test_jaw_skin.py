"""The skin under the mouth drawn carried down with the lower lip, as a jaw (`render.jaw_skin`)."""
import numpy as np
import pytest

import shared_data as D
from streamface import params as P
from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.model.fitting import fit_neutral
from streamface.points import POINT_INDEX
from streamface.render import jaw_skin
from streamface.render.jaw_skin import JawSkin
from streamface.vision.shape import MEAN_SHAPE


@pytest.fixture(scope="module")
def model():
    return fit_neutral(load_generic(), MEAN_SHAPE)


def _point(model, name):
    return int(model.feature_points[POINT_INDEX[name]])


def test_an_opening_carries_the_chin_down_by_the_share_of_the_lower_lips_drop(model):
    opened = Deformer(model).apply(P.from_dict({"orbicularis_oris_vertical": 1.0}))
    jaw = JawSkin(model, share=0.5)
    carried = jaw.apply(opened.copy())
    rest, lip = model.vertices, _point(model, "lip_lower_outer")
    drop = rest[lip, 1] - opened[lip, 1]
    assert drop > 0.05                                               # the lower lip drops
    lowest = jaw.vertices[np.argmin(rest[jaw.vertices, 1])]         # the chin, under the mouth
    own = opened[lowest, 1] - rest[lowest, 1]
    assert own > -0.3 * drop                                         # the muscles hardly move it
    assert carried[lowest, 1] - rest[lowest, 1] == pytest.approx(-0.5 * drop)
    moved = carried[jaw.vertices, 1] - rest[jaw.vertices, 1]
    assert np.all(moved <= np.minimum(opened[jaw.vertices, 1] - rest[jaw.vertices, 1], 0) + 1e-12)
    kept = np.setdiff1d(np.arange(len(rest)), jaw.vertices)
    np.testing.assert_array_equal(carried[kept], opened[kept])       # the lips, corners, the rest
    np.testing.assert_array_equal(carried[:, ::2], opened[:, ::2])   # up and down only


def test_nothing_at_or_above_the_corners_line_is_carried(model):
    jaw = JawSkin(model)
    rest = model.vertices
    corner_y = 0.5 * (rest[_point(model, "mouth_r_corner"), 1] + rest[_point(model, "mouth_l_corner"), 1])
    assert len(jaw.vertices) > 10
    assert np.all(rest[jaw.vertices, 1] < corner_y)
    lips = np.concatenate([model.rows[n] for n in model.rows if n.startswith("lip_")])
    assert not np.isin(jaw.vertices, lips).any() and not np.isin(jaw.vertices, model.feature_points).any()


def test_a_closed_or_pursed_mouth_moves_nothing(model):
    jaw = JawSkin(model)
    for p in (P.from_dict({}), P.from_dict({"orbicularis_oris_vertical": -1.0})):
        deformed = Deformer(model).apply(p)
        np.testing.assert_array_equal(jaw.apply(deformed.copy()), deformed)


def test_the_renderer_leaves_the_jaw_off_unless_asked():
    assert jaw_skin.JAW is False


def test_a_held_outline_is_not_carried_and_the_carry_fades_near_it(model):
    held, carried = JawSkin(model, outline=False), JawSkin(model)
    outline = np.asarray(model.rows["outline"])
    assert np.isin(carried.vertices, outline).any()
    assert not np.isin(held.vertices, outline).any()
    common = np.intersect1d(held.vertices, carried.vertices)
    w_held = held.weights[np.searchsorted(held.vertices, common)]
    w_carried = carried.weights[np.searchsorted(carried.vertices, common)]
    assert np.all(w_held <= w_carried + 1e-12) and (w_held < w_carried - 1e-6).any()


def test_held_takes_the_jaws_drop_back_out_for_the_photo_around_the_face(model):
    opened = Deformer(model).apply(P.from_dict({"orbicularis_oris_vertical": 1.0}))
    outline = np.asarray(model.rows["outline"])
    jaw, following = JawSkin(model), JawSkin(model, skirt=True)
    assert jaw.skirt_follows is jaw_skin.SKIRT_FOLLOWS is False
    carried = jaw.apply(opened.copy())
    assert (carried[outline, 1] < opened[outline, 1] - 1e-3).any()            # the chin's edge drops
    np.testing.assert_allclose(jaw.held(carried, outline), opened[outline], atol=1e-12)
    # a layer after the jaw that moves the outline across still reaches the photo around it
    carried[outline, 0] += 0.01
    np.testing.assert_allclose(jaw.held(carried, outline)[:, 0], opened[outline, 0] + 0.01, atol=1e-12)
    assert not np.shares_memory(jaw.held(carried, outline), carried)
    following.apply(opened.copy())
    np.testing.assert_array_equal(following.held(carried, outline), carried[outline])
    jaw.apply(Deformer(model).apply(P.from_dict({})))                          # closed: nothing to take out
    np.testing.assert_array_equal(jaw.held(carried, outline), carried[outline])


@pytest.mark.skipif(not D.available(), reason="../shared/data is absent")
def test_a_posed_photos_skirt_stays_under_a_dropped_jaw_unless_it_follows():
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    target = load_target(D.DATA / "photos" / "astronaut.png")
    pose, opened = np.array([0, 0, 0, 0, 0, 1.0]), P.from_dict({"orbicularis_oris_vertical": 1.0})
    rings = {}
    for name, opts in (("off", {}), ("held", {"jaw": True}), ("follows", {"jaw": True, "jaw_options": {"skirt": True}})):
        r = TargetRenderer((128, 128), target, samples=0, **opts)
        calls = []
        frame = r.head.frame
        r.head.frame = lambda v, p, o=None: calls.append(frame(v, p, o)[1].copy()) or frame(v, p, o)
        r.render(opened, pose)
        rings[name] = calls[0]
    np.testing.assert_allclose(rings["held"], rings["off"], atol=1e-6)
    assert np.abs(rings["follows"] - rings["off"]).max() > 1e-3
