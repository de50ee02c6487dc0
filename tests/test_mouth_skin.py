"""The skin around the mouth drawn carried with the mouth's corners (`render.mouth_skin`)."""
import numpy as np
import pytest

from streamface import params as P
from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.model.fitting import fit_neutral
from streamface.points import POINT_INDEX
from streamface.render.mouth_skin import ABOVE, OUTLINE_MARGIN, REACH, MouthSkin
from streamface.vision.shape import MEAN_SHAPE


@pytest.fixture(scope="module")
def model():
    return fit_neutral(load_generic(), MEAN_SHAPE)


def _corner(model, side):
    return int(model.feature_points[POINT_INDEX[f"mouth_{side}_corner"]])


def test_a_stretch_carries_the_skin_beside_the_corners_out_with_them(model):
    stretched = Deformer(model).apply(P.from_dict({"orbicularis_oris_radial": -1.0}))
    skin = MouthSkin(model)
    carried = skin.apply(stretched.copy())
    r, rest = _corner(model, "r"), model.vertices
    corner = stretched[r, 0] - rest[r, 0]
    assert corner < -0.03                                            # the right corner goes right
    # the skin around the right corner (the lips' rows hold the nearest 0.07 eye distances)
    near = np.linalg.norm(rest[skin.vertices, :2] - rest[r, :2], axis=1) < 0.13
    beside, weight = skin.vertices[near], skin.weights[near]
    assert len(beside) >= 5 and weight.min() > 0.6
    s = np.clip((rest[beside, 0] - rest[r, 0]) / (rest[_corner(model, "l"), 0] - rest[r, 0]), 0, 1)
    own = stretched[beside, 0] - rest[beside, 0]
    now = carried[beside, 0] - rest[beside, 0]
    assert (np.abs(own) < 0.3 * abs(corner)).sum() >= 4             # the muscles leave most of it behind
    assert np.all(now <= weight * (1 - 2 * s) * corner + 1e-9)      # carried: at least its share of the way
    assert np.all(now <= np.minimum(own, 0) + 1e-9)                  # and never less far than its own
    lips = np.concatenate([model.rows[n] for n in model.rows if n.startswith("lip_")])
    kept = np.r_[lips, model.feature_points]
    assert np.array_equal(carried[kept], stretched[kept])            # lips and points stay
    others = np.setdiff1d(np.arange(len(rest)), skin.vertices)
    assert np.array_equal(carried[others], stretched[others])


def test_the_outline_beside_the_mouth_is_carried_unless_held(model):
    stretched = Deformer(model).apply(P.from_dict({"orbicularis_oris_radial": -1.0}))
    outline = np.asarray(model.rows["outline"])
    carried = MouthSkin(model).apply(stretched.copy())
    rest = model.vertices
    r = rest[_corner(model, "r")]
    near = outline[np.linalg.norm(rest[outline, :2] - r[:2], axis=1) < 0.8 * REACH]
    assert len(near) >= 1
    assert np.all(carried[near, 0] < stretched[near, 0] - 1e-4)      # out with the right corner
    held = MouthSkin(model, outline=False)
    assert not np.isin(outline, held.vertices).any()
    edge = rest[outline, :2]
    to_edge = np.linalg.norm(rest[held.vertices, None, :2] - edge[None], axis=2).min(axis=1)
    assert np.all(held.weights <= to_edge / OUTLINE_MARGIN + 1e-9)  # fading to nothing at it
    assert np.array_equal(held.apply(stretched.copy())[outline], stretched[outline])


def test_the_carry_ends_at_its_reach_and_spares_the_nose(model):
    skin = MouthSkin(model)
    rest = model.vertices[:, :2]
    r, l = rest[_corner(model, "r")], rest[_corner(model, "l")]
    moved = rest[skin.vertices]
    s = np.clip((moved[:, 0] - r[0]) / (l[0] - r[0]), 0, 1)
    off = moved - (r + s[:, None] * (l - r))
    assert np.all(np.hypot(off[:, 0], np.where(off[:, 1] > 0, ABOVE, 1.0) * off[:, 1]) < REACH)
    assert np.all(skin.weights > 0) and np.all(skin.weights <= 1)
    nostrils = [int(model.feature_points[POINT_INDEX[n]]) for n in ("nostril_r", "nostril_l")]
    high = rest[:, 1] > max(rest[nostrils, 1]) + 0.02                # above the nostrils: never carried
    assert not np.isin(np.flatnonzero(high), skin.vertices).any()
    smaller = MouthSkin(model, reach=0.5 * REACH)
    assert set(smaller.vertices) < set(skin.vertices)


def test_the_rest_pose_stays_and_a_smile_lifts_the_skin_by_the_corners_only_if_asked(model):
    deformer = Deformer(model)
    skin = MouthSkin(model, vertical=True)
    rest = deformer.apply(P.zeros())
    assert np.allclose(skin.apply(rest.copy()), rest)                # nothing moved: nothing carried
    smile = deformer.apply(P.from_dict({"zygomatic_major_r": 1.0, "zygomatic_major_l": 1.0}))
    across = MouthSkin(model).apply(smile.copy())                    # the default: across only
    assert np.array_equal(across[:, 1:], smile[:, 1:]) and not np.array_equal(across, smile)
    carried = skin.apply(smile.copy())
    r = _corner(model, "r")
    assert smile[r, 1] - model.vertices[r, 1] > 0.01                 # the corner rises
    near = skin.vertices[np.linalg.norm(model.vertices[skin.vertices, :2] - model.vertices[r, :2], axis=1) < 0.13]
    assert np.all(carried[near, 1] >= smile[near, 1] - 1e-9)         # the skin by it rises at least as far
    assert (carried[near, 1] - smile[near, 1]).max() > 0.003
