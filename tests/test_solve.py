import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from streamface import expressions as E
from streamface import params as P
from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.model.fitting import ExpressionFitter, fit_neutral, tps_weights
from streamface.points import PARTS, POINT_INDEX
from streamface.solve import _kernels as K
from streamface.solve import _reference as R
from streamface.solve.frame import FrameSolver
from streamface.solve.normalize import DegenerateFrame, mouth_model, normalize_points
from streamface.solve.solvers import MuscleSolver
from streamface.vision.shape import MEAN_SHAPE, Similarity


def to_image(model_pts, sim=Similarity(70.0, 0.0, 200.0, 150.0)):
    return sim.to_image(model_pts)


@settings(max_examples=40, deadline=None)
@given(st.floats(-15, 15), st.floats(0.7, 1.4), st.floats(-80, 80), st.floats(-80, 80))
def test_normalisation_removes_roll_scale_and_shift(deg, scale, dx, dy):
    base = normalize_points(to_image(MEAN_SHAPE))
    sim = Similarity(70.0 * scale, np.radians(deg), 200.0 + dx, 150.0 + dy)
    assert np.allclose(normalize_points(sim.to_image(MEAN_SHAPE)), base, atol=1e-9)
    assert np.allclose(base[POINT_INDEX["eye_r_outer"]], [-0.5, 0.0]) and np.allclose(base[POINT_INDEX["eye_l_outer"]], [0.5, 0.0])


def test_degenerate_frames_are_rejected():
    pts = to_image(MEAN_SHAPE)
    pts[POINT_INDEX["eye_l_outer"]] = pts[POINT_INDEX["eye_r_outer"]]
    with pytest.raises(DegenerateFrame):
        normalize_points(pts)
    pts[POINT_INDEX["eye_l_outer"]] = np.nan
    with pytest.raises(DegenerateFrame):
        normalize_points(pts)


@pytest.mark.parametrize("ratio, expect", [(0.6, "radial"), (0.66, "radial"), (0.67, "vertical"), (1.0, "vertical"),
                                           (1.33, "vertical"), (1.34, "radial"), (1.6, "radial")])
def test_mouth_decision_switches_at_two_thirds_and_four_thirds(ratio, expect):
    neutral = MEAN_SHAPE.copy()
    expr = MEAN_SHAPE.copy()
    for name in ("mouth_r_corner", "mouth_l_corner"):
        expr[POINT_INDEX[name], 0] *= ratio
    assert mouth_model(neutral, expr) == expect


def test_fitting_puts_the_feature_points_on_the_points(model):
    rng = np.random.default_rng(0)
    pts = MEAN_SHAPE * [1.08, 0.93] + [0.03, -0.02] + rng.normal(0, 0.015, MEAN_SHAPE.shape)
    A = fit_neutral(model, pts)
    assert np.allclose(A.vertices[A.feature_points, :2], pts, atol=1e-9)
    assert np.array_equal(A.vertices[:, 2], model.vertices[:, 2])            # z unchanged
    fitter = ExpressionFitter(A)
    assert np.allclose(fitter.fit(pts), A.vertices, atol=1e-12)
    expr = pts + rng.normal(0, 0.02, pts.shape)
    assert np.allclose(fitter.fit(expr)[A.feature_points, :2], expr, atol=1e-9)


def test_tps_reproduces_affine_motion_exactly():
    rng = np.random.default_rng(1)
    ctrl = rng.uniform(-1, 1, (26, 2))
    targets = rng.uniform(-1, 1, (200, 2))
    M = np.array([[1.1, 0.2], [-0.1, 0.9]])
    disp = ctrl @ M.T + [0.3, -0.2] - ctrl
    moved = targets + tps_weights(ctrl, targets) @ disp
    assert np.allclose(moved, targets @ M.T + [0.3, -0.2], atol=1e-9)


@pytest.mark.parametrize("method", ["thesis", "lsq"])
def test_neutral_against_itself_gives_zero(model, method):
    r = MuscleSolver(model).solve(model.vertices, method)
    assert np.abs(r.params).max() < 1e-9


