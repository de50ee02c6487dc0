"""The brows' low-passed nod (`solve.brow_pitch`): the filter, and the solver input it gives."""
import numpy as np
import pytest

from streamface.model.face import load_generic
from streamface.points import PARTS, POINT_INDEX
from streamface.solve.brow_pitch import BROW_PITCH_S, FRAME_S, SteadyPitch
from streamface.solve.frame import FrameSolver
from streamface.solve.pose import Camera, HeadPose, POSE_RELIEF, euler_deg, rotation_from_euler

GENERIC = load_generic()
MODEL = GENERIC.vertices[GENERIC.feature_points] * [1, 1, POSE_RELIEF]
SIZE = (360, 288)
CAM = Camera.for_frame(*SIZE)
BROWS = list(PARTS["brows"])
NOSTRILS = [POINT_INDEX["nostril_r"], POINT_INDEX["nostril_l"]]


def project(yaw, pitch, roll, t=(0.0, 0.0, -7.0)):
    """(26, 2) pixels of the model turned by (yaw, pitch, roll) degrees, a small face (the
    eyes about 50 px apart at 360x288)."""
    return CAM.project(HeadPose(rotation_from_euler(yaw, pitch, roll), np.array(t, float)).apply(MODEL))


def test_a_steady_rotation_passes_as_it_is_and_only_the_nod_is_low_passed():
    s = SteadyPitch()
    R = rotation_from_euler(8.0, -4.0, 3.0)
    for k in range(5):
        assert np.array_equal(s.rotation(R, k * 0.04), R)
    rng = np.random.default_rng(0)
    out = []
    for k in range(200):
        ypr = np.array([8.0, -4.0 + rng.normal(0, 1.0), 3.0])
        e = euler_deg(s.rotation(rotation_from_euler(*ypr), 0.2 + k * 0.04))
        assert abs(e[0] - ypr[0]) < 1e-9 and abs(e[2] - ypr[2]) < 1e-9      # turn and tilt as measured
        out.append(e[1])
    assert np.std(out) < 0.6                  # the jitter (sd 1 degree) more than halved
    assert abs(np.mean(out) + 4.0) < 0.3


def test_a_real_nod_is_followed_within_a_few_time_constants_and_after_a_gap_at_once():
    s = SteadyPitch(0.12)
    s.rotation(rotation_from_euler(0, 0, 0), 0.0)
    seen = [euler_deg(s.rotation(rotation_from_euler(0, 10.0, 0), k * 0.04))[1] for k in range(1, 16)]
    assert 1.0 < seen[0] < 5.0                # a first step of the way
    assert np.all(np.diff(seen) > 0) and seen[-1] > 9.9
    assert euler_deg(s.rotation(rotation_from_euler(0, -5.0, 0), 10.0))[1] == pytest.approx(-5.0, abs=1e-3)
    s.reset()
    assert euler_deg(s.rotation(rotation_from_euler(0, 7.0, 0)))[1] == pytest.approx(7.0)
    # without times each frame is FRAME_S on from the last
    half = euler_deg(s.rotation(rotation_from_euler(0, 0.0, 0)))[1]
    assert half == pytest.approx(7.0 * np.exp(-FRAME_S / 0.12))


def solver_inputs(brow_pitch_s, frames=150, noise_px=0.4, seed=3):
    """The solver inputs (frames, 26, 2) of a still small face whose nostrils' heights are
    found with noise (what jitters the pose's nod)."""
    neutral = project(0, 0, 0)
    fs = FrameSolver(neutral, frame_size=SIZE, brow_pitch_s=brow_pitch_s)
    rng, kept = np.random.default_rng(seed), []
    for k in range(frames):
        p = neutral.copy()
        p[NOSTRILS, 1] += rng.normal(0, noise_px)
        fs.solve(p, correct=lambda q: kept.append(q.copy()) or q, time_s=k * 0.04)
    return np.array(kept), fs


def test_a_still_small_faces_brows_scatter_less_with_the_nod_low_passed_and_the_rest_is_as_before():
    before, fs0 = solver_inputs(0.0)
    after, fs = solver_inputs(BROW_PITCH_S)
    assert fs0.brow_pitch is None and fs.brow_pitch is not None
    others = np.setdiff1d(np.arange(26), BROWS)
    assert np.allclose(after[:, others], before[:, others], atol=1e-12)
    inner = [POINT_INDEX["brow_r_inner"], POINT_INDEX["brow_l_inner"]]
    sd0, sd1 = before[:, inner, 1].std(axis=0), after[:, inner, 1].std(axis=0)
    assert (sd0 > 1e-4).all() and (sd1 < 0.7 * sd0).all(), (sd0, sd1)


def test_the_retargeter_hands_its_brow_pitch_time_constant_to_the_solver():
    from streamface.pipeline.retargeter import Retargeter

    pixels = project(0, 0, 0)
    assert Retargeter(None, neutral_points=pixels).solver.brow_pitch is not None   # (no pose here: unused)
    assert Retargeter(None, neutral_points=pixels, brow_pitch_s=0.0).solver.brow_pitch is None
