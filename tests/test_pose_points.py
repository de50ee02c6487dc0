"""The drawn head pose solved from the extractor's unfiltered points: prompt on a turn,
still on a still head; the filtered points (the way before) stay selectable."""
import numpy as np
import pytest

import shared_data as D
from streamface.model.face import load_generic
from streamface.pipeline.retargeter import Retargeter
from streamface.points import EYE_L, EYE_R, N_POINTS, POINT_INDEX, FacePoints
from streamface.solve.pose import POSE_RELIEF, Camera, HeadPose, rotation_from_euler
from streamface.temporal.one_euro import OneEuro
from streamface.vision.extract import SMOOTH_BETA, SMOOTH_MIN_CUTOFF, Extractor

LIDS = np.setdiff1d(np.r_[EYE_R, EYE_L], [POINT_INDEX[f"eye_{s}_{c}"] for s in "rl" for c in ("outer", "inner")])
OTHER = np.setdiff1d(np.arange(N_POINTS), LIDS)        # the eye corners too
needs_data = pytest.mark.skipif(not D.available(), reason="../shared/data is absent")
W, H, FPS = 360, 288, 25.0
GENERIC = load_generic()
MODEL = GENERIC.vertices[GENERIC.feature_points] * [1, 1, POSE_RELIEF]


def yaw_track(n_still=40, ramp=(0.0, 15.0), n_ramp=15, n_hold=20):
    """Per frame the true yaw (degrees): still, a turn of 25 degrees a second, held."""
    return np.r_[np.zeros(n_still), np.linspace(*ramp, n_ramp), np.full(n_hold, ramp[1])]


def frames_of(yaws, noise_px=0.25, seed=0):
    """FacePoints of the generic face turned by `yaws`, with measurement noise, as the
    extractor gives them: its One Euro on the points, the measured ones `unfiltered`."""
    rng = np.random.default_rng(seed)
    cam = Camera.for_frame(W, H)
    smooth = OneEuro(SMOOTH_MIN_CUTOFF, 0.0)
    out = []
    for i, yaw in enumerate(yaws):
        pose = HeadPose(rotation_from_euler(yaw, 0.0, 0.0), np.array([0.0, 0.0, -4.5]))
        raw = cam.project(pose.apply(MODEL)) + rng.normal(0, noise_px, (len(MODEL), 2))
        smooth.beta = SMOOTH_BETA / (cam.focal / 4.5)      # per pixel: the eye distance in pixels
        pts = smooth(raw.reshape(-1), i / FPS).reshape(raw.shape)
        out.append(FacePoints(pts, np.ones(len(MODEL)), True, np.full(2, 0.3), unfiltered=raw))
    return out


class Replayed:
    """An extractor that hands out prepared FacePoints."""

    last_acquire_s = 0.0

    def __init__(self, frames):
        self._frames = iter(frames)

    def process(self, image, t):
        return next(self._frames)

    def reset(self):
        pass


def drawn_yaws(frames, pose_points):
    rt = Retargeter(None, calibration_frames=10, adaptive_neutral=False, pose_points=pose_points)
    rt.extractor = Replayed(frames)
    img = np.zeros((H, W, 3), np.uint8)
    out = [r.pose[0] for i in range(len(frames)) for r in rt.push(i, i / FPS, img)]
    return np.array(out + [r.pose[0] for r in rt.flush()])


def half_way(yaws):
    """The (fractional) frame where a turn first reaches half its settled value (the
    mean of its last 10 frames: a turn is read short, the pose model is not the face's)."""
    half = 0.5 * yaws[-10:].mean()
    k = int(np.argmax(yaws > half))
    return k - 1 + (half - yaws[k - 1]) / (yaws[k] - yaws[k - 1])


def test_the_unfiltered_points_pose_follows_a_turn_sooner_and_a_still_head_stays_still():
    truth = yaw_track()
    frames = frames_of(truth)
    prompt, before = drawn_yaws(frames, "unfiltered"), drawn_yaws(frames, "filtered")
    lag_prompt, lag_before = half_way(prompt) - half_way(truth), half_way(before) - half_way(truth)
    assert lag_prompt < 1.7 and lag_before - lag_prompt > 1.0, (lag_prompt, lag_before)   # frames
    assert abs(prompt[-10:].mean() - before[-10:].mean()) < 0.3       # the same turn, settled
    still = slice(12, 40)                              # after calibration, before the turn
    jitter = np.abs(np.diff(prompt[still])).mean()
    assert jitter < 0.1, jitter                        # degrees a frame on a still head (filtered: 0.02)
    assert np.abs(prompt[still]).max() < 0.6