def test_lsq_recovers_presets_from_the_deformed_model(model, deformer):
    # lsq observes the feature points only: every channel that moves one comes back,
    # and the feature points re-projected from the solution are the observed ones (with
    # a light ridge: the default's 5e-2 trades exactness for stillness on noisy points;
    # every point weighed alike: the default's light outer lips trade it too)
    # ("lsq" takes the mouth's common vertical shift out: one observation fewer, so the
    # light ridge pulls the corner channels a little further, up to 0.034 on surprise)
    # (no dead zone: it may leave a small channel out by design, see the dead zone's test)
    s = MuscleSolver(model, ridge=1e-3, point_weights=np.ones(len(POINT_INDEX)), deadzone=0.0)
    fp = model.feature_points
    J = deformer.jacobian()[fp, :2, :].reshape(-1, P.N_CHANNELS)
    seen = np.abs(J).max(axis=0) > 1e-9
    assert seen.sum() == 16
    for name in ("happiness", "sadness", "surprise", "fear", "anger", "disgust", "mouth_open", "pucker"):
        p = E.preset(name)
        v = deformer.apply(p)
        for method, tol in (("lsq-anchored", 0.02), ("lsq", 0.04)):
            r = s.solve(v, method).params
            assert np.abs(r - p)[seen].max() < tol, (name, method)
            assert np.abs(deformer.apply(r)[fp, :2] - v[fp, :2]).max() < 2e-3, (name, method)


def test_light_outer_lips_still_reproduce_the_presets(model, deformer):
    from streamface.solve.solvers import LIGHT_OUTER_LIPS
    s = MuscleSolver(model, ridge=1e-3, point_weights=LIGHT_OUTER_LIPS)
    fp = model.feature_points
    for name in ("happiness", "surprise", "anger", "mouth_open", "pucker"):
        v = deformer.apply(E.preset(name))
        r = s.solve(v, "lsq").params
        assert np.abs(deformer.apply(r)[fp, :2] - v[fp, :2]).max() < 1e-2, name


def test_outer_lips_alone_hardly_open_the_solved_mouth(model):
    # thicker-looking lips (the outer lip points apart, the inner lips still): with
    # light outer lips the mouth opens less than when every point weighs alike
    v = model.vertices.copy()
    fp = model.feature_points
    v[fp[POINT_INDEX["lip_upper_outer"]], 1] += 0.03
    v[fp[POINT_INDEX["lip_lower_outer"]], 1] -= 0.06
    k = P.CHANNEL_INDEX["orbicularis_oris_vertical"]
    from streamface.solve.solvers import LIGHT_OUTER_LIPS
    light = MuscleSolver(model, point_weights=LIGHT_OUTER_LIPS).solve(v, "lsq").params[k]
    even = MuscleSolver(model, point_weights=np.ones(len(POINT_INDEX))).solve(v, "lsq").params[k]
    assert even > 0.1 and light < 0.5 * even


def test_thesis_solver_is_exact_for_positive_linear_muscles():
    # the thesis's method on the thesis's zones (the shared zones' brow sheet lets a
    # frontalis move its neighbours' muscle points a little)
    model = load_generic("exclusive")
    deformer = Deformer(model)
    p = E.preset("surprise")
    r = MuscleSolver(model).solve(deformer.apply(p), "thesis", "vertical")
    assert np.abs(r.params - p).max() < 1e-6
    # ...and loses the sign of a stretch, as published
    p = E.preset("happiness")
    r = MuscleSolver(model).solve(deformer.apply(p), "thesis", "radial")
    assert r.params[P.CHANNEL_INDEX["orbicularis_oris_radial"]] > 0 > p[P.CHANNEL_INDEX["orbicularis_oris_radial"]]


def frame_points(model, deformer, p, sim):
    """The 26 points of the generic model deformed by p, seen through a similarity (pixels)."""
    return sim.to_image(deformer.apply(p)[model.feature_points, :2])


@pytest.mark.parametrize("deg, scale, shift", [(15, 1.0, (0, 0)), (-15, 1.0, (30, -20)), (0, 0.7, (10, 5)),
                                               (8, 1.4, (-40, 12))])
def test_rotated_scaled_shifted_frames_give_the_same_parameters(model, deformer, deg, scale, shift):
    base = Similarity(90.0, 0.0, 220.0, 170.0)
    moved = Similarity(90.0 * scale, np.radians(deg), 220.0 + shift[0], 170.0 + shift[1])
    neutral = frame_points(model, deformer, P.zeros(), base)
    fs = FrameSolver(neutral, model)
    for name in ("happiness", "surprise", "blink", "mouth_open"):
        p = E.preset(name)
        a = fs.solve(frame_points(model, deformer, p, base)).params
        b = fs.solve(frame_points(model, deformer, p, moved)).params
        assert np.abs(a - b).max() < 0.02, name


