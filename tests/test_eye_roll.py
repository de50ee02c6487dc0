"""The roll fused with the eye line (`streamface.solve.eye_roll`)."""
import numpy as np

from streamface.model.face import load_generic
from streamface.points import POINT_INDEX
from streamface.solve._eye_roll_kernel import eye_line_angles, eye_line_angles_reference
from streamface.solve.eye_roll import EYE_POINTS, NOISE_FRAMES, EyeLineRoll, roll_about_view
from streamface.solve.pose import POSE_RELIEF, Camera, HeadPose, HeadTracker, euler_deg, rotation_from_euler

CAM = Camera.for_frame(360, 288)
GENERIC = load_generic()
MODEL = GENERIC.vertices[GENERIC.feature_points] * [1, 1, POSE_RELIEF]
T = np.array([0.1, -0.2, -6.0])


def project(yaw, pitch, roll):
    return CAM.project(HeadPose(rotation_from_euler(yaw, pitch, roll), T).apply(MODEL))


def tilted_eyes(points, degrees):
    """points (26, 2) with only the eyes' points turned in the image about their middle."""
    p = points.copy()
    idx = list(EYE_POINTS[0] + EYE_POINTS[1])
    c = p[idx].mean(axis=0)
    a = np.radians(degrees)
    rot = np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]])     # counter-clockwise as seen (y down)
    p[idx] = (p[idx] - c) @ rot.T + c
    return p


def test_the_pose_of_the_points_is_left_as_it_is_and_a_tilted_eye_line_turns_the_roll_by_its_share():
    R = rotation_from_euler(10, -5, 4)
    roll = EyeLineRoll(MODEL)
    same = roll.correct(R, T, project(10, -5, 4))
    assert np.abs(euler_deg(same) - euler_deg(R)).max() < 0.02
    # the eye line 2 degrees further round than the pose: the roll moves by the line's share (0.5 at equal noise)
    assert roll.weight() == 0.5
    out = EyeLineRoll(MODEL).correct(R, T, tilted_eyes(project(10, -5, 4), 2.0))
    assert abs(euler_deg(out)[2] - euler_deg(R)[2] - 1.0) < 0.1
    assert np.abs(euler_deg(out)[:2] - euler_deg(R)[:2]).max() < 0.1
    assert np.allclose(euler_deg(roll_about_view(np.eye(3), np.radians(3.0))), [0, 0, 3.0])


def test_a_noisier_eye_line_counts_less_and_a_missing_eye_point_changes_nothing():
    rng = np.random.default_rng(0)
    R, uv = rotation_from_euler(0, 0, 0), project(0, 0, 0)
    weights = {}
    for sd in (0.2, 2.0):                       # degrees of the eye line's own noise
        roll = EyeLineRoll(MODEL)
        for _ in range(4 * NOISE_FRAMES):
            roll.correct(rotation_from_euler(0, 0, rng.normal(0, 0.5)), T, tilted_eyes(uv, rng.normal(0, sd)))
        weights[sd] = roll.weight()
    assert weights[0.2] > 0.7 and weights[2.0] < 0.2, weights
    lost = tilted_eyes(uv, 3.0)
    lost[POINT_INDEX["eye_l_upper_outer"]] = np.nan
    assert np.array_equal(EyeLineRoll(MODEL).correct(R, T, lost), R)


def test_the_tracker_fuses_its_roll_and_can_leave_it_to_the_solve():
    neutral = project(5, -4, 3)
    ht = HeadTracker(neutral, MODEL[:, 2], CAM)
    frame = tilted_eyes(project(5, -4, 3), 2.0)          # the eye corners and lids tilted, the nostrils and mouth not
    fused = ht.estimate(frame).relative_to(ht.neutral).euler_deg()[2]
    ht.eye_roll = False
    alone = ht.estimate(frame).relative_to(ht.neutral).euler_deg()[2]
    assert fused > alone + 0.3                          # the eye line's share more of its tilt


def test_a_wink_reads_as_about_a_degree_of_roll():
    """A wink lowers one eye's upper lid to its lower lid: two of that eye's six points,
    so its centre drops: the eye line tilts 2.3 degrees and the fused roll (at equal noise)
    moves by about half that, its cost (see the module)."""
    uv = project(0, 0, 0)
    wink = uv.copy()
    for up, low in (("upper_inner", "lower_inner"), ("upper_outer", "lower_outer")):
        wink[POINT_INDEX[f"eye_l_{up}"]] = wink[POINT_INDEX[f"eye_l_{low}"]]
    R = rotation_from_euler(0, 0, 0)
    moved = euler_deg(EyeLineRoll(MODEL).correct(R, T, wink))[2]
    assert 0.8 < abs(moved) < 1.5, moved


def test_the_kernel_agrees_with_its_numpy_oracle():
    rng = np.random.default_rng(2)
    idx = np.array(EYE_POINTS[0] + EYE_POINTS[1], np.int64)
    eyes = np.ascontiguousarray(MODEL[idx].T)
    for k in range(200):
        R = rotation_from_euler(*rng.uniform(-30, 30, 3))
        t = np.array([rng.normal(0, 0.5), rng.normal(0, 0.5), -rng.uniform(3, 12)])
        pts = project(*rng.uniform(-20, 20, 3)) + rng.normal(0, 2.0, (len(MODEL), 2))
        if k % 10 == 0:
            pts[idx[rng.integers(len(idx))], rng.integers(2)] = np.nan
        a, b = eye_line_angles(R, t, pts, idx, eyes), eye_line_angles_reference(R, t, pts, idx, eyes)
        assert np.allclose(a, b, rtol=0, atol=1e-9, equal_nan=True), (k, a, b)
        assert np.isnan(a[1]) == (k % 10 == 0)
