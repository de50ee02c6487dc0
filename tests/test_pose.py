"""Head pose: recovery from synthetic projections, the numba kernel against its oracle,
frontalisation, quaternions, and the pose against the reference tracker's on a real clip."""
import numpy as np
import pytest

import shared_data as D
from streamface.io.vmc import quaternion_xyzw
from streamface.model.face import load_generic
from streamface.solve import _pose_reference as ref
from streamface.solve._pose_kernels import refine_pose
from streamface.points import POINT_INDEX
from streamface.solve.pose import (POSE_POINTS, POSE_RELIEF, ROBUST_SCALE, Camera, HeadPose, HeadTracker, PoseEstimator,
                                   euler_deg, frontalise, rotation_from_euler)

needs_data = pytest.mark.skipif(not D.available(), reason="../shared/data is absent")
CAM = Camera.for_frame(360, 288)
GENERIC = load_generic()
MODEL = GENERIC.vertices[GENERIC.feature_points] * [1, 1, POSE_RELIEF]
FLIP = np.diag([1.0, -1.0, -1.0])


def project(yaw, pitch, roll, t=(0.1, -0.2, -6.0), model=MODEL):
    pose = HeadPose(rotation_from_euler(yaw, pitch, roll), np.array(t, float))
    return CAM.project(pose.apply(model))


@pytest.mark.parametrize("ypr", [(0, 0, 0), (20, 0, 0), (-25, 0, 0), (0, 15, 0), (0, -12, 0), (0, 0, 30),
                                 (12, -8, 5), (-30, 10, -10)])
def test_a_known_rotation_is_recovered_from_its_projection(ypr):
    est = PoseEstimator(MODEL, CAM)
    est.prior_weight = 0.0
    pose = est.estimate(project(*ypr))
    assert np.abs(pose.euler_deg() - ypr).max() < 0.01
    assert np.allclose(pose.translation, [0.1, -0.2, -6.0], atol=1e-3)
    # the next frame starts from this one's pose (Gauss-Newton): a small turn on
    nxt = est.estimate(project(ypr[0] + 3, ypr[1] - 2, ypr[2] + 1))
    assert np.abs(nxt.euler_deg() - np.add(ypr, (3, -2, 1))).max() < 0.01


def test_the_prior_costs_little_on_exact_points_and_steadies_a_flat_noisy_face():
    est = PoseEstimator(MODEL, CAM)
    for ypr in [(15, 5, 3), (-10, -8, 10), (25, 0, -5)]:
        # a small pull toward facing: within 15% of each angle
        assert (np.abs(est.estimate(project(*ypr)).euler_deg() - ypr) <= 0.15 * np.abs(ypr) + 0.25).all()
    # without the nostrils the points are nearly flat: noise slides the pose far without the prior
    rng = np.random.default_rng(2)
    uv = project(5, -3, 2)
    uv[[18, 19]] = np.nan
    spread = {}
    for weight in (0.0, PoseEstimator(MODEL, CAM).prior_weight):
        est = PoseEstimator(MODEL, CAM)
        est.prior_weight = weight
        errs = np.array([est.estimate(uv + rng.normal(0, 0.5, uv.shape)).euler_deg() - (5, -3, 2)
                         for _ in range(200)])
        spread[weight] = errs[:, :2].std(axis=0).max()
    without, with_prior = spread.values()
    assert with_prior < 0.6 * without and with_prior < 3.0


def test_the_kernel_agrees_with_its_numpy_oracle():
    uv = project(12, -8, 5) + np.random.default_rng(0).normal(0, 0.5, (26, 2))
    obj, img = np.ascontiguousarray(MODEL[:12]), np.ascontiguousarray(uv[:12])
    R0, t0 = FLIP @ rotation_from_euler(4, 0, 0), np.array([0.0, 0.0, 6.5])
    R, t = R0.copy(), t0.copy()
    prior = FLIP @ rotation_from_euler(0, 3, 0)
    w = np.ascontiguousarray(np.c_[np.linspace(0.2, 1.0, 12), np.r_[np.zeros(4), np.ones(8)]])
    rms = refine_pose(obj, img, w, CAM.focal, CAM.cx, CAM.cy, R, t, 4, 1e-9, prior, 30.0)
    Rr, tr, rms_r = ref.refine_pose(obj, img, w, CAM.focal, CAM.cx, CAM.cy, R0, t0, 4, 1e-9, prior, 30.0)
    assert np.allclose(R, Rr, atol=1e-6) and np.allclose(t, tr, atol=1e-5) and abs(rms - rms_r) < 1e-6