def test_frame_solver_missing_points_and_degenerate_frames(model, deformer):
    sim = Similarity(90.0, 0.0, 220.0, 170.0)
    fs = FrameSolver(frame_points(model, deformer, P.zeros(), sim), model)
    pts = frame_points(model, deformer, E.preset("happiness"), sim)
    assert np.abs(fs.solve(pts).params).max() > 0.1
    gone = pts.copy()
    gone[list(PARTS["mouth"])] = np.nan
    r = fs.solve(gone)
    zyg = P.CHANNEL_INDEX["zygomatic_major_r"]
    assert r.confidence[zyg] == 0 and r.confidence[P.CHANNEL_INDEX["frontalis_inner_r"]] == 1
    for bad in (None, np.full((26, 2), np.nan)):
        r = fs.solve(bad)
        assert not r.confidence.any() and not r.params.any()
    same = pts.copy()
    same[POINT_INDEX["eye_l_outer"]] = same[POINT_INDEX["eye_r_outer"]]
    assert not fs.solve(same).confidence.any()


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000))
def test_the_gauss_newton_kernel_matches_its_numpy_oracle(model, seed):
    from streamface.solve.solvers import FD_STEP, SPHINCTERS
    rng = np.random.default_rng(seed)
    s = MuscleSolver(fit_neutral(model, MEAN_SHAPE + rng.normal(0, 0.01, MEAN_SHAPE.shape)))
    truth = rng.uniform(P.LOWER, P.UPPER) * (rng.random(P.N_CHANNELS) < 0.5)
    b = s._observed_displacement(truth) + rng.normal(0, 0.002, 2 * len(s.observed))
    start = np.clip(truth + rng.normal(0, 0.1, P.N_CHANNELS), P.LOWER, P.UPPER)   # near the limits too
    lo, hi = P.LOWER.astype(float), P.UPPER.astype(float)
    for proj in (s._proj, None):                              # "lsq", "lsq-anchored"
        c_kernel, c_numpy = start.copy(), start.copy()
        s._c = c_kernel
        method = "lsq-anchored" if proj is None else "lsq"
        s._refine(b, s._rows[method][2], np.zeros(P.N_CHANNELS), s._lower, s._upper, s._rows[method][4])
        R.gauss_newton_step(s._observed_displacement, s._A, s._ridge, b, c_numpy, lo, hi, FD_STEP, SPHINCTERS[0],
                            lambda G, h, c: K.box_ridge(G, h, lo, hi, c, 200, np.zeros(P.N_CHANNELS)), proj)
        assert np.abs(c_kernel - start).max() > 1e-3              # the step moved
        assert np.allclose(c_kernel, c_numpy, atol=1e-9)
    # the dead zone's steps: an L1 weight, and (the relaxed solve) a sphincter held at 0
    # by its bounds, whose column the kernel keeps as it is, as the oracle does
    l1 = rng.uniform(0, 0.05, P.N_CHANNELS) * np.einsum("ij,ij->j", s._A, s._A)
    held = P.CHANNEL_INDEX["orbicularis_oris_radial"]
    lo_h, hi_h = lo.copy(), hi.copy()
    lo_h[held] = hi_h[held] = 0.0
    c_kernel, c_numpy = start.copy(), start.copy()
    c_kernel[held] = c_numpy[held] = 0.0
    s._c = c_kernel
    s._refine(b, s._proj, l1, lo_h, hi_h, s._rows["lsq"][4])
    R.gauss_newton_step(s._observed_displacement, s._A, s._ridge, b, c_numpy, lo_h, hi_h, FD_STEP, SPHINCTERS[0],
                        lambda G, h, c: K.box_ridge(G, h, lo_h, hi_h, c, 200, l1), s._proj)
    assert c_kernel[held] == 0.0
    assert np.allclose(c_kernel, c_numpy, atol=1e-9)


