"""The tracker's kernels against their NumPy oracles (`_track_reference.py`)."""
import numpy as np

from streamface.points import EYES, eye_aspect_ratio
from streamface.vision import _track_kernels as TK
from streamface.vision import _track_reference as REF
from streamface.vision import extract as EX
from streamface.vision import eyes, parts
from streamface.vision.brow_tracking import BROWS, BrowTracker
from streamface.vision.extract import ADAPT, _FROZEN
from streamface.vision.shape import MEAN_SHAPE


def test_expected_uv_gives_the_numpy_numbers_to_the_bit():
    rng = np.random.default_rng(5)
    for k in range(300):
        prev = MEAN_SHAPE + rng.normal(0, rng.choice([0.01, 0.05, 0.3]), MEAN_SHAPE.shape)
        prev[rng.random(len(prev)) < 0.15, rng.integers(0, 2)] = np.nan
        has_prev = k % 10 != 0
        args = (MEAN_SHAPE, prev, has_prev, _FROZEN, ADAPT, parts.S, parts.U0, parts.V0)
        got = TK.expected_uv(*args, np.empty((len(prev), 2)))
        want = REF.expected_uv(*args, np.empty((len(prev), 2)))
        assert np.array_equal(got, want)
    assert np.array_equal(TK.expected_uv(MEAN_SHAPE, MEAN_SHAPE, False, _FROZEN, ADAPT, parts.S, parts.U0, parts.V0,
                                         np.empty((len(MEAN_SHAPE), 2))), parts.MEAN_UV)


def _points(rng, n=26):
    p = rng.normal(200, rng.choice([1.0, 30.0]), (n, 2))
    p[rng.random(n) < 0.08, rng.integers(0, 2)] = np.nan
    if rng.random() < 0.1:                                   # coinciding corners
        p[EYES[0, 3]] = p[EYES[0, 0]]
    if rng.random() < 0.1:                                   # a shut eye: lids on each other
        p[EYES[1, [1, 2]]] = p[EYES[1, [5, 4]]]
    return p


def test_the_output_kernels_give_the_numpy_numbers_to_the_bit():
    rng = np.random.default_rng(7)
    for _ in range(400):
        a, b = _points(rng), _points(rng)
        gain = rng.choice([0.0, 1.4, 3.0])
        got = TK.named_points(a, parts.POINT_OFFSETS, EX._LID_U, EX._LID_L, gain, np.empty_like(a))
        want = REF.named_points(a, parts.POINT_OFFSETS, EX._LID_U, EX._LID_L, gain, np.empty_like(a))
        assert np.array_equal(got, want, equal_nan=True)
        got = TK.lid_gaps(a, b, EX._LID_U, EX._LID_L, np.empty_like(a))
        assert np.array_equal(got, REF.lid_gaps(a, b, EX._LID_U, EX._LID_L, np.empty_like(a)), equal_nan=True)
        widths = rng.choice([np.array([0.9, 1.1]), np.array([np.nan, 0.8]), np.array([0.0, 1.0])])
        scale = float(rng.uniform(20, 200))
        got = TK.steady_lids(a, EYES, widths, scale, np.empty_like(a))
        assert np.array_equal(got, eyes.lids_over_steady_width(a, widths, scale), equal_nan=True)
        assert np.array_equal(TK.eye_aspect_ratios(a, EYES, np.empty(2)), eye_aspect_ratio(a), equal_nan=True)


def test_the_windows_fast_bounds_are_numpys():
    rng = np.random.default_rng(11)
    for _ in range(2000):
        u0, u1, v0, v1 = rng.uniform(-50, 250, 4) * rng.choice([1.0, 0.01])
        u0 = float(rng.choice([u0, -0.0, 0.0, np.floor(u0)]))
        want = (int(max(np.floor(v0), 0)), int(min(np.ceil(v1), parts.PATCH_H)),
                int(max(np.floor(u0), 0)), int(min(np.ceil(u1), parts.PATCH_W)))
        got = parts._window(u0, u1, v0, v1)
        assert got == want and all(type(x) is int for x in got)
    assert parts._window(-np.inf, np.inf, 3.5, 7.2) == (3, 8, 0, parts.PATCH_W)     # the NumPy path


