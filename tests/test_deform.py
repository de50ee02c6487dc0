import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from streamface import params as P
from streamface.model import _kernels as K
from streamface.model import _reference as ref
from streamface.model.brows import SHEET_CHANNELS, brow_sheet
from streamface.model.deform import Deformer
from streamface.model.face import MUSCLES, N_MUSCLES
from streamface.model.zones import SHARED_LINEAR, shared_zones
from streamface.points import POINT_INDEX, POINT_NAMES

SHARED_INDEX = {P.CHANNEL_INDEX[n] for n in SHARED_LINEAR}

CH = P.CHANNEL_INDEX


def one(name, value=1.0):
    return P.from_dict({name: value})


@settings(max_examples=60, deadline=None)
@given(arrays(np.float64, 22, elements=st.one_of(st.floats(-2.5, 2.5),
                                                  st.sampled_from([np.nan, np.inf, -np.inf]))))
def test_kernel_equals_numpy_oracle(model, deformer, p):
    assert np.allclose(deformer.apply(p), ref.deform(model, p), atol=1e-12)


def test_a_restricted_deformer_gives_the_whole_models_rows_bit_for_bit(model, deformer):
    from streamface.model.face import load_generic
    from streamface.solve.frame import FrameSolver
    personal = FrameSolver(model.vertices[model.feature_points, :2] * [90, -90] + [200, 150],
                           load_generic("overlap")).neutral            # a personal model, overlapping zones
    rng = np.random.default_rng(5)
    for d in (deformer, Deformer(personal)):
        ids = rng.permutation(len(d.model.vertices))[:40]
        sub = d.restricted(ids)
        assert sub.n_entries < d.n_entries / 5
        for _ in range(20):
            p = rng.uniform(P.LOWER - 0.3, P.UPPER + 0.3)           # past the limits too
            assert np.array_equal(sub.apply(p), d.apply(p)[ids])
    with pytest.raises(ValueError):
        deformer.restricted([3, 3])


def test_falloff_matches_eq_2_1():
    r1, r2 = 0.4, 0.7
    for d, expect in ((0.0, 0.0), (r1, 1.0), (r2, 0.0), (0.2, math.cos(0.5 * math.pi / 2)),
                      (0.55, math.cos(0.5 * math.pi / 2)), (0.9, 0.0)):
        assert K.falloff(d, r1, r2) == pytest.approx(expect, abs=1e-12)
        assert ref.falloff(d, r1, r2) == pytest.approx(expect, abs=1e-12)


def test_linear_basis_on_a_single_muscle():
    """Vertices on the muscle axis at |V| = R1/2, R1, R2 and past R2 move c*scale*r toward the fixed end."""
    fixed, skin = np.array([0.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0])
    r1, r2, scale = 0.6, 1.0, 0.1
    v = np.array([[0.3, 0, 0], [0.6, 0, 0], [1.0, 0, 0], [1.2, 0, 0], [0.6, 0.6, 0]], float)
    owner = np.zeros(len(v), np.int32)
    F = np.zeros((18, 3)); S = np.tile([1.0, 0, 0], (18, 1))
    F[0], S[0] = fixed, skin
    args = (np.cos(np.radians(np.full(18, 20.0))), np.full(18, r1), np.full(18, r2), np.full(18, scale),
            np.zeros((3, 2)), np.zeros(3), np.ones((3, 3)), np.full((3, 3), 2.0), np.zeros((3, 2)), np.zeros(3))
    ev, ech = np.empty(10, np.int32), np.empty(10, np.int32)
    evec, elim = np.empty((10, 3)), np.empty(10)
    e = K.build_basis(v, owner, F, S, *args, ev, ech, evec, elim)
    assert list(ev[:e]) == [0, 1]            # R2 and beyond give r = 0; 45 degrees is outside beta
    assert evec[0, 0] == pytest.approx(-scale * math.cos(0.5 * math.pi / 2))
    assert evec[1, 0] == pytest.approx(-scale)          # r = 1 at R1, toward the fixed end
    assert np.allclose(evec[:e, 1:], 0)


def test_zero_parameters_leave_the_mesh_unchanged(model, deformer):
    assert np.array_equal(deformer.apply(P.zeros()), model.vertices)


def test_vertices_outside_every_zone_never_move(model, deformer):
    rng = np.random.default_rng(1)
    free = model.owner < 0
    for _, ids, _ in brow_sheet(model):          # the brow sheet moves some forehead vertices no muscle owns
        free[ids] = False
    assert free.sum() > 50
    for _ in range(20):
        v = deformer.apply(rng.uniform(P.LOWER, P.UPPER))
        assert np.array_equal(v[free], model.vertices[free])