def test_the_robust_kernel_agrees_with_its_numpy_oracle():
    uv = project(12, -8, 5) + np.random.default_rng(1).normal(0, 0.5, (26, 2))
    uv[3, 0] += 9.0                                    # one point found well to one side
    obj, img = np.ascontiguousarray(MODEL[:12]), np.ascontiguousarray(uv[:12])
    R0, t0 = FLIP @ rotation_from_euler(4, 0, 0), np.array([0.0, 0.0, 6.5])
    R, t = R0.copy(), t0.copy()
    prior = FLIP @ rotation_from_euler(0, 3, 0)
    w = np.ascontiguousarray(np.c_[np.linspace(0.2, 1.0, 12), np.r_[np.zeros(4), np.ones(8)]])
    rms = refine_pose(obj, img, w, CAM.focal, CAM.cx, CAM.cy, R, t, 4, 1e-9, prior, 30.0, 2.0)
    Rr, tr, rms_r = ref.refine_pose(obj, img, w, CAM.focal, CAM.cx, CAM.cy, R0, t0, 4, 1e-9, prior, 30.0, 2.0)
    assert np.allclose(R, Rr, atol=1e-6) and np.allclose(t, tr, atol=1e-5) and abs(rms - rms_r) < 1e-6
    # and it is not the plain solve
    Rp, _, _ = ref.refine_pose(obj, img, w, CAM.focal, CAM.cx, CAM.cy, R0, t0, 4, 1e-9, prior, 30.0)
    assert not np.allclose(R, Rp, atol=1e-4)


def test_a_point_found_far_to_one_side_moves_the_pose_little_and_a_wrong_height_about_as_before():
    ypr = np.array([10.0, -5.0, 3.0])
    mouth = POINT_INDEX["mouth_r_corner"]

    def error(uv, robust_scale):
        est = PoseEstimator(MODEL, CAM)
        est.robust_scale = robust_scale
        est.estimate(project(*ypr))                   # the previous frame: the true pose
        return np.abs(est.estimate(uv).euler_deg() - ypr)

    px = CAM.focal / 6.0                              # pixels per eye distance at the test's distance
    across, up = project(*ypr), project(*ypr)
    across[mouth, 0] += 0.3 * px                      # a one-sided smile's corner, or a misfound one
    up[mouth, 1] -= 0.1 * px
    plain, robust = error(across, 0.0), error(across, ROBUST_SCALE)
    assert plain.max() > 2.0 and robust.max() < 0.4 * plain.max()
    # heights are weighted plain: a wrong one is not resisted (nor, at this size, read much worse)
    plain, robust = error(up, 0.0), error(up, ROBUST_SCALE)
    assert plain.max() > 2.0 and robust.max() < 1.3 * plain.max()


def test_too_few_points_give_no_pose():
    uv = project(0, 0, 0)
    uv[list(POSE_POINTS)[3:], :] = np.nan
    assert PoseEstimator(MODEL, CAM).estimate(uv) is None


def test_frontalise_undoes_the_pose_at_the_models_depth():
    uv = project(20, -10, 8)
    est = PoseEstimator(MODEL, CAM)
    est.prior_weight = 0.0
    pose = est.estimate(uv)
    assert np.abs(frontalise(uv, pose, MODEL, CAM) - MODEL[:, :2]).max() < 1e-6