def _brow_patch(rng, shift):
    """A patch with a dark band a little above each brow's mean row, `shift` rows down, and noise."""
    g = rng.normal(170, 8, (parts.PATCH_H, parts.PATCH_W))
    for j, (u, v) in enumerate(parts.MEAN_UV[BROWS]):
        r = int(v + shift + rng.integers(-1, 2))
        g[max(r - 3, 0):r + 3, max(int(u) - 12, 0):int(u) + 12] -= 60
    return np.clip(g, 0, 255).astype(np.uint8)


def test_the_brow_trackers_kernel_gives_its_numpy_rows():
    rng = np.random.default_rng(4)
    tracker = BrowTracker(template_frames=10)
    for k in range(10):
        tracker.rows(_brow_patch(rng, 0), parts.MEAN_UV[BROWS, 1] + rng.normal(0, 1, 6))
    assert tracker.ready
    for k in range(60):
        patch = _brow_patch(rng, rng.uniform(-6, 6))
        finder = parts.MEAN_UV[BROWS, 1] + rng.normal(0, 2, 6)
        finder[rng.random(6) < 0.1] = np.nan
        got, want = tracker.rows(patch, finder), tracker.rows_reference(patch, finder)
        assert np.array_equal(got[0], want[0], equal_nan=True) and np.array_equal(got[1], want[1], equal_nan=True)
    edge = np.zeros((20, parts.PATCH_W), np.uint8)         # too small: the profiles leave it
    got, want = tracker.rows(edge, finder), tracker.rows_reference(edge, finder)
    assert np.array_equal(got[0], want[0], equal_nan=True) and np.all(np.isnan(got[1]))


def test_place_eye_lids_gives_the_numpy_numbers_to_the_bit():
    rng = np.random.default_rng(9)
    for _ in range(300):
        model = MEAN_SHAPE + rng.normal(0, 0.02, MEAN_SHAPE.shape)
        if rng.random() < 0.1:
            model[rng.integers(0, len(model))] = np.nan
        side = rng.choice(["r", "l"])
        gap, centre = float(rng.choice([rng.uniform(0, 0.1), np.nan, 0.0])), float(rng.uniform(-0.1, 0.1))
        args = (eyes._EYE_IDX[side], eyes._MEAN_EYE[side], eyes.LID_X_FROM_CORNERS, gap, centre,
                eyes.LID_MIDLINE_DROP[1], eyes.LID_MIDLINE_DROP[0])
        a, b = model.copy(), model.copy()
        TK.place_eye_lids(a, *args)
        REF.place_eye_lids(b, *args)
        assert np.array_equal(a, b, equal_nan=True)


def test_the_eye_blob_kernel_is_the_three_kernels_called_one_by_one():
    from streamface.vision import _finder_kernels as FK
    from streamface.vision import _kernels as K
    rng = np.random.default_rng(14)
    for _ in range(200):
        sub = rng.integers(0, 256, (int(rng.integers(8, 40)), int(rng.integers(8, 50)))).astype(np.uint8)
        sub[rng.integers(0, sub.shape[0]):, rng.integers(0, sub.shape[1]):] //= 3          # a dark region
        p, cx, cy = float(rng.choice([0.07, 0.2, 0.27])), rng.uniform(0, 40), rng.uniform(0, 30)
        la, lb = np.empty(sub.shape, np.int32), np.empty(sub.shape, np.int32)
        k, stats = TK.eye_blob(sub, p, cx, cy, 9.6, 6.4, 9.6, la)
        n, stats_b, cent = FK.label_dark(sub, K.ptile_threshold(sub, p), lb)
        want = K.pick_eye_component(stats_b, cent, cx, cy, 9.6, 6.4, 9.6) if n else -1
        assert k == want and np.array_equal(la, lb) and np.array_equal(stats, stats_b)
