"""The overlapping-zone variant of the face model against the thesis's exclusive zones."""
import numpy as np
import pytest

from streamface import params as P
from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.model.fitting import fit_neutral
from streamface.vision.shape import MEAN_SHAPE


@pytest.fixture(scope="module")
def overlap():
    return load_generic("overlap")


@pytest.fixture(scope="module")
def exclusive():
    return load_generic("exclusive")


def moved(deformer, p):
    return deformer.apply(p) - deformer.model.vertices


def test_members_cover_the_exclusive_zones(exclusive, overlap):
    model = exclusive
    assert overlap.zones == "overlap" and model.zones == "exclusive"
    for m in range(P.N_LINEAR):
        assert overlap.members[model.owner == m, m].all()
    for m in range(P.N_LINEAR, overlap.members.shape[1]):            # sphincters keep theirs
        assert np.array_equal(overlap.members[:, m], model.owner == m)
    midline = np.abs(overlap.vertices[:, 0]) < 1e-9
    sided = [m for m, name in enumerate(P.CHANNELS[: P.N_LINEAR]) if name.endswith(("_r", "_l"))]
    assert not overlap.members[np.ix_(midline, sided)].any()
    assert overlap.members[:, : P.N_LINEAR].sum(axis=1).max() > 1      # some vertices have two


def test_a_muscle_moves_its_own_zone_as_before_and_more(exclusive, overlap):
    model, deformer = exclusive, Deformer(exclusive)
    d_over = Deformer(overlap)
    for m in range(P.N_LINEAR):
        p = np.zeros(P.N_CHANNELS)
        p[m] = 0.8
        a, b = moved(deformer, p), moved(d_over, p)
        own = model.owner == m
        assert np.allclose(a[own], b[own])
        moving = np.linalg.norm(b, axis=1) > 1e-9
        assert moving.sum() >= (np.linalg.norm(a, axis=1) > 1e-9).sum()
        assert overlap.members[moving, m].all()


def test_overlapping_muscles_add_up(overlap):
    d = Deformer(overlap)
    rng = np.random.default_rng(3)
    a, b = np.zeros(P.N_CHANNELS), np.zeros(P.N_CHANNELS)
    a[: P.N_LINEAR] = rng.uniform(0, 0.5, P.N_LINEAR)
    b[: P.N_LINEAR] = rng.uniform(0, 0.5, P.N_LINEAR)
    assert np.allclose(moved(d, a + b), moved(d, a) + moved(d, b))


def test_more_channels_show_in_the_feature_points(model, exclusive, overlap):
    def seen(m):
        J = Deformer(m).jacobian()[m.feature_points, :2, :].reshape(-1, P.N_CHANNELS)
        return int((np.abs(J).max(axis=0) > 1e-9).sum())
    assert model.zones == "shared"
    assert seen(exclusive) == 12
    assert seen(model) == 16          # the angular depressors and the corrugators join
    assert seen(overlap) == 16


def test_a_personal_model_keeps_its_generic_zones(overlap):
    pts = MEAN_SHAPE * 1.05 + [0.01, -0.02]
    personal = fit_neutral(overlap, pts)
    assert personal.zones == "overlap"
    assert Deformer(personal).n_entries == Deformer(overlap).n_entries


def test_unknown_zones_are_refused():
    with pytest.raises(ValueError, match="zones"):
        load_generic("sideways")


def test_retargeter_solves_with_the_targets_zones():
    from streamface.pipeline.retargeter import Retargeter
    from streamface.render.target_renderer import TargetRenderer
    for zones in ("exclusive", "overlap"):
        rt = Retargeter(TargetRenderer((96, 96), samples=0, zones=zones))
        assert rt._generic.zones == zones
