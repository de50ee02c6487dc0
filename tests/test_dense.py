"""Denser observations: skin points tracked by optical flow, the solver's extra rows,
and the area-averaged patch of a large face."""
import cv2
import numpy as np
import pytest

from streamface import expressions as E
from streamface import params as P
from streamface.model.deform import Deformer
from streamface.render.target_renderer import TargetRenderer
from streamface.samples import PHOTO
from streamface.solve.dense import DenseFrameSolver, skin_vertices
from streamface.solve.frame import FrameSolver
from streamface.solve.skin_rows import SkinRowsSolver
from streamface.solve.solvers import MuscleSolver
from streamface.target import target_from_image
from streamface.vision import parts
from streamface.vision.extract import Extractor
from streamface.vision.prefilter import prefiltered
from streamface.vision.shape import Similarity
from streamface.vision.skin import SkinTracker


def textured(shape=(240, 320), seed=0):
    """A smooth random texture, like skin seen close up (uint8 gray)."""
    rng = np.random.default_rng(seed)
    img = cv2.GaussianBlur(rng.uniform(0, 255, shape).astype(np.float32), (0, 0), 2.0)
    img = (img - img.min()) / (img.max() - img.min()) * 255
    return img.astype(np.uint8)


def grid_points(x0, x1, y0, y1, n=6):
    xs, ys = np.meshgrid(np.linspace(x0, x1, n), np.linspace(y0, y1, n))
    return np.stack([xs.ravel(), ys.ravel()], axis=1)


def test_tracker_follows_a_shift_and_aligns_the_frame_back():
    ref = textured()
    shift = np.array([3.3, -2.1])
    cur = cv2.warpAffine(ref, np.array([[1, 0, shift[0]], [0, 1, shift[1]]]), ref.shape[::-1],
                         flags=cv2.INTER_CUBIC, borderMode=cv2.BORDER_REFLECT)
    pts = grid_points(80, 240, 60, 180)
    t = SkinTracker()
    sim = Similarity(100.0, 0.0, 160.0, 100.0)
    t.start(ref, sim, pts, np.ones(len(pts), bool))
    obs = t.track(cur, sim)
    assert obs.ok.mean() > 0.9
    err = np.hypot(*(obs.points[obs.ok] - (pts[obs.ok] + shift)).T)
    assert np.median(err) < 0.08 and err.max() < 0.3                  # pixels
    back = obs.points @ obs.to_reference[:, :2].T + obs.to_reference[:, 2]
    assert np.median(np.hypot(*(back[obs.ok] - pts[obs.ok]).T)) < 0.08


def test_points_whose_skin_is_covered_fail_the_forward_backward_check():
    ref = textured()
    cur = ref.copy()
    cur[100:160, 140:200] = 128                        # a flat patch over some of the points
    pts = grid_points(80, 240, 60, 180)
    covered = (pts[:, 0] > 140) & (pts[:, 0] < 200) & (pts[:, 1] > 100) & (pts[:, 1] < 160)
    far = (np.maximum(np.abs(pts[:, 0] - 170) - 30, 0) + np.maximum(np.abs(pts[:, 1] - 130) - 30, 0)) > 30
    t = SkinTracker()
    sim = Similarity(100.0, 0.0, 160.0, 100.0)
    t.start(ref, sim, pts, far)
    obs = t.track(cur, sim)
    assert covered.sum() == 6 and not obs.ok[covered].any()
    assert far.sum() > 12 and obs.ok[far].mean() > 0.9


def test_extra_rows_see_a_channel_the_feature_points_do_not(model):
    """The levators move no feature point: the 26 points cannot tell them, the skin beside
    the nose can."""
    moved, _ = skin_vertices(model)
    truth = np.zeros(P.N_CHANNELS)
    truth[P.CHANNEL_INDEX["levator_labii_r"]] = 0.7
    v = Deformer(model).apply(truth)
    plain = MuscleSolver(model).solve(v).params
    dense = SkinRowsSolver(MuscleSolver(model), moved, weight=10.0)
    got = dense.solve(v, v[moved, :2] - model.vertices[moved, :2])
    ch = P.CHANNEL_INDEX["levator_labii_r"]
    assert abs(plain[ch] - 0.7) > 0.5
    assert abs(got[ch] - 0.7) < 0.05 and np.abs(got - truth).max() < 0.05


def test_unobserved_extra_rows_give_the_plain_solve(model, deformer):
    moved, _ = skin_vertices(model)
    v = deformer.apply(0.8 * E.preset("happiness"))
    # the skin rows' solve reads the feature points as "lsq-anchored" does (the mouth's
    # height counts: the tracked skin around it says where it is)
    plain = MuscleSolver(model).solve(v, "lsq-anchored").params
    dense = SkinRowsSolver(MuscleSolver(model), moved).solve(v, np.full((len(moved), 2), np.nan))
    assert np.allclose(dense, plain, atol=1e-6)