def test_the_tracker_frontalises_its_neutral_onto_its_model_and_measures_relative_motion():
    neutral = project(5, -4, 3)
    ht = HeadTracker(neutral, MODEL[:, 2], CAM)
    assert np.abs(ht.frontalise(neutral, ht.estimate(neutral)) - ht.model_points[:, :2]).max() < 1e-6
    moved = project(5 + 15, -4, 3)
    rel = ht.estimate(moved).relative_to(ht.neutral)
    true = euler_deg(rotation_from_euler(20, -4, 3) @ rotation_from_euler(5, -4, 3).T)
    # the model is the neutral's own (slightly turned) shape and the prior pulls toward
    # the neutral a little: within 15% and 1.5 degrees (the nod is off by 1.4 degrees
    # since the inner eye and mouth corners count 0.3: on real clips they are noise)
    assert (np.abs(rel.euler_deg() - true) <= 0.15 * np.abs(true) + 1.5).all() and abs(true[0] - 15) < 0.5


def test_euler_round_trip_and_quaternions():
    for ypr in [(10, 20, 30), (-35, 5, -60), (0, 0, 0)]:
        assert np.allclose(euler_deg(rotation_from_euler(*ypr)), ypr)
    # 90 degrees of yaw is a turn about +y: (0, sin 45, 0, cos 45) (the VMC Head bone's quaternion)
    assert np.allclose(quaternion_xyzw(rotation_from_euler(90, 0, 0)), [0, np.sqrt(0.5), 0, np.sqrt(0.5)])
    assert np.allclose(np.abs(quaternion_xyzw(rotation_from_euler(0, 90, 0))), [np.sqrt(0.5), 0, 0, np.sqrt(0.5)])


@needs_data
def test_the_pose_from_our_points_follows_the_pose_from_the_reference_points():
    """franck.mp4, first 1200 frames: our points against the reference tracker's named
    points through the same pose solver; both relative to the first second. (A loose
    check on the pitch: the reference's points give the observer's pitch only with r
    0.78 through this solve, `benchmarks/pose_accuracy.py`; ours give 0.90.)"""
    import cv2

    from streamface.points import POINT_NAMES
    from streamface.vision.extract import Extractor

    z = np.load(D.DATA / "reference" / "franck.npz")
    col = {str(n): k for k, n in enumerate(z["names"])}
    ref_pts = z["points"][:1200, [col[n] for n in POINT_NAMES]].astype(float)
    ex, ours = Extractor(), []
    cap = cv2.VideoCapture(str(D.clip_path("franck")))
    for i in range(1200):
        ok, f = cap.read()
        ours.append(ex.process(f, i / 24).points)
    series = []
    for pts in (ref_pts, np.array(ours)):
        ht = HeadTracker(np.nanmedian(pts[:24], axis=0), MODEL[:, 2], CAM)
        series.append(np.array([ht.estimate(p).relative_to(ht.neutral).euler_deg() for p in pts]))
    r = [np.corrcoef(series[0][:, k], series[1][:, k])[0, 1] for k in range(3)]
    assert r[2] > 0.9 and r[0] > 0.5 and r[1] > 0.35, r


def test_a_turned_neutral_face_solves_to_little_expression_with_3d_and_not_with_2d():
    """Where the renderer draws a neutral generic face's feature points, turned and
    nodded with the target renderer's pose (orthographic: a far camera)."""
    from streamface.render.posed import head_matrix
    from streamface.render.renderer import View
    from streamface.solve.frame import FrameSolver

    view = View.fit(GENERIC.vertices, 384, 384)

    def drawn(ypr):
        m = head_matrix(np.r_[ypr, 0.0, 0.0, 1.0])
        xy = (GENERIC.vertices[GENERIC.feature_points] @ m[:3, :3].T + m[:3, 3])[:, :2]
        return np.c_[view.ox + view.scale * xy[:, 0], view.oy - view.scale * xy[:, 1]]

    leak = {}
    for mode in ("2d", "3d"):
        s = FrameSolver(drawn((0, 0, 0)), GENERIC, "lsq", mode, (384, 384), focal=5 * 384)
        assert np.abs(s.solve(drawn((0, 0, 0))).params).max() < 1e-6
        rows = []
        for ypr in [(20, 0, 0), (-20, 0, 0), (0, 12, 0), (0, -12, 0)]:
            s.head.estimator.reset()
            for k in range(1, 7):                        # turned in steps, as on video
                r = s.solve(drawn(np.multiply(ypr, k / 6)))
            rows.append(np.abs(r.params).mean())
        leak[mode] = np.mean(rows)
        s.head.estimator.reset()
        s.brow_pitch.reset()                  # (the brows' low-passed nod forgets the -12 degrees too)
        assert np.abs(s.solve(drawn((0, 0, 20))).params).mean() < 0.02          # a roll is no expression
    # (the pose model's nostrils sit further forward than the rendered ones: not all of it
    # goes; since the brows move as one sheet and are solved by their height only, 2d
    # leaks 0.178 and 3d 0.111: 3d below 0.6 of 2d before, 0.62 now)
    assert leak["3d"] < 0.7 * leak["2d"] and leak["2d"] > 0.05, leak