def test_a_shifted_mouth_is_not_an_expression_but_its_shape_is(model, deformer):
    # all six mouth points 0.03 eye distances lower (what is left of a nod, say):
    # "lsq" reads no mouth channel from it, "lsq-anchored" (the earlier lsq) opens the mouth
    from streamface.solve.solvers import MOUTH_POINTS
    fp = model.feature_points
    s = MuscleSolver(model)
    v = model.vertices.copy()
    v[fp[list(MOUTH_POINTS)], 1] -= 0.03
    k = P.CHANNEL_INDEX["orbicularis_oris_vertical"]
    assert s.solve(v, "lsq-anchored").params[k] > 0.1
    mouth = [i for i, n in enumerate(P.CHANNELS) if not n.startswith(("frontalis", "corrugator", "orbicularis_oculi"))]
    assert np.abs(s.solve(v, "lsq").params[mouth]).max() < 0.02
    # ...and the same shift on top of an opened, smiling mouth leaves its reading alone
    p = E.preset("happiness") + E.preset("mouth_open")
    opened = deformer.apply(P.clamp(p))
    moved = opened.copy()
    moved[fp[list(MOUTH_POINTS)], 1] -= 0.03
    a, b = s.solve(opened, "lsq").params, s.solve(moved, "lsq").params
    assert np.abs(a - b)[mouth].max() < 0.02
    assert a[k] > 0.3


@settings(max_examples=50, deadline=None)
@given(st.integers(0, 10_000))
def test_solver_kernels_match_oracles(seed):
    rng = np.random.default_rng(seed)
    j = rng.normal(0, 0.05, (22, 2))
    d = rng.normal(0, 0.05, (22, 2))
    signed = (rng.random(22) < 0.3).astype(np.int64)
    out = np.empty(22)
    K.thesis_params(j, d, signed, out)
    assert np.allclose(out, R.thesis_params(j, d, signed))
    A = rng.normal(0, 1, (40, 22))
    G = A.T @ A + 1e-3 * np.eye(22)
    h = A.T @ rng.normal(0, 1, 40)
    c = np.zeros(22)
    K.box_ridge(G, h, P.LOWER.astype(float), P.UPPER.astype(float), c, 2000, np.zeros(22))
    assert ((c >= P.LOWER - 1e-12) & (c <= P.UPPER + 1e-12)).all()
    assert R.kkt_violation(G, h, P.LOWER, P.UPPER, c) < 1e-5
    # with an L1 weight (the lsq's dead zone): the optimum of the lasso on the box
    l1 = rng.uniform(0, 0.5, 22) * np.diag(G)
    c1 = np.zeros(22)
    K.box_ridge(G, h, P.LOWER.astype(float), P.UPPER.astype(float), c1, 2000, l1)
    assert R.kkt_violation(G, h, P.LOWER, P.UPPER, c1, l1) < 1e-5


def test_the_dead_zone_shrinks_a_lone_channel_by_its_weight_and_zeroes_less():
    c = np.zeros(2)
    lo, hi = np.array([0.0, -1.0]), np.ones(2)
    G = np.diag([2.0, 2.0])
    K.box_ridge(G, np.array([1.0, -0.3]), lo, hi, c, 50, np.array([0.4, 0.4]))
    assert np.allclose(c, [0.3, 0.0])           # (1 - 0.4) / 2; |-0.3| < 0.4 stays 0
    K.box_ridge(G, np.array([1.0, -0.9]), lo, hi, c, 50, np.array([0.4, 0.4]))
    assert np.allclose(c, [0.3, -0.25])         # a signed channel shrinks toward 0 both ways


def test_a_mouth_shifted_sideways_is_not_an_expression(model, deformer):
    # all six mouth points 0.03 eye distances toward the subject's left (what is left
    # of a turn after the pose: the mouth lies in front of the eyes): "lsq" reads no
    # mouth channel, "lsq-vshift" (only the vertical shift out) pulls one corner out
    # and lets the other in; a smile shifted so reads as the same smile
    from streamface.solve.solvers import MOUTH_POINTS
    fp = model.feature_points
    s = MuscleSolver(model)
    v = model.vertices.copy()
    v[fp[list(MOUTH_POINTS)], 0] += 0.03
    mouth = [i for i, n in enumerate(P.CHANNELS) if not n.startswith(("frontalis", "corrugator", "orbicularis_oculi"))]
    assert np.abs(s.solve(v, "lsq").params[mouth]).max() < 0.02
    assert np.abs(s.solve(v, "lsq-vshift").params[mouth]).max() > 0.1
    smile = deformer.apply(P.clamp(E.preset("happiness")))
    moved = smile.copy()
    moved[fp[list(MOUTH_POINTS)], 0] += 0.03
    a, b = s.solve(smile, "lsq").params, s.solve(moved, "lsq").params
    assert np.abs(a - b)[mouth].max() < 0.03
    assert a[P.CHANNEL_INDEX["zygomatic_major_r"]] > 0.3


