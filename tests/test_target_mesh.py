"""A photo target's mesh: its chin (`model.chin`), its lips' rows in order
(`target.ordered_lip_rows`), its folds smoothed out (`render.unfold`) and the mouth's
bowl held behind the lips (`render.cavity`)."""
from dataclasses import replace

import numpy as np
import pytest

from streamface import params as P
from streamface.model.chin import chin_depth, with_chin
from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.model.fitting import fit_neutral
from streamface.points import POINT_INDEX
from streamface.render.cavity import FollowingCavity
from streamface.render.unfold import Unfold
from streamface.target import MID_ROW_MARGIN, ordered_lip_rows
from streamface.vision.shape import MEAN_SHAPE

import shared_data as D

needs_data = pytest.mark.skipif(not D.available(), reason="needs ../shared/data")


def _high_mouth():
    """A face whose mouth and lower lip sit 0.15 eye distances higher than the mean's."""
    pts = MEAN_SHAPE.copy()
    for n in ("mouth_r_corner", "mouth_l_corner", "lip_upper_outer", "lip_lower_outer", "lip_upper_inner",
              "lip_lower_inner"):
        pts[POINT_INDEX[n], 1] += 0.15
    return fit_neutral(load_generic(), pts)


def _areas(v, tris):
    a, b, c = (v[tris[:, k], :2] for k in range(3))
    return (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])


def test_a_squeezed_chin_is_stretched_to_the_generic_depth_below_the_lip_only():
    model = _high_mouth()
    want = chin_depth(model.generic) * abs(model.prealign[0])
    assert chin_depth(model) < 0.8 * want                     # the fit squeezed the chin up
    out = with_chin(model)
    assert chin_depth(out) == pytest.approx(want)
    line = model.vertices[model.feature_points[POINT_INDEX["lip_lower_outer"]], 1]
    above = model.vertices[:, 1] >= line
    assert np.array_equal(out.vertices[above], model.vertices[above])     # the lips and above stay
    assert np.array_equal(out.vertices[:, [0, 2]], model.vertices[:, [0, 2]])
    assert (out.vertices[~above, 1] < model.vertices[~above, 1]).all()
    assert (np.sign(_areas(out.vertices, out.triangles)) == np.sign(_areas(model.vertices, model.triangles))).all()
    cav = out.parts["mouth_cavity"].vertices
    assert cav[:, 1].min() < model.parts["mouth_cavity"].vertices[:, 1].min()   # the parts go with it
    assert with_chin(out) is out or np.array_equal(with_chin(out).vertices, out.vertices)   # deep enough: kept


def test_a_chin_already_deep_enough_is_left_alone():
    model = fit_neutral(load_generic(), MEAN_SHAPE)
    deeper = model
    if chin_depth(model) < chin_depth(model.generic) * abs(model.prealign[0]):
        deeper = with_chin(model)
    assert with_chin(deeper) is deeper


def test_the_lips_middle_rows_lie_between_their_inner_and_outer_rows():
    model = fit_neutral(load_generic(), MEAN_SHAPE)
    v = model.vertices.copy()
    inner, mid, outer = (np.asarray(model.rows[f"lip_upper_{k}"]) for k in ("inner", "mid", "outer"))
    v[mid[5], 1] = v[outer[5], 1] + 0.02                       # the middle row crossed over its outer row
    crossed = ordered_lip_rows(replace(model, vertices=v))
    y = crossed.vertices[:, 1]
    height = y[outer[1:-1]] - y[inner[1:-1]]
    share = (y[mid[1:-1]] - y[inner[1:-1]]) / height
    assert (share >= MID_ROW_MARGIN - 1e-9).all() and (share <= 1 - MID_ROW_MARGIN + 1e-9).all()
    unchanged = np.setdiff1d(np.arange(len(v)), mid[1:-1])
    assert np.array_equal(crossed.vertices[unchanged], v[unchanged])


def test_unfolding_turns_folded_triangles_back_and_keeps_the_feature_points():
    model = fit_neutral(load_generic(), MEAN_SHAPE)
    unfold = Unfold(model)
    rest = model.vertices.copy()
    assert not len(unfold.folded(rest))
    assert np.array_equal(unfold.apply(rest.copy()), rest)            # nothing folded: nothing moves
    folded = rest.copy()
    lower = np.asarray(model.rows["lip_lower_outer"])[4:11]
    folded[lower, 1] -= 0.12                                   # the lower lip pulled down past the skin below
    n = len(unfold.folded(folded))
    assert n > 0
    out = unfold.apply(folded.copy())
    assert len(unfold.folded(out)) < n
    fp = model.feature_points
    assert np.array_equal(out[fp], folded[fp])


def test_the_bowl_stays_within_its_margin_of_the_opening():
    model = fit_neutral(load_generic(), MEAN_SHAPE)
    deformer = Deformer(model)
    opened = deformer.apply(P.from_dict({"orbicularis_oris_vertical": 0.6}))
    free = FollowingCavity(model, margin=None).vertices(opened).copy()
    held = FollowingCavity(model, margin=0.04).vertices(opened)
    lo = opened[model.rows["lip_lower_inner"], 1].min()
    r, l = (opened[model.feature_points[POINT_INDEX[f"mouth_{s}_corner"]], 0] for s in "rl")
    assert free[:, 1].min() < lo - 0.1                          # as built, the bowl reaches under the chin
    assert held[:, 1].min() >= lo - 0.04 - 1e-9
    assert held[:, 0].min() >= r - 0.04 - 1e-9 and held[:, 0].max() <= l + 0.04 + 1e-9
    assert np.array_equal(held[:, 2], free[:, 2])


@needs_data
def test_the_shared_photos_fit_with_their_chins_and_no_folded_lips():
    from streamface.target import load_target
    generic = load_generic()
    for name in ("astronaut.png", "obama.jpg", "franck_neutral.png"):
        t = load_target(D.DATA / "photos" / name)
        assert chin_depth(t.model) >= 0.3                      # 0.08-0.19 before
        flipped = np.sign(_areas(t.model.vertices, t.model.triangles)) != np.sign(_areas(generic.vertices,
                                                                                          generic.triangles))
        assert not flipped.any(), name                         # the astronaut's lips: 10 folded before