def test_prefilter_keeps_small_faces_and_maps_large_ones_consistently():
    img = np.zeros((600, 800, 3), np.uint8)
    cv2.circle(img, (400, 300), 12, (255, 255, 255), -1)
    small = np.array([[1.0, 0, 300], [0, 1.0, 200]])
    src, m = prefiltered(img, small)
    assert src is img and m is small
    big = np.array([[2.5, 0, 400 - 2.5 * 50], [0, 2.5, 300 - 2.5 * 40]])    # the dot at patch (50, 40)
    src, m = prefiltered(img, big)
    assert src.shape[0] < img.shape[0] / 2
    patch = cv2.warpAffine(src, m, (parts.PATCH_W, parts.PATCH_H), flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP)
    g = patch[:, :, 0].astype(float)
    ys, xs = np.mgrid[:g.shape[0], :g.shape[1]]
    centre = np.array([(g * xs).sum(), (g * ys).sum()]) / g.sum()
    assert np.abs(centre - (50, 40)).max() < 0.3


@pytest.fixture(scope="module")
def astronaut_frames():
    # The photo fit's brows below her fringe (vision.photo_brows) and the video
    # extractor's (parts.find_brow's fringe) are close: her right brow on the brow in
    # both, her left one up to about 0.1 eye distances apart (the finder's stays on
    # the fringe's edge).
    target = target_from_image(cv2.imread(str(PHOTO)))
    synth = TargetRenderer((512, 512), target, samples=4)
    rng = np.random.default_rng(3)
    truth = [P.clamp(rng.uniform(0.3, 0.9) * E.preset(n)) for n in ("happiness", "surprise", "sadness", "anger")]
    frames = [synth.render(p)[:, :, ::-1].copy() for p in [P.zeros()] + truth]
    return synth.deformer.model, frames, np.array(truth)


def test_skin_points_recover_rendered_expressions_better_than_the_26(astronaut_frames):
    model, frames, truth = astronaut_frames
    ex = Extractor(smooth=False)
    for _ in range(3):
        fp0 = ex.process(frames[0])
    dense, plain = DenseFrameSolver(fp0.points, model), FrameSolver(fp0.points, model, normalise="2d")
    tracker = SkinTracker()
    tracker.start(frames[0], ex.similarity, dense.skin_image_points, dense.rigid)
    err_dense, err_plain = [], []
    for frame, p in zip(frames[1:], truth):
        fp = ex.process(frame)
        err_dense.append(np.abs(dense.solve(fp.points, tracker.track(frame, ex.similarity)).params - p).mean())
        err_plain.append(np.abs(plain.solve(fp.points).params - p).mean())
    assert np.mean(err_dense) < 0.1
    assert np.mean(err_dense) < 0.7 * np.mean(err_plain)


def test_the_patch_follows_the_face_by_its_own_alignment():
    """A face drifting 36 px over 12 frames, far beyond one flow's reach from where it
    started: without a similarity given, the patch follows the last frame's alignment."""
    ref = textured((300, 400))
    pts = grid_points(140, 260, 100, 200)
    sim = Similarity(100.0, 0.0, 200.0, 150.0)
    t = SkinTracker()
    t.start(ref, sim, pts, np.ones(len(pts), bool))
    for k in range(1, 13):
        cur = cv2.warpAffine(ref, np.array([[1, 0, 3.0 * k], [0, 1, 0]]), ref.shape[::-1],
                             flags=cv2.INTER_CUBIC, borderMode=cv2.BORDER_REFLECT)
        obs = t.track(cur)
    assert obs.to_reference is not None and obs.ok.mean() > 0.9
    assert np.median(np.hypot(*(obs.points[obs.ok] - (pts[obs.ok] + (36.0, 0.0))).T)) < 0.1
    lost = SkinTracker()
    lost.follow = False
    lost.start(ref, sim, pts, np.ones(len(pts), bool))
    assert lost.track(cur).ok.mean() < 0.5               # from the start, out of the flow's reach


@pytest.mark.parametrize("ratio", [1.3, 1.6, 1.9, 2.0, 2.7])
def test_area_average_agrees_with_opencvs_area_resampling(ratio):
    """The fast path (bilinear to twice the size, then a whole halving) against
    INTER_AREA itself, on a real face region."""
    from streamface.vision.prefilter import area_average

    img = cv2.imread(str(PHOTO))[100:400, 100:430]
    size = (round(img.shape[1] / ratio), round(img.shape[0] / ratio))
    fast = area_average(img, size).astype(float)
    exact = cv2.resize(img, size, interpolation=cv2.INTER_AREA).astype(float)
    plain = cv2.resize(img, size, interpolation=cv2.INTER_LINEAR).astype(float)   # no averaging
    assert fast.shape == exact.shape
    assert np.abs(fast - exact).mean() < 0.7
    if ratio < 2:                      # the two-step path: nearer the average than plain bilinear
        assert np.abs(fast - exact).mean() < np.abs(plain - exact).mean()