def test_the_dead_zone_reads_noise_at_rest_as_fewer_channels_and_presets_alike(model, deformer):
    # a face at rest with its points jittered by a few thousandths of the eye distance
    # (the extraction's noise): without the dead zone the corner muscles answer it
    # against each other, with it fewer of them move and none far; the relaxed solve
    # reads whole expressions as the plain lsq does
    from streamface.solve.solvers import LASSO_CHANNELS
    plain, dz = MuscleSolver(model, deadzone=0.0), MuscleSolver(model)
    fp = model.feature_points
    rng = np.random.default_rng(3)
    mouth = np.flatnonzero(LASSO_CHANNELS)            # the corners' muscles
    active = {"plain": 0, "dz": 0}
    largest = {"plain": [], "dz": []}
    for _ in range(40):
        v = model.vertices.copy()
        v[fp, :2] += rng.normal(0, 0.004, (len(fp), 2))
        for key, s in (("plain", plain), ("dz", dz)):
            p = np.abs(s.solve(v).params[mouth])
            active[key] += int((p > 0.05).sum())
            largest[key].append(p.max())
    assert active["dz"] < 0.7 * active["plain"]
    assert np.median(largest["dz"]) < np.median(largest["plain"])
    for name in ("happiness", "sadness", "surprise", "mouth_open", "pucker"):
        v = deformer.apply(E.preset(name))
        a, b = plain.solve(v).params, dz.solve(v).params
        error = [np.abs(deformer.apply(c)[fp, :2] - v[fp, :2]).max() for c in (a, b)]
        assert error[1] < error[0] + 5e-3, name


def test_a_channel_crossing_the_dead_zone_rises_without_a_jump(model, deformer):
    # a slow smile's onset: the right zygomatic ramped from 0 in steps of 0.005; the
    # dead zone keeps it at 0 at first, then it must come in smoothly (a step of at most
    # a few times the ramp's), not jump from 0 to the dead zone's width in one frame,
    # and reach the plain solve's reading once well past the edge
    from streamface.solve.solvers import DEADZONE
    z = P.CHANNEL_INDEX["zygomatic_major_r"]
    dz, plain = MuscleSolver(model), MuscleSolver(model, deadzone=0.0)
    read, full = [], []
    for x in np.arange(0.0, 0.3, 0.005):
        c = np.zeros(P.N_CHANNELS)
        c[z] = x
        v = deformer.apply(c)
        read.append(dz.solve(v).params[z])
        full.append(plain.solve(v).params[z])
    read, full = np.array(read), np.array(full)
    assert read[0] == 0.0 and read[:4].max() < 1e-9          # inside the dead zone
    assert np.abs(np.diff(read)).max() < 0.4 * DEADZONE       # no jump of DEADZONE
    assert np.abs(read[-10:] - full[-10:]).max() < 0.02       # past it, read as without


def test_fitting_some_rows_gives_the_full_fits_numbers_there(model):
    rng = np.random.default_rng(6)
    A = fit_neutral(model, MEAN_SHAPE * [1.05, 0.97] + rng.normal(0, 0.01, MEAN_SHAPE.shape))
    fitter = ExpressionFitter(A)
    rows = np.union1d(A.feature_points, A.muscle_points)
    out = np.array(A.vertices, float)
    for _ in range(20):
        expr = MEAN_SHAPE + rng.normal(0, 0.03, MEAN_SHAPE.shape)
        expr[rng.random(len(expr)) < 0.1] = np.nan                  # missing points: unmoved
        full = fitter.fit(expr)
        fitter.fit_rows(expr, rows, out)
        assert np.array_equal(out[rows], full[rows])
        others = np.setdiff1d(np.arange(len(out)), rows)
        assert np.array_equal(out[others], A.vertices[others])      # untouched


@pytest.mark.parametrize("lips", [None, (0.5, 1.5)])
def test_the_frame_solver_solves_as_from_the_full_fit(model, lips):
    from streamface.solve.frame import FrameSolver, lips_within_thickness
    rng = np.random.default_rng(8)
    neutral_px = MEAN_SHAPE * [100, -100] + [320, 180]
    fs = FrameSolver(neutral_px, model, lip_thickness=lips)
    for _ in range(20):
        px = neutral_px + rng.normal(0, 2.0, neutral_px.shape)
        r = fs.solve(px)
        q = normalize_points(px)
        fs.missing_parts(q)
        if fs.lip_thickness is not None:
            lips_within_thickness(q, fs.neutral_points, fs.lip_thickness)
        want = fs.solver.solve(fs.fitter.fit(q), fs.method, r.mouth_model)
        assert np.array_equal(r.params, want.params)