def test_points_without_a_filter_are_the_measured_ones_and_a_bad_option_is_refused():
    """An extractor without its filter hands out no `unfiltered`: its points are the
    measured ones, solved as such."""
    raw = [f.unfiltered for f in frames_of(yaw_track(n_hold=5))]
    bare = [FacePoints(p, np.ones(len(p)), True, np.full(2, 0.3)) for p in raw]
    given = [FacePoints(p, np.ones(len(p)), True, np.full(2, 0.3), unfiltered=p.copy()) for p in raw]
    a, b = drawn_yaws(bare, "unfiltered"), drawn_yaws(given, "unfiltered")
    assert np.allclose(a, b, atol=1e-9) and a[-1] > 5.0
    with pytest.raises(ValueError, match="pose_points"):
        Retargeter(None, pose_points="raw")


@needs_data
def test_the_extractor_hands_out_its_points_before_the_filter_too():
    import cv2

    cap = cv2.VideoCapture(str(D.clip_path("cap13_edit2")))
    smooth, plain = Extractor(), Extractor(smooth=False)
    moved = 0.0
    for i in range(40):
        ok, frame = cap.read()
        assert ok
        a, b = smooth.process(frame, i / FPS), plain.process(frame, i / FPS)
        assert a.found and b.found and b.unfiltered is None
        # the same measurement but for the lids, whose steady width (`_steady_lids`) a
        # filtering extractor also takes from its filtered lids (no pose point)
        assert np.array_equal(a.unfiltered[OTHER], b.points[OTHER], equal_nan=True)
        assert a.measured is a.unfiltered and b.measured is b.points
        moved = max(moved, float(np.nanmax(np.abs(a.points - a.unfiltered))))
    assert moved > 0.1                                 # the filter did move the points it hands out


def test_the_angle_filter_smooths_a_noisier_angle_more_and_lets_a_clean_one_through_sooner():
    """Each angle's One Euro beta is `ANGLE_NOISE_BETA` over its own running noise: the
    same turn, measured with 4 times the noise, is followed later and less jittery."""
    from streamface.temporal.head_motion import AngleNoise, HeadMotion

    rng = np.random.default_rng(1)
    truth = yaw_track(n_still=60, n_hold=30)
    neutral = HeadPose(np.eye(3), np.array([0.0, 0.0, -5.0]))
    drawn = {}
    for sd in (0.2, 0.8):
        motion, noise, out = HeadMotion(neutral), AngleNoise(), []
        for i, yaw in enumerate(truth):
            seen = yaw + rng.normal(0, sd)
            noise.update(np.array([seen, 0.0, 0.0]), i / FPS)
            out.append(motion.update(HeadPose(rotation_from_euler(seen, 0, 0), neutral.translation), i / FPS)[0])
        drawn[sd] = np.array(out)
        # |second difference| of white noise: sqrt(6) sd * sqrt(2 / pi) on average
        assert abs(noise.level[0] / (sd * np.sqrt(6) * np.sqrt(2 / np.pi)) - 1) < 0.35
    lag = {sd: half_way(y) - half_way(truth) for sd, y in drawn.items()}
    jitter = {sd: np.abs(np.diff(y[20:60])).mean() / sd for sd, y in drawn.items()}
    assert lag[0.2] < lag[0.8] - 0.5, lag                      # frames
    assert jitter[0.8] < jitter[0.2], jitter                    # per unit of noise


def test_the_speed_deadband_keeps_a_still_head_still_and_a_turn_as_prompt():
    """The angles' speed deadband (`SPEED_DEADBAND`, in units of the speed the angle's
    own noise gives): on a noisy still head the drawn yaw steps less than without it
    (the noise's speed no longer opens the filter), and a 25-degree-a-second turn is
    followed within a frame of the filter without it; against session 8's filter (0.7
    Hz, beta 0.05 over the noise, no band) both stiller and no later."""
    from streamface.temporal.head_motion import ANGLE_FILTER, ANGLE_NOISE_BETA, HeadMotion

    rng = np.random.default_rng(4)
    truth = yaw_track(n_still=150, n_hold=30)
    seen = truth + rng.normal(0, 0.5, len(truth))
    neutral = HeadPose(np.eye(3), np.array([0.0, 0.0, -5.0]))
    drawn = {}
    for band, (af, nb) in ((0.0, (ANGLE_FILTER, ANGLE_NOISE_BETA)), (0.8, (ANGLE_FILTER, ANGLE_NOISE_BETA)),
                           ("s8", ((0.7, 0.05), 0.05))):
        motion = HeadMotion(neutral, angle_filter=af, noise_beta=nb, deadband=0.0 if band == "s8" else band)
        drawn[band] = np.array([motion.update(HeadPose(rotation_from_euler(y, 0, 0), neutral.translation),
                                              i / FPS)[0] for i, y in enumerate(seen)])
    step = {b: np.median(np.abs(np.diff(y[60:150]))) for b, y in drawn.items()}
    lag = {b: half_way(y) - half_way(truth) for b, y in drawn.items()}
    assert step[0.8] < 0.75 * step[0.0], step
    assert lag[0.8] < lag[0.0] + 1.0, lag
    assert step[0.8] < 0.75 * step["s8"] and lag[0.8] <= lag["s8"], (step, lag)