def test_a_point_whose_height_moves_as_a_deeper_one_is_solved_at_its_nod_depth():
    """The nostril finder's dark centre rises and falls with a nod as a point 0.21 eye
    distances deeper would (`NOSTRIL_NOD_DEPTH`): solved with that depth for their
    height only, the pose is exact; solved as one rigid point, the nod is over-read."""
    from streamface.points import POINT_INDEX

    nos = [POINT_INDEX["nostril_r"], POINT_INDEX["nostril_l"]]
    deeper = MODEL.copy()
    deeper[nos, 2] += 0.2

    def seen(ypr):
        uv = project(*ypr)
        uv[nos, 1] = project(*ypr, model=deeper)[nos, 1]
        return uv

    split = PoseEstimator(MODEL, CAM, nod_depth={i: MODEL[i, 2] + 0.2 for i in nos})
    rigid = PoseEstimator(MODEL, CAM)
    for est in (split, rigid):
        est.prior_weight = 0.0
        est.robust_scale = 0.0          # plain least squares: the depth model alone is compared
    for ypr in [(10, 8, 3), (-15, -6, -4)]:
        assert np.abs(split.estimate(seen(ypr)).euler_deg() - ypr).max() < 0.01
        assert abs(rigid.estimate(seen(ypr)).euler_deg()[1] - ypr[1]) > 0.2


def test_the_pose_model_is_selectable_and_the_measured_one_fits_a_face_of_that_shape():
    """head_tracker's "measured" model (`POSE_DEPTH`) against the generic model's
    doubled depth ("generic"), on a face with the measured depths: the generic model
    reads a turn 6.5 degrees short of 18, the measured one 1.2 (its x, y are the
    neutral's, frontalised at the generic depth)."""
    from streamface.points import POINT_INDEX
    from streamface.solve.pose import NOSTRIL_NOD_DEPTH, POSE_DEPTH, head_tracker

    face = MODEL.copy()
    for name, depth in POSE_DEPTH.items():
        face[POINT_INDEX[name], 2] = depth
    nos = [POINT_INDEX["nostril_r"], POINT_INDEX["nostril_l"]]
    nodded = face.copy()
    nodded[nos, 2] += NOSTRIL_NOD_DEPTH

    def seen(ypr):
        uv = project(*ypr, model=face)
        uv[nos, 1] = project(*ypr, model=nodded)[nos, 1]
        return uv

    errors = {}
    for model in ("measured", "generic"):
        ht = head_tracker(seen((0, 0, 0)), GENERIC, (360, 288), pose_model=model)
        ht.estimator.prior_weight = 0.0
        rel = ht.estimate(seen((18, 0, 0))).relative_to(ht.neutral).euler_deg()
        errors[model] = abs(rel[0] - 18)
    assert errors["measured"] < 1.5 and errors["generic"] > 3 * errors["measured"], errors
    with pytest.raises(ValueError):
        head_tracker(seen((0, 0, 0)), GENERIC, (360, 288), pose_model="flat")