def test_a_unit_of_a_channel_moves_faces_of_other_proportions_as_far(model):
    # two faces whose mouths lie at different depths below the eyes (s_y 0.8 and 1.1 in
    # the fit): with the eye-distance reach a unit of each channel moves the brows, the
    # corners and the lips as far on both; with the pre-alignment's it scales with s_y
    from streamface.solve.measures import expression_measures
    short, long_ = MEAN_SHAPE * [1.0, 0.8], MEAN_SHAPE * [1.0, 1.1]
    probe = P.from_dict({"frontalis_major_r": 0.5, "zygomatic_major_l": 0.5, "orbicularis_oris_vertical": 0.4})

    def moved(face, reach):
        m = fit_neutral(model, face, reach=reach)
        return expression_measures(Deformer(m).apply(probe)[m.feature_points, :2]) - \
            expression_measures(m.vertices[m.feature_points, :2])

    brow_corner_open = [3, 2, 0]
    eye_short, eye_long = moved(short, "eye"), moved(long_, "eye")
    assert np.allclose(eye_short[brow_corner_open], eye_long[brow_corner_open], rtol=0.02)
    pre_short, pre_long = moved(short, "prealign"), moved(long_, "prealign")
    assert pre_short[3] / pre_long[3] < 0.8
    with pytest.raises(ValueError, match="reach"):
        fit_neutral(model, short, reach="photo")


def test_the_module_reach_is_read_when_a_model_is_fitted(model, monkeypatch):
    import streamface.model.fitting as F
    monkeypatch.setattr(F, "REACH", "prealign")
    assert fit_neutral(model, MEAN_SHAPE).reach == "prealign"
    assert fit_neutral(model, MEAN_SHAPE, reach="eye").reach == "eye"


def test_a_raised_brow_is_read_at_its_height():
    # the brows' ridge is a tenth of the others': a brow raise comes back within 1.5% of
    # its height (the full ridge read it about 5% low)
    model = load_generic("shared")
    neutral = fit_neutral(model, model.vertices[model.feature_points, :2])
    d = Deformer(neutral)
    brow = [POINT_INDEX[f"brow_r_{s}"] for s in ("inner", "mid", "outer")]
    truth = P.from_dict({"frontalis_major_r": 0.6})
    lift = d.apply(truth)[neutral.feature_points[brow], 1].mean() - neutral.vertices[neutral.feature_points[brow], 1].mean()
    for brow_ridge, tolerance in ((0.1, 0.015), (1.0, None)):
        c = MuscleSolver(neutral, brow_ridge=brow_ridge).solve(d.apply(truth)).params
        read = d.apply(c)[neutral.feature_points[brow], 1].mean() - neutral.vertices[neutral.feature_points[brow], 1].mean()
        if tolerance is not None:
            assert abs(read / lift - 1) < tolerance
        else:
            assert read / lift < 0.97