def test_each_muscle_moves_only_its_own_zone_and_its_shared_one(model, deformer):
    shared = dict(shared_zones(model))
    sheet = {ch: ids for ch, ids, _ in brow_sheet(model)}
    assert {MUSCLES[m] for m in shared} == set(SHARED_LINEAR) | {"orbicularis_oris"}
    radial = P.CHANNEL_INDEX["orbicularis_oris_radial"]
    for ch in range(P.N_CHANNELS):
        m = min(ch, N_MUSCLES - 1)
        moved = np.linalg.norm(deformer.apply(one(P.CHANNELS[ch], 0.8)) - model.vertices, axis=1) > 0
        assert moved.any(), P.CHANNELS[ch]
        beyond = moved & (model.owner != m)
        allowed = np.zeros(len(moved), bool)
        if ch in shared or ch == radial:
            allowed[shared[m]] = True
        if SHEET_CHANNELS[ch]:                   # the frontalis move the brow sheet, not their sectors
            allowed[sheet[ch]] = True
            assert moved[sheet[ch]].any() and not (moved & ~allowed).any(), P.CHANNELS[ch]
            continue
        assert not (beyond & ~allowed).any(), P.CHANNELS[ch]
        assert beyond.any() == (ch in SHARED_INDEX or ch == radial), P.CHANNELS[ch]


def test_shared_muscles_move_the_features_they_lower(model, deformer):
    fp = dict(zip(POINT_NAMES, model.feature_points))
    for side in "rl":
        down = deformer.apply(one(f"angular_depressor_{side}", 1.0)) - model.vertices
        assert down[fp[f"mouth_{side}_corner"], 1] < -0.02
        frown = deformer.apply(one(f"corrugator_{side}", 1.0)) - model.vertices
        assert frown[fp[f"brow_{side}_inner"], 1] < -0.02


def test_radial_mouth_moves_the_corners_beyond_its_own_zone(model, deformer):
    # the radial model acts over its whole elliptical zone, whoever owns a vertex there:
    # a pucker narrows the mouth by twice the gain, a stretch widens it as much
    sp = model.sphincters
    corners = [model.feature_points[POINT_INDEX[n]] for n in ("mouth_r_corner", "mouth_l_corner")]
    assert (model.owner[corners] != N_MUSCLES - 1).all()
    width = lambda v: abs(v[corners[1], 0] - v[corners[0], 0])   # noqa: E731
    w0 = width(model.vertices)
    for c in (1.0, -1.0):
        change = width(deformer.apply(one("orbicularis_oris_radial", c))) - w0
        assert change == pytest.approx(-2 * c * sp.radial_gain[2], rel=0.15)
    moved = np.linalg.norm(deformer.apply(one("orbicularis_oris_radial", 0.8)) - model.vertices, axis=1) > 0
    dx, dy = ref.centre_offsets(model.vertices, sp.centre[2], sp.slope[2])
    b2 = np.where(dy > 0, sp.outer[2, 1], sp.outer[2, 2])
    assert ((dx / sp.outer[2, 0]) ** 2 + (dy / b2) ** 2 <= 1.0 + 1e-9)[moved].all()


def test_contraction_moves_each_linear_mp_toward_its_fixed_end(model, deformer):
    lm = model.linear
    for m in range(P.N_LINEAR):
        mp = model.muscle_points[m]
        v = deformer.apply(one(P.CHANNELS[m], 1.0))
        before = np.linalg.norm(model.vertices[mp] - lm.fixed[m])
        after = np.linalg.norm(v[mp] - lm.fixed[m])
        assert before - after > 0.5 * lm.scale[m], P.CHANNELS[m]


def test_sphincter_signs(model, deformer):
    mp = dict(zip(P.CHANNELS, model.muscle_points))
    y0 = model.vertices[:, 1]
    for eye in ("orbicularis_oculi_r", "orbicularis_oculi_l"):
        assert deformer.apply(one(eye, 1.0))[mp[eye], 1] < y0[mp[eye]]          # upper lid down: closes
        assert deformer.apply(one(eye, -1.0))[mp[eye], 1] > y0[mp[eye]]         # wider
    v = "orbicularis_oris_vertical"
    assert deformer.apply(one(v, 1.0))[mp[v], 1] > y0[mp[v]]                     # upper lip up: opens
    r = "orbicularis_oris_radial"
    c = model.sphincters.centre[2]
    dist = lambda verts: np.linalg.norm(verts[mp[r], :2] - c)   # noqa: E731
    assert dist(deformer.apply(one(r, 1.0))) < dist(model.vertices) < dist(deformer.apply(one(r, -1.0)))


