"""The brow sheet: the frontalis muscles lift the whole brow smoothly (shared zones)."""
import numpy as np
import pytest

from streamface import params as P
from streamface.model.brows import LOWERER, LOWERER_OUTER, SHEET, SHEET_CHANNELS, brow_sheet
from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.points import POINT_INDEX


def lift(deformer, values):
    return deformer.apply(P.from_dict(values)) - deformer.model.vertices


def brow_band(model, side, sign):
    """Vertices within 0.02 of the brow line between the inner and outer brow points."""
    v, fp = model.vertices, model.feature_points
    pts = np.array([v[fp[POINT_INDEX[f"brow_{side}_{k}"]], :2] for k in ("inner", "mid", "outer")])
    ax = sign * v[:, 0]
    on = (ax >= abs(pts[0, 0])) & (ax <= abs(pts[2, 0]))
    return np.flatnonzero(on & (np.abs(v[:, 1] - np.interp(ax, np.abs(pts[:, 0]), pts[:, 1])) < 0.02))


@pytest.mark.parametrize("side, sign", [("r", -1.0), ("l", 1.0)])
def test_equal_frontalis_lift_the_whole_brow_evenly(side, sign):
    """All three frontalis of a side at 0.6: every vertex on the brow line rises by
    nearly the same height (the thesis's sectors left the vertices between them still)."""
    model = load_generic("shared")
    band = brow_band(model, side, sign)
    assert len(band) >= 6
    up = lift(Deformer(model), {f"{m}_{side}": 0.6 for m in SHEET})[band, 1]
    assert up.min() > 0.8 * up.max() > 0.04
    old = lift(Deformer(load_generic("exclusive")), {f"{m}_{side}": 0.6 for m in SHEET})[band, 1]
    assert old.min() < 0.2 * old.max()            # the sectors' gaps, for comparison


def test_the_lids_and_the_face_below_the_eyes_stay():
    model = load_generic("shared")
    v = model.vertices
    d = lift(Deformer(model), {f"{m}_{s}": 1.0 for m in SHEET for s in "rl"})
    lids = np.concatenate([model.rows[f"lid_upper_{s}"] for s in "rl"])
    assert np.abs(d[v[:, 1] < -0.05]).max() == 0.0
    assert np.abs(d[lids]).max() < 1e-9
    assert d[:, 1].max() > 0.08


def test_the_sheet_is_mirror_symmetric(mirror_index):
    model = load_generic("shared")
    sheet = {ch: (ids, vec) for ch, ids, vec in brow_sheet(model)}
    for m in SHEET:
        r, l = P.CHANNEL_INDEX[f"{m}_r"], P.CHANNEL_INDEX[f"{m}_l"]
        dr = np.zeros((model.n_vertices, 3))
        dl = np.zeros((model.n_vertices, 3))
        dr[sheet[r][0]] = sheet[r][1]
        dl[sheet[l][0]] = sheet[l][1]
        assert np.allclose(dl[mirror_index] * [-1, 1, 1], dr, atol=1e-12)


def test_only_the_shared_zones_have_the_sheet():
    """The thesis's zones (and Waters' overlapping ones) keep the frontalis' sectors."""
    assert SHEET_CHANNELS.sum() == 8
    m = P.CHANNEL_INDEX["frontalis_major_l"]
    for zones in ("exclusive", "overlap"):
        model = load_generic(zones)
        moving = np.abs(lift(Deformer(model), {"frontalis_major_l": 1.0})).sum(axis=1) > 0
        own = model.owner == m if zones == "exclusive" else model.members[:, m]
        assert moving.any() and not (moving & ~own).any()


@pytest.mark.parametrize("side", ["r", "l"])
def test_the_lowerer_lowers_the_whole_brow(side):
    """The corrugator lowers the middle and outer brow too (the thesis's channels
    could only lower the inner brow), the inner one most and pulled in."""
    model = load_generic("shared")
    fp = model.feature_points
    d = lift(Deformer(model), {f"{LOWERER}_{side}": 1.0})
    inner, mid, outer = (d[fp[POINT_INDEX[f"brow_{side}_{k}"]]] for k in ("inner", "mid", "outer"))
    full = model.linear.scale[P.CHANNEL_INDEX[f"{LOWERER}_{side}"]]
    assert mid[1] == pytest.approx(-LOWERER_OUTER * full) and outer[1] == pytest.approx(-LOWERER_OUTER * full)
    assert np.hypot(*inner[:2]) == pytest.approx(full) and abs(inner[0]) > 0.5 * full
    assert np.sign(inner[0]) == (1.0 if side == "r" else -1.0)          # toward the midline


def test_the_solver_weighs_only_the_brows_height():
    """The lsq solver's brow-x rows are zero, and no sphincter moves a brow point (so
    its Gauss-Newton step, which re-measures the sphincters' columns unweighted, adds
    nothing there): a frame whose brow points moved sideways only solves to rest."""
    from streamface.solve.solvers import MuscleSolver

    model = load_generic("shared")
    brows = model.feature_points[[POINT_INDEX[f"brow_{s}_{k}"] for s in "rl" for k in ("inner", "mid", "outer")]]
    J = Deformer(model).jacobian()
    assert np.abs(J[brows][:, :, P.N_LINEAR:]).max() == 0.0
    moved = model.vertices.copy()
    moved[brows, 0] += 0.03
    assert np.abs(MuscleSolver(model).solve(moved).params).max() < 1e-9
    lifted = model.vertices.copy()
    lifted[brows, 1] += 0.03
    assert MuscleSolver(model).solve(lifted).params[SHEET_CHANNELS].max() > 0.1