def test_outer_brows_that_move_with_a_nod_as_nearer_points_are_taken_back_by_their_nod_depth():
    """The finders' outer brows rise and fall with a nod as points `BROW_NOD_DEPTH` nearer
    the camera would (`solve.frame`): drawn so on a nodded neutral face, the 3-D
    normalisation gives back their neutral height; at the model's depth alone
    (brow_nod_depth=0) the nod reads as a brow motion. A turn alone moves them as before."""
    from streamface.render.posed import head_matrix
    from streamface.render.renderer import View
    from streamface.solve.frame import BROW_NOD_DEPTH

    generic = load_generic()
    verts = generic.vertices[generic.feature_points]
    outer = [POINT_INDEX["brow_r_outer"], POINT_INDEX["brow_l_outer"]]
    nearer = verts.copy()
    nearer[outer, 2] += BROW_NOD_DEPTH
    view = View.fit(generic.vertices, 384, 384)

    def drawn(ypr):
        m = head_matrix(np.r_[ypr, 0.0, 0.0, 1.0])
        xy = (verts @ m[:3, :3].T + m[:3, 3])[:, :2]
        xy[outer, 1] = (nearer @ m[:3, :3].T + m[:3, 3])[outer, 1]      # their height as the nearer points'
        return np.c_[view.ox + view.scale * xy[:, 0], view.oy - view.scale * xy[:, 1]]

    brows = {}
    for depth in (BROW_NOD_DEPTH, 0.0):
        s = FrameSolver(drawn((0, 0, 0)), generic, "lsq", "3d", (384, 384), focal=5 * 384, brow_nod_depth=depth,
                        brow_pitch_s=0.0)          # (the nod as measured: no low-pass lag in six steps)
        rest = s._normalised(drawn((0, 0, 0)))[outer, 1]
        moved = []
        for ypr in [(0, 12, 0), (0, -12, 0), (15, 0, 0)]:
            s.head.estimator.reset()
            for k in range(1, 7):                        # nodded in steps, as on video
                q = s._normalised(drawn(np.multiply(ypr, k / 6)))
            moved.append(np.abs(q[outer, 1] - rest).max())
        brows[depth] = moved
    # the pose estimate itself is not exact (the drawn points are not the pose model's),
    # so some of the nod stays; with the nod depth far less of it
    assert max(brows[BROW_NOD_DEPTH][:2]) < 0.5 * min(brows[0.0][:2]), brows
    assert brows[BROW_NOD_DEPTH][2] == pytest.approx(brows[0.0][2], abs=2e-3), brows      # a turn: about as before


def test_the_far_sides_middle_and_outer_brows_alone_are_un_nodded_more_with_the_turn():
    """`un_nodded`'s far term moves only the middle and outer brow points of the side
    turned away from the camera (the subject's left for yaw > 0), more the more it is
    turned up to `FAR_TURN_LIMIT`, and only with the chin up (pitch < 0); without a nod,
    nodded down or without the term nothing moves."""
    from streamface.solve.frame import FAR_BROW_NOD_DEPTH, un_nodded
    from streamface.solve.pose import rotation_from_euler

    far = {"l": [POINT_INDEX["brow_l_mid"], POINT_INDEX["brow_l_outer"]],
           "r": [POINT_INDEX["brow_r_mid"], POINT_INDEX["brow_r_outer"]]}

    def moved(yaw, pitch, depth=FAR_BROW_NOD_DEPTH):
        q = un_nodded(np.zeros((26, 2)), rotation_from_euler(yaw, pitch, 0.0), 0.0, depth)
        return np.abs(q).max(axis=1)

    for yaw, side in ((15.0, "l"), (-15.0, "r")):
        m = moved(yaw, -10.0)
        assert (m[far[side]] > 1e-3).all()
        assert np.delete(m, far[side]).max() == 0.0                 # the near side and the rest stay
        assert moved(yaw / 2, -10.0)[far[side]].max() < 0.55 * m[far[side]].min()      # grows with the turn
        assert np.allclose(moved(2 * yaw, -10.0)[far[side]], m[far[side]], rtol=0.1)  # up to FAR_TURN_LIMIT
    assert moved(15.0, 0.0).max() < 1e-12 and moved(15.0, -10.0, 0.0).max() == 0.0
    assert moved(15.0, 10.0).max() == 0.0                           # nodded down: as before


def test_a_far_brow_read_as_nearer_with_a_turned_nod_gets_its_height_back():
    """A face turned 15 degrees, its chin up 12, seen orthographically, with the far (left)
    side's middle and outer brows drawn `FAR_BROW_NOD_DEPTH` x sin 15 degrees nearer than
    the model: un-rotated at the model's depth their height is off by the nod's share of
    that depth; with the far term it comes back (across they keep the model's depth)."""
    from streamface.solve.frame import FAR_BROW_NOD_DEPTH, un_nodded
    from streamface.solve.pose import rotation_from_euler
    from streamface.solve.unrotate import unrotate

    generic = load_generic()
    model = generic.vertices[generic.feature_points].astype(float)
    r, l = POINT_INDEX["eye_r_outer"], POINT_INDEX["eye_l_outer"]
    model = (model - (model[r] + model[l]) / 2) / np.linalg.norm(model[l, :2] - model[r, :2])
    left = [POINT_INDEX["brow_l_mid"], POINT_INDEX["brow_l_outer"]]
    rotation = rotation_from_euler(15.0, -12.0, 0.0)

    def seen(nearer):                                   # orthographic pixels, y down
        m = model.copy()
        m[left, 2] += nearer
        x = m @ rotation.T
        return np.c_[200 + 80 * x[:, 0], 200 - 80 * x[:, 1]]

    nearer = FAR_BROW_NOD_DEPTH * np.sin(np.radians(15.0))
    q = unrotate(normalize_points(seen(nearer)), rotation, model[:, 2] - model[r, 2])
    assert np.abs(unrotate(normalize_points(seen(0.0)), rotation, model[:, 2])[:, 1] - model[:, 1]).max() < 1e-9
    assert np.abs(q[left, 1] - model[left, 1]).min() > 0.01
    back = un_nodded(q.copy(), rotation, 0.0, FAR_BROW_NOD_DEPTH)
    assert np.abs(back[left, 1] - model[left, 1]).max() < 2e-3
    assert np.array_equal(np.delete(back, left, axis=0), np.delete(q, left, axis=0))


