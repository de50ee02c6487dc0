"""The pose stage's per-frame glue in plain floats and small kernels gives NumPy's numbers
to the bit: the rows found (`_pose_kernels.found_rows` against its oracle), the finite
check, the scalar smoothing factor, the Euler angles' clip, `pose6` and `AngleNoise`."""
import math

import numpy as np

from streamface.solve import _pose_reference as ref
from streamface.solve._pose_kernels import all_finite, found_rows
from streamface.solve.pose import HeadPose, euler_deg, rotation_from_euler
from streamface.temporal.head_motion import NOISE_TIME_S, AngleNoise, pose6
from streamface.temporal.one_euro import smoothing_factor


def test_found_rows_keeps_the_rows_with_both_coordinates_found_in_order():
    rng = np.random.default_rng(0)
    use = np.array([0, 3, 3, 5, 7, 9, 11, 12, 20, 25])
    first = np.r_[True, use[1:] != use[:-1]]
    obj, weight = rng.normal(size=(len(use), 3)), rng.uniform(size=(len(use), 2))
    bufs = (np.empty_like(obj), np.empty((len(use), 2)), np.empty_like(weight))
    for trial in range(30):
        pts = rng.normal(200, 50, (26, 2))
        pts[rng.uniform(size=(26, 2)) < 0.15 * (trial % 4)] = np.nan     # none, then more and more missing
        k, n = found_rows(pts, use, first, obj, weight, *bufs)
        o, i, w, n_ref = ref.found_rows(pts, use, first, obj, weight)
        assert (k, n) == (len(o), n_ref)
        for got, want in zip(bufs, (o, i, w)):
            assert np.array_equal(got[:k], want)


def test_all_finite_is_numpys_check():
    R, t = np.eye(3), np.array([0.0, 1.0, -5.0])
    assert all_finite(R, t)
    for bad in (np.nan, np.inf, -np.inf):
        for k in range(12):
            R2, t2 = R.copy(), t.copy()
            (R2.reshape(-1) if k < 9 else t2)[k % 9 if k < 9 else k - 9] = bad
            assert not all_finite(R2, t2)
            assert all_finite(R2, t2) == (np.isfinite(R2).all() and np.isfinite(t2).all())


def test_one_cutoffs_smoothing_factor_is_the_arrays_to_the_bit():
    rng = np.random.default_rng(1)
    for cutoff, dt in zip(rng.uniform(0.01, 30, 200), rng.uniform(1e-3, 0.2, 200)):
        assert smoothing_factor(float(cutoff), float(dt)) == smoothing_factor(np.array([cutoff]), dt)[0]
    assert smoothing_factor(math.inf, 0.04) == 1.0
    with np.errstate(divide="ignore"):              # a zero step: the array's way, 1 / (1 + inf)
        assert smoothing_factor(1.0, 0.0) == smoothing_factor(np.array([1.0]), 0.0)[0]


def test_euler_angles_clip_the_sine_as_np_clip_did():
    rng = np.random.default_rng(2)
    for ypr in rng.uniform(-60, 60, (50, 3)):
        R = rotation_from_euler(*ypr)
        want = np.degrees([np.arcsin(np.clip(-R[2, 0], -1.0, 1.0)), np.arctan2(R[2, 1], R[2, 2]),
                           np.arctan2(R[1, 0], R[0, 0])])
        assert np.array_equal(euler_deg(R), want)
    over = np.eye(3)
    over[2, 0] = -1.0 - 1e-12                        # rounding past a quarter turn: +90, not NaN
    assert euler_deg(over)[0] == 90.0
    over[2, 0] = np.nan
    assert np.isnan(euler_deg(over)[0])


def test_pose6_is_the_concatenation_of_the_angles_shift_and_scale():
    neutral = HeadPose(rotation_from_euler(1, -2, 0.5), np.array([0.1, -0.2, -8.0]))
    pose = HeadPose(rotation_from_euler(12, 5, -3), np.array([0.4, 0.1, -7.0]))
    rel = pose.seen.relative_to(neutral.seen)
    assert np.array_equal(pose6(pose, neutral), np.r_[rel.euler_deg(), rel.translation[:2], 8.0 / 7.0])


def test_angle_noise_is_the_exponential_mean_of_the_second_differences():
    rng = np.random.default_rng(3)
    noise, level, last = AngleNoise(), np.full(3, 1.0), []
    for i, a in enumerate(rng.normal(0, 2, (40, 3))):
        if i == 20:
            a[1] = np.nan                                 # a frame with an angle missing: no update
        got = noise.update(a, 0.04 * i).copy()
        dt = 0.04 if i == 0 else max(0.04 * i - 0.04 * (i - 1), 1e-6)
        last = (last + [a.copy()])[-3:]
        if len(last) == 3:
            d2 = np.abs(last[2] - 2.0 * last[1] + last[0])
            if np.isfinite(d2).all():
                level += min(1.0, dt / NOISE_TIME_S) * (d2 - level)
        assert np.array_equal(got, level), i
