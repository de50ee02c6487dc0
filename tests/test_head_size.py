"""The unit a frame's points are normalised by (`streamface.solve.head_size`)."""
import numpy as np
import pytest

from streamface.model.face import load_generic
from streamface.points import POINT_INDEX
from streamface.solve.frame import FrameSolver
from streamface.solve.head_size import FACTOR_RANGE, SCALES, HeadSize
from streamface.solve.measures import expression_measures
from streamface.solve.pose import POSE_RELIEF, Camera, HeadPose, rotation_from_euler

GENERIC = load_generic()
MODEL = GENERIC.vertices[GENERIC.feature_points] * [1, 1, POSE_RELIEF]
CAM = Camera.for_frame(360, 288)
WIDTH = 1                                # expression_measures' column of the mouth width
R_OUTER = POINT_INDEX["eye_r_outer"]


def drawn(yaw=0.0, pitch=0.0, z=-6.0):
    """The generic face's feature points (26, 2) pixels, turned and at distance -z."""
    pose = HeadPose(rotation_from_euler(yaw, pitch, 0.0), np.array([0.1, -0.2, z]))
    return CAM.project(pose.apply(MODEL))


def width(solver: FrameSolver, points: np.ndarray) -> float:
    """The mouth width of the points the solver is given (model units)."""
    solver.head.estimator.reset()
    return float(expression_measures(solver._normalised(points))[WIDTH])


def test_an_unknown_scale_is_refused_and_without_a_pose_nothing_changes():
    with pytest.raises(ValueError):
        HeadSize(drawn(), "mouth")
    q = np.ones((26, 2))
    assert HeadSize(drawn(), "pose-mouth").factor(drawn()) == 1.0
    assert np.array_equal(HeadSize(drawn(), "pose").apply(q, drawn()), np.ones((26, 2)))


@pytest.mark.parametrize("scale", SCALES)
def test_the_neutral_and_a_nearer_turned_head_keep_the_mouths_width(scale):
    s = FrameSolver(drawn(), GENERIC, "lsq", "3d", (360, 288), scale=scale)
    w0 = width(s, drawn())
    assert abs(s.size.factor(drawn(), s.head.estimate(drawn())) - 1.0) < 1e-3
    # (the 3-D normalisation is orthographic: a nod at this near camera leaves about 2%, in every unit)
    for yaw, pitch, z in ((0, 0, -5), (15, 0, -6), (0, 10, -7), (-15, -8, -6)):
        assert abs(width(s, drawn(yaw, pitch, z)) - w0) < 0.03 * w0, (scale, yaw, pitch, z)


def test_an_outer_eye_corner_found_too_far_out_narrows_the_mouth_less_by_the_pose():
    """The eye corner 0.04 eye distances out (cap12's right one lies 0.05 out, sd 0.03):
    by the eye corners the whole face shrinks by 4%; by the head's distance from all its
    points, the mouth much less, and the brows (by the eye corners) as before."""
    out = drawn()
    out[R_OUTER, 0] -= 0.04 * np.linalg.norm(out[POINT_INDEX["eye_l_outer"]] - out[R_OUTER])
    shrink, brows = {}, {}
    for scale in SCALES:
        s = FrameSolver(drawn(), GENERIC, "lsq", "3d", (360, 288), scale=scale)
        w0 = width(s, drawn())
        shrink[scale] = 1.0 - width(s, out) / w0
        s.head.estimator.reset()
        brows[scale] = expression_measures(s._normalised(out))[3:5]
    assert 0.03 < shrink["eyes"] < 0.05
    assert abs(shrink["pose-mouth"]) < 0.5 * shrink["eyes"], shrink
    assert np.isclose(shrink["pose"], shrink["pose-mouth"])
    assert np.allclose(brows["eyes"], brows["pose-mouth"]) and not np.allclose(brows["eyes"], brows["pose"])


def test_pose_mouth_scales_the_mouth_about_its_own_centre_only():
    size = HeadSize(drawn(), "pose-mouth")
    size.factor = lambda points, pose: 1.1
    q = np.arange(52, dtype=float).reshape(26, 2)
    before = q.copy()
    size.apply(q, drawn())
    mouth = [POINT_INDEX[n] for n in ("mouth_r_corner", "mouth_l_corner", "lip_upper_outer",
                                      "lip_lower_outer", "lip_upper_inner", "lip_lower_inner")]
    rest = np.setdiff1d(np.arange(26), mouth)
    assert np.array_equal(q[rest], before[rest])
    assert np.allclose(q[mouth].mean(axis=0), before[mouth].mean(axis=0))
    assert np.allclose(q[mouth] - q[mouth].mean(axis=0), 1.1 * (before[mouth] - before[mouth].mean(axis=0)))


def test_the_size_is_read_from_the_pixels_the_pose_is_of_not_from_corrected_points():
    """`--neutral-frame image` hands the solver points in another frame (the neutral's
    shift applied in normalised units, `NeutralCalibration.correct`) and the pose its
    pixels: the same face in both gives the same mouth as the eye corners'."""
    eyes = FrameSolver(drawn(), GENERIC, "lsq", "3d", (360, 288), scale="eyes")
    pose = FrameSolver(drawn(), GENERIC, "lsq", "3d", (360, 288), scale="pose-mouth")
    frame = drawn(10, 0, -5.5)
    moved = 0.01 * frame + 3.0                    # a similarity of the same points
    for s in (eyes, pose):
        s.head.estimator.reset()
    a, b = eyes._normalised(moved, frame), pose._normalised(moved, frame)
    assert abs(expression_measures(a)[WIDTH] - expression_measures(b)[WIDTH]) < 0.01 * expression_measures(a)[WIDTH]


def test_the_2d_normalisation_stays_the_eye_corners():
    out = drawn(0, 0, -5)
    out[R_OUTER, 0] -= 0.04 * np.linalg.norm(out[POINT_INDEX["eye_l_outer"]] - out[R_OUTER])
    a = FrameSolver(drawn(), GENERIC, "lsq", "2d", (360, 288), scale="eyes")
    b = FrameSolver(drawn(), GENERIC, "lsq", "2d", (360, 288), scale="pose-mouth")
    assert np.array_equal(a._normalised(out), b._normalised(out))


def test_a_wild_pose_cannot_shrink_or_swell_the_mouth_past_the_factors_limits():
    """A pose that puts the head twice as far (a failed solve) gives the factor's limit, not 2;
    with the limits lifted, the raw ratio."""
    neutral = FrameSolver(drawn(), GENERIC, "lsq", "3d", (360, 288)).head.neutral
    far = HeadPose(neutral.rotation, neutral.translation * [1, 1, 2])
    clamped = HeadSize(drawn(), "pose-mouth", neutral)
    free = HeadSize(drawn(), "pose-mouth", neutral, factor_range=(0.0, np.inf))
    assert free.factor(drawn(), far) == pytest.approx(2.0, rel=1e-3)
    assert clamped.factor(drawn(), far) == FACTOR_RANGE[1]
    near = HeadPose(neutral.rotation, neutral.translation * [1, 1, 0.5])
    assert free.factor(drawn(), near) == pytest.approx(0.5, rel=1e-3)
    assert clamped.factor(drawn(), near) == FACTOR_RANGE[0]
    assert clamped.factor(drawn(), neutral) == pytest.approx(1.0, abs=1e-4)