def test_a_lip_found_far_thicker_or_thinner_than_at_neutral_is_held_to_the_bounds():
    from streamface.solve.frame import LIP_THICKNESS, lips_within_thickness

    lo, hi = LIP_THICKNESS
    up_o, up_i = POINT_INDEX["lip_upper_outer"], POINT_INDEX["lip_upper_inner"]
    low_o, low_i = POINT_INDEX["lip_lower_outer"], POINT_INDEX["lip_lower_inner"]
    neutral = np.zeros((26, 2))
    neutral[[up_o, up_i, low_i, low_o], 1] = [-0.50, -0.58, -0.60, -0.68]     # both lips 0.08 thick
    q = neutral.copy()
    q[low_o, 1] = -0.60 - 0.08 * 2.7          # the lower lip found 2.7 times as thick
    q[up_o, 1] = -0.58 + 0.08 * 0.2           # the upper one a fifth as thick
    lips_within_thickness(q, neutral)
    assert q[low_o, 1] == pytest.approx(-0.60 - 0.08 * hi) and q[up_o, 1] == pytest.approx(-0.58 + 0.08 * lo)
    ok = neutral.copy()
    ok[low_o, 1] = -0.60 - 0.08 * 1.2         # a lip 1.2 times as thick, a lip not found: as they are
    ok[up_o] = np.nan
    kept = ok.copy()
    lips_within_thickness(kept, neutral)
    assert np.array_equal(kept, ok, equal_nan=True)


def test_a_lower_lip_found_on_the_chins_shadow_opens_the_solved_mouth_less_with_the_bound(model, deformer):
    """Its outer point dropped (the lower lip read 2.5 times as thick): with the bound the
    solve opens the mouth about as the inner lips say; without it, further."""
    sim = Similarity(90.0, 0.0, 220.0, 170.0)
    neutral = frame_points(model, deformer, P.zeros(), sim)
    pts = frame_points(model, deformer, E.preset("surprise"), sim)
    q, qn = normalize_points(pts), normalize_points(neutral)
    low_o, low_i, up_i = POINT_INDEX["lip_lower_outer"], POINT_INDEX["lip_lower_inner"], POINT_INDEX["lip_upper_inner"]
    q[low_o, 1] = q[low_i, 1] - 2.5 * (qn[low_i, 1] - qn[low_o, 1])
    from streamface.vision.shape import eye_similarity
    dropped = eye_similarity(pts).to_image(q)
    opening = {}
    for bound in (None, (0.5, 1.5)):
        fs = FrameSolver(neutral, model, normalise="2d", lip_thickness=bound)
        verts = Deformer(fs.neutral).apply(fs.solve(dropped).params)[fs.neutral.feature_points]
        opening[bound] = verts[up_i, 1] - verts[low_i, 1]
    seen = q[up_i, 1] - q[low_i, 1]
    assert abs(opening[(0.5, 1.5)] - seen) < 0.6 * abs(opening[None] - seen), (opening, seen)


def test_the_retargeter_hands_its_far_brow_nod_depth_to_the_solver():
    from streamface.pipeline.retargeter import Retargeter
    from streamface.solve.frame import FAR_BROW_NOD_DEPTH

    generic = load_generic()
    pixels = np.c_[200 + 100 * generic.vertices[generic.feature_points, 0],
                   200 - 100 * generic.vertices[generic.feature_points, 1]]
    assert Retargeter(None, neutral_points=pixels).solver.far_brow_nod_depth == FAR_BROW_NOD_DEPTH > 0
    assert Retargeter(None, neutral_points=pixels, far_brow_nod=0.0).solver.far_brow_nod_depth == 0.0