def test_an_expression_on_a_still_head_is_read_as_little_pose():
    """The generic model's feature points deformed by an expression, seen still and
    frontal: a mouth opening moves no pose point at all; a smile's raised corners (they
    count 0.3) are read as 4.1 degrees of nod (2.4 in plain least squares, without the
    robust weighting across, `ROBUST_SCALE`), a one-sided smile and a frown as at most 1.6 (without the
    corners' height the nod's r against the observer falls by 0.05 on each clip: they
    are kept). With the last frame's expression in the pose model, as `FrameSolver`
    solves, the smile reads 0.3 either way (the next test). `benchmarks/pose_leak.py
    --expressions` measures the same on renders."""
    from streamface import params as P
    from streamface.model.deform import Deformer
    from streamface.solve.pose import head_tracker

    deformer = Deformer(GENERIC)

    def seen(values):
        verts = deformer.apply(P.from_dict(values))
        return project(0, 0, 0, model=verts[GENERIC.feature_points] * [1, 1, POSE_RELIEF])

    ht = head_tracker(seen({}), GENERIC, (360, 288))
    read = {}
    for name, values in {"open": {"orbicularis_oris_vertical": 1.0},
                         "smile": {"zygomatic_major_r": 1.0, "zygomatic_major_l": 1.0},
                         "half smile": {"zygomatic_major_l": 1.0},
                         "frown": {"corrugator_r": 1.0, "corrugator_l": 1.0, "angular_depressor_r": 0.6,
                                   "angular_depressor_l": 0.6}}.items():
        ht.estimator.reset()
        read[name] = np.abs(ht.estimate(seen(values)).relative_to(ht.neutral).euler_deg())
    assert read["open"].max() < 0.05, read
    assert read["smile"].max() < 4.5 and read["smile"][[0, 2]].max() < 0.1, read
    assert max(read["half smile"].max(), read["frown"].max()) < 1.7, read


def test_offsets_move_the_models_points_for_the_solve_and_none_restores_them():
    use = POSE_POINTS
    est = PoseEstimator(MODEL, CAM, use)
    est.prior_weight = 0.0
    offsets = np.zeros((26, 2))
    offsets[list(use[:3])] = [[0.05, -0.03], [0.0, 0.04], [-0.02, 0.0]]
    moved = MODEL.copy()
    moved[:, :2] += offsets
    pose = HeadPose(rotation_from_euler(8, -5, 3), np.array([0.1, -0.2, -6.0]))
    img = CAM.project(pose.apply(moved))
    est.set_offsets(offsets)
    got = est.estimate(img)
    assert np.abs(got.euler_deg() - [8, -5, 3]).max() < 0.01
    est.set_offsets(None)
    est.reset()
    assert not np.allclose(est.estimate(img).euler_deg(), [8, -5, 3], atol=0.05)
    nan_rows = np.full((26, 2), np.nan)                   # a NaN offset counts 0
    est.set_offsets(nan_rows)
    assert np.array_equal(est._obj, est._rest)


def test_a_smile_is_read_as_less_nod_with_the_last_frames_expression_in_the_pose_model():
    """FrameSolver's `expression_pose`: the mouth corners solved for the pose where the
    previous frame's parameters put them on the personal model."""
    from streamface import params as P
    from streamface.model.deform import Deformer
    from streamface.solve.frame import EXPRESSION_POSE_POINTS, FrameSolver

    deformer = Deformer(GENERIC)

    def seen(values):
        verts = deformer.apply(P.from_dict(values))
        return project(0, 0, 0, model=verts[GENERIC.feature_points] * [1, 1, POSE_RELIEF])

    smile = seen({"zygomatic_major_r": 1.0, "zygomatic_major_l": 1.0})
    nod = {}
    for names in ((), EXPRESSION_POSE_POINTS):
        fs = FrameSolver(seen({}), GENERIC, "lsq", "3d", (360, 288), expression_pose=names)
        for _ in range(4):                               # the offsets follow the last frame's solve
            fs.solve(smile)
        nod[names] = abs(fs.last_pose.relative_to(fs.head.neutral).euler_deg()[1])
    assert nod[()] > 1.0 and nod[EXPRESSION_POSE_POINTS] < 0.5 * nod[()], nod