def test_mirrored_muscles_give_mirrored_displacements(model, deformer, mirror_index):
    rng = np.random.default_rng(7)
    for _ in range(10):
        p = rng.uniform(P.LOWER, P.UPPER)
        d = deformer.apply(p) - model.vertices
        dm = deformer.apply(P.mirror(p)) - model.vertices
        assert np.allclose(dm[mirror_index] * [-1, 1, 1], d, atol=1e-12)


@pytest.mark.parametrize("side", ["r", "l"])
def test_eye_closes_fully_at_plus_one_without_rows_crossing(model, deformer, side):
    up, lo = model.rows[f"lid_upper_{side}"], model.rows[f"lid_lower_{side}"]
    s = 0 if side == "r" else 1
    centre, slope = model.sphincters.centre[s], model.sphincters.slope[s]
    for c in np.linspace(0, 1, 21):
        v = deformer.apply(one(f"orbicularis_oculi_{side}", c))
        gap = np.interp(v[lo, 0], v[up, 0][::-1] if v[up, 0][0] > v[up, 0][-1] else v[up, 0],
                        v[up, 1][::-1] if v[up, 0][0] > v[up, 0][-1] else v[up, 1]) - v[lo, 1]
        assert (gap >= -1e-12).all(), f"lids cross at c={c:.2f}"
    line = lambda x: centre[1] + slope * (x - centre[0])   # noqa: E731
    assert np.allclose(v[up, 1], line(v[up, 0])) and np.allclose(v[lo, 1], line(v[lo, 0])), "lids meet at +1"
    # the eye aspect ratio collapses: what is left is the horizontal offset of p2/p6, p3/p5
    from streamface.points import EYE_L, EYE_R
    ids = model.feature_points[list(EYE_R if side == "r" else EYE_L)]

    def ear(verts):
        e = verts[ids, :2]
        return (np.linalg.norm(e[1] - e[5]) + np.linalg.norm(e[2] - e[4])) / (2 * np.linalg.norm(e[0] - e[3]))
    assert ear(model.vertices) > 0.25 and ear(v) < 0.2 * ear(model.vertices)


def test_mouth_opens_at_plus_one(model, deformer):
    up, lo = model.rows["lip_upper_inner"], model.rows["lip_lower_inner"]
    gaps = []
    for c in np.linspace(0, 1, 11):
        v = deformer.apply(one("orbicularis_oris_vertical", c))
        g = v[up[1:-1], 1] - v[lo[1:-1], 1]
        assert (g > 0).all()
        gaps.append(g.max())
    assert np.all(np.diff(gaps) > 0) and gaps[-1] > 0.2       # opens steadily, to a fifth of the eye distance
    # lip rows keep their order: inner, mid, outer for each lip
    for lip, sign in (("upper", 1), ("lower", -1)):
        rows = [v[model.rows[f"lip_{lip}_{k}"][1:-1], 1] for k in ("inner", "mid", "outer")]
        assert (sign * (rows[1] - rows[0]) > 0).all() and (sign * (rows[2] - rows[1]) > 0).all()


def test_out_of_range_is_clamped_and_non_finite_is_neutral(model, deformer):
    assert np.array_equal(deformer.apply(one("zygomatic_major_r", 5.0)), deformer.apply(one("zygomatic_major_r", 1.0)))
    assert np.array_equal(deformer.apply(one("zygomatic_major_r", -1.0)), model.vertices)
    assert np.array_equal(deformer.apply(one("corrugator_l", np.nan)), model.vertices)
    with pytest.raises(ValueError):
        deformer.apply(np.zeros(5))


def test_jacobian_is_the_linear_part(model, deformer):
    J = deformer.jacobian()
    p = np.random.default_rng(3).uniform(0, 0.3, 22)
    p[[18, 19, 21]] = 0.0                  # the eyes and the pucker stop at their limits
    assert np.allclose(deformer.apply(p) - model.vertices, J @ p, atol=1e-12)


def test_muscle_names_cover_channels():
    assert MUSCLES[:18] == P.CHANNELS[:18] and len(MUSCLES) == 21
