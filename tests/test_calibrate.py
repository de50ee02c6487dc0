"""The neutral survives a start that is not neutral (temporal/calibrate.py)."""
import subprocess
import sys

import cv2
import numpy as np
import pytest

from streamface import expressions as E
from streamface import params as P
from streamface.io.params_csv import ParamsCsvWriter
from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.pipeline.retargeter import Retargeter, Smoothing
from streamface.solve.normalize import normalize_points
from streamface.render.target_renderer import TargetRenderer
from streamface.temporal.calibrate import NeutralCalibration, rest_frames, rest_measures, rest_neutral
from streamface.vision.shape import Similarity

FPS = 25
MOUTH = [i for i, n in enumerate(P.CHANNELS) if not n.startswith(("frontalis", "corrugator", "orbicularis_oculi"))]


def face_points(params, rng, noise=0.004):
    """The generic model's 26 feature points under `params`, as pixels of a slightly
    moving head (model units to a 200 px eye distance), with noise."""
    model = load_generic()
    q = Deformer(model).apply(params)[model.feature_points, :2]
    q = q + rng.normal(0, noise, q.shape)
    sim = Similarity(200.0, rng.normal(0, 0.03), 320 + rng.normal(0, 5), 240 + rng.normal(0, 5))
    return sim.to_image(q)


def smiling_start(rng, smile_frames=FPS, rest_frames=10 * FPS, start="happiness"):
    """A stream: smiling (or another preset) for `smile_frames`, then at rest with a
    little talking."""
    smile, talk = E.preset(start), P.from_dict({"orbicularis_oris_vertical": 0.4})
    seq = [smile] * smile_frames
    for i in range(rest_frames):
        seq.append(talk if (i // 10) % 4 == 3 else P.zeros())     # a quarter of the time talking
    return [face_points(p, rng) for p in seq]


def neutral_error(q):
    """Largest point distance (model units) from the generic model's own neutral points."""
    model = load_generic()
    ref = model.vertices[model.feature_points, :2]
    return float(np.abs(np.asarray(q) - normalize_points(ref * [1, -1])).max())


def test_a_point_never_found_leaves_the_neutral_without_it():
    # one photo whose right inner brow the tracker does not find: no frame can be measured,
    # so the neutral is every frame's median, with that point NaN (it raised before)
    rng = np.random.default_rng(3)
    q = np.array([normalize_points(p) for p in smiling_start(rng, start="happiness")[:3]])
    q[:, 0] = np.nan
    assert rest_frames(q).size == 0
    got = rest_neutral(q)
    assert np.isnan(got[0]).all() and np.isfinite(got[1:]).all()
    assert np.allclose(got[1:], np.median(q[:, 1:], axis=0))


@pytest.mark.parametrize("start", ["happiness", "sadness"])
def test_an_expressive_first_second_does_not_become_the_neutral(start):
    rng = np.random.default_rng(1)
    frames = smiling_start(rng, start=start)
    q = np.array([normalize_points(p) for p in frames])
    assert neutral_error(np.median(q[:FPS], axis=0)) > 0.03              # the old neutral: the smile
    assert neutral_error(rest_neutral(q)) < 0.015                       # the least expressive frames
    # a file looks ahead: its first estimate over 10 s is already at rest
    cal = NeutralCalibration(10 * FPS)
    for p in frames:
        cal.add(p)
    assert cal.ready and neutral_error(cal.solver_neutral) < 0.015


def test_live_first_estimate_adapts_to_the_rest_face_without_a_jump():
    rng = np.random.default_rng(2)
    frames = smiling_start(rng, rest_frames=20 * FPS)
    cal = NeutralCalibration(FPS, window_frames=30 * FPS, ramp_s=2.0)
    steps, errors = [], []
    prev = first = None
    for i, p in enumerate(frames):
        cal.add(p)
        if not cal.ready:
            continue
        cal.correct(p, i / FPS)
        if prev is not None:
            steps.append(np.abs(cal.in_use - prev).max())
        else:
            first = cal.in_use.copy()
        prev = cal.in_use.copy()
        errors.append(neutral_error(cal.in_use))
    assert errors[0] > 0.02                                     # the first second was all smile
    assert errors[-1] < 0.015                                   # the rest face took over
    total = np.abs(cal.in_use - first).max()
    assert max(steps) < 0.1 * total                             # gradually, not in one frame
    # a rest frame, as the solver sees it, is the solver's neutral
    rest = face_points(P.zeros(), rng)
    seen = normalize_points(cal.correct(rest, len(frames) / FPS))
    assert np.abs(seen - cal.solver_neutral).max() < 0.03


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "streamface", *args], capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def smiling_clip(tmp_path_factory):
    """The shaded generic model: a smile for the first second, then 3 s at rest."""
    d = tmp_path_factory.mktemp("smiling")
    seq = [E.preset("happiness")] * FPS + [P.zeros()] * (3 * FPS)
    params = d / "p.csv"
    with ParamsCsvWriter(params) as w:
        for i, p in enumerate(seq):
            w.write(i, i / FPS, True, p)
    video = d / "smiling.mp4"
    assert run_cli("synth", str(params), "--out", str(video), "--size", "384").returncode == 0
    cap = cv2.VideoCapture(str(video))
    frames = []
    while (ok := cap.read())[0]:
        frames.append(ok[1])
    return frames


def mean_mouth(params):
    """The largest of the mouth channels' mean magnitudes over some frames."""
    return float(np.abs(params[:, MOUTH]).mean(axis=0).max())


def retarget(frames, recalibrate_at=None, **kw):
    rt = Retargeter(TargetRenderer((64, 64), samples=0), smoothing=Smoothing(None, None, None), **kw)
    out = []
    for i, f in enumerate(frames):
        if i == recalibrate_at:
            rt.recalibrate()
        out += rt.push(i, i / FPS, f)
    out += rt.flush()
    assert [r.index for r in out] == list(range(len(frames)))
    retarget.last = rt                                 # (for a test to look inside)
    return np.array([r.params for r in out])


@pytest.mark.parametrize("frame", ["head", "image"])
def test_a_clip_smiling_first_solves_its_rest_frames_as_rest(smiling_clip, frame):
    old = retarget(smiling_clip, calibration_frames=FPS, adaptive_neutral=False)
    new = retarget(smiling_clip, calibration_frames=10 * FPS, neutral_frame=frame)
    assert retarget.last.calibration._head == (frame == "head")     # the frame asked for
    rest = slice(2 * FPS, 4 * FPS)
    assert mean_mouth(old[rest]) > 0.25                # the smile as neutral: rest reads as a frown
    assert mean_mouth(new[rest]) < 0.12
    assert mean_mouth(new[FPS // 4: FPS]) > 0.3                     # and the smile as an expression


def test_recalibration_takes_the_next_frames_as_the_neutral(smiling_clip):
    # the earlier fixed neutral (the smiling first second) reads rest as an expression
    # until the user recalibrates at rest
    p = retarget(smiling_clip, recalibrate_at=2 * FPS, calibration_frames=FPS, adaptive_neutral=False)
    assert mean_mouth(p[FPS + 5: 2 * FPS]) > 0.25
    assert mean_mouth(p[2 * FPS + 5:]) < 0.12


def test_a_recalibration_is_trusted_and_kept():
    rng = np.random.default_rng(3)
    smile = [face_points(E.preset("happiness"), rng) for _ in range(FPS)]
    rest = [face_points(P.zeros(), rng) for _ in range(10 * FPS)]
    cal = NeutralCalibration(FPS)
    for p in rest[:FPS]:
        cal.add(p)
    cal.reset(trusted=True)                        # the user, smiling, says: this is my neutral
    assert not cal.ready
    for i, p in enumerate(smile + rest):
        cal.add(p)
        if cal.ready:
            cal.correct(p, i / FPS)
    smile_q = np.median([normalize_points(p) for p in smile], axis=0)
    assert np.abs(cal.solver_neutral - smile_q).max() < 1e-9
    assert np.abs(cal.in_use - smile_q).max() < 1e-9         # ten seconds of rest do not move it



def test_the_ramp_follows_a_late_change_more_slowly():
    """The neutral in use follows a new estimate with a time constant that grows with
    the time since the first corrected frame: a change 100 s in is followed less in 3 s
    than one 5 s in; ramp_growth=0 follows both alike (the earlier 3 s ramp)."""
    def followed(change_at_s, growth):
        cal = NeutralCalibration(5, ramp_s=3.0, ramp_growth=growth)
        cal.start_head(np.zeros((26, 2)))                 # (the window is not needed here)
        cal.correct_head(np.zeros((26, 2)), 0.0)
        cal._target = np.ones((26, 2))                    # a new estimate at change_at_s
        cal._last_t = change_at_s
        for k in range(1, 76):                            # 3 s at 25 fps
            cal._ramp(change_at_s + k / FPS)
        return float(cal.in_use[0, 0])
    assert followed(5.0, 0.0) == pytest.approx(followed(100.0, 0.0))
    assert followed(5.0, 0.0) == pytest.approx(1 - np.exp(-1), abs=1e-6)
    assert followed(100.0, 0.5) < 0.5 * followed(5.0, 0.5)
    assert followed(1000.0, 0.5) == pytest.approx(1 - np.exp(-3.0 / 60.0), abs=1e-6)   # at most RAMP_MAX_S


def test_in_the_head_frame_the_window_is_what_the_solver_reads():
    """After `start_head`, the image-frame add and correct do nothing; `correct_head`
    keeps the head-frame points, waits for as many frames as the first estimate
    before re-estimating, and shifts each frame by the solver's neutral less the
    neutral in use (which then follows the frames' rest)."""
    rng = np.random.default_rng(7)
    frames = smiling_start(rng, smile_frames=FPS, rest_frames=6 * FPS)
    cal = NeutralCalibration(FPS, ramp_s=1.0, ramp_growth=0.0)
    for p in frames[:FPS]:
        cal.add(p)
    assert cal.ready
    solver_neutral = cal.solver_neutral.copy()            # the smile: the first estimate
    cal.start_head(solver_neutral)
    p = frames[FPS]
    assert cal.correct(p, 1.0) is p
    cal.add(p)
    assert cal._count == 0                                # the window is fed in the head frame only
    offset = np.array([0.0, 0.05])                        # "head frame": the points shifted
    for i, p in enumerate(frames[FPS:], start=FPS):
        q = normalize_points(p) + offset
        seen = cal.correct_head(q, i / FPS)
        if i < 2 * FPS - 1:                               # no re-estimate yet: no shift
            assert np.array_equal(cal.in_use, solver_neutral)
            assert np.array_equal(seen, q)
    np.testing.assert_allclose(seen, q + solver_neutral - cal.in_use)
    assert neutral_error(cal.in_use - offset) < 0.015      # the rest face, in the head frame


def test_a_trusted_neutral_is_not_moved_to_the_head_frame():
    cal = NeutralCalibration(FPS)
    rng = np.random.default_rng(8)
    cal.fixed(face_points(P.zeros(), rng))
    cal.start_head(np.zeros((26, 2)))
    q = np.ones((26, 2))
    assert cal.correct_head(q, 1.0) is q


def rest_neutral_afresh(q):
    """`rest_neutral` as NumPy's plain expressions: the measures of every frame, the
    median over the chosen frames that have all their points."""
    chosen = q[rest_frames(q)]
    return np.median(chosen[np.isfinite(chosen).all(axis=(1, 2))], axis=0)


def test_each_estimate_reuses_the_frames_measures_and_gives_the_neutral_of_the_whole_window():
    """The calibration keeps each frame's measures for the next estimates: every
    estimate, as the ring buffer wraps and some frames miss points, equals the
    neutral computed afresh over the window's frames (bit for bit)."""
    rng = np.random.default_rng(5)
    frames = smiling_start(rng, smile_frames=12, rest_frames=110)
    for i in (20, 21, 57, 90):                          # frames with a point not found
        frames[i] = frames[i].copy()
        frames[i][i % 26] = np.nan
    cal = NeutralCalibration(15, window_frames=40, update_frames=7)
    estimates = 0
    for p in frames:
        before = cal._target
        cal.add(p)
        if cal._target is not before:
            assert np.array_equal(cal._target, rest_neutral_afresh(cal._frames()))
            estimates += 1
    assert estimates == 1 + (len(frames) - 15) // 7


def test_rest_neutral_with_known_measures_is_the_neutral_afresh():
    rng = np.random.default_rng(6)
    q = np.array([normalize_points(p) for p in smiling_start(rng, smile_frames=10, rest_frames=60)])
    q[3, 4] = np.nan                                    # a frame missing a point
    m, whole = rest_measures(q), np.isfinite(q).all(axis=(1, 2))
    assert np.array_equal(rest_neutral(q, measures=m, whole=whole), rest_neutral_afresh(q))
    assert np.array_equal(rest_neutral(q), rest_neutral_afresh(q))


def test_an_unknown_neutral_frame_is_refused():
    with pytest.raises(ValueError, match="neutral_frame"):
        Retargeter(None, neutral_frame="screen")


def test_the_ramp_slows_unless_the_neutral_frame_is_the_image():
    """neutral_frame "head" grows the ramp with the 2-D normalisation too (the neutral is
    then re-estimated in the 2-D points); "image" keeps the 3 s ramp throughout."""
    from streamface.temporal.calibrate import RAMP_GROWTH
    for normalise in ("3d", "2d"):
        assert Retargeter(None, pose_normalise=normalise).calibration.ramp_growth == RAMP_GROWTH > 0
        assert Retargeter(None, pose_normalise=normalise, neutral_frame="image").calibration.ramp_growth == 0.0


BROW_POINTS = list(range(6))


def brows_then(first, later, first_frames, later_frames, rng):
    """A stream of pixels: `first_frames` at the parameters `first`, then `later_frames` at
    `later`, a little talking throughout (as `face_points`, each pose deformed once)."""
    model = load_generic()
    deformer = Deformer(model)
    talk = P.from_dict({"orbicularis_oris_vertical": 0.4})
    shapes = {id(p): deformer.apply(p)[model.feature_points, :2] for p in (first, later, talk)}
    out = []
    for i in range(first_frames + later_frames):
        p = (first if i < first_frames else later) if (i // 10) % 4 != 3 else talk
        q = shapes[id(p)] + rng.normal(0, 0.004, (len(model.feature_points), 2))
        sim = Similarity(200.0, rng.normal(0, 0.03), 320 + rng.normal(0, 5), 240 + rng.normal(0, 5))
        out.append(sim.to_image(q))
    return out


def in_use_after(frames, initial, **kw):
    """The neutral in use (26, 2) after the stream, and the first estimate."""
    cal = NeutralCalibration(initial, ramp_s=0.5, ramp_growth=0.0, **kw)
    for i, p in enumerate(frames):
        cal.add(p)
        cal.correct(p, i / FPS)
    return cal.in_use, cal.solver_neutral


def test_a_file_holds_the_brows_neutral_and_follows_the_mouths():
    """With a file's 10 s first estimate the brows' neutral stays there when the subject's
    brows are later held lower (their slow motion is expression, not drift), while the
    mouth's follows a later rest; held=() follows both, the way before."""
    rng = np.random.default_rng(11)
    lowered = P.from_dict({"corrugator_r": 0.8, "corrugator_l": 0.8})
    frames = brows_then(P.zeros(), lowered, 10 * FPS, 32 * FPS, rng)     # past the 30 s window
    before = np.array([normalize_points(p) for p in frames[:10 * FPS]])
    after = np.array([normalize_points(p) for p in frames[10 * FPS:]])
    drop = np.median(before[:, BROW_POINTS, 1]) - np.median(after[:, BROW_POINTS, 1])
    assert drop > 0.01                                            # the brows do come down
    held, first = in_use_after(frames, 10 * FPS)
    followed, _ = in_use_after(frames, 10 * FPS, held=())
    assert np.array_equal(held[BROW_POINTS], first[BROW_POINTS])
    assert np.median(first[BROW_POINTS, 1] - followed[BROW_POINTS, 1]) > 0.5 * drop
    np.testing.assert_array_equal(held[6:], followed[6:])            # the other parts as before


def test_the_head_frame_re_estimates_hold_the_brows_too():
    """The default path (`start_head`, then `correct_head` with the pose taken out) holds the
    brows' neutral as the image-frame path does, and held=() follows them there too."""
    rng = np.random.default_rng(13)
    lowered = P.from_dict({"corrugator_r": 0.8, "corrugator_l": 0.8})
    frames = brows_then(P.zeros(), lowered, 10 * FPS, 32 * FPS, rng)

    def in_use_in_the_head_frame(**kw):
        cal = NeutralCalibration(10 * FPS, ramp_s=0.5, ramp_growth=0.0, **kw)
        for i, p in enumerate(frames):
            if not cal.ready:
                cal.add(p)
                continue
            if not cal._head:
                cal.start_head(cal.solver_neutral)
            cal.correct_head(normalize_points(p), i / FPS)
        return cal.in_use, cal.solver_neutral

    held, first = in_use_in_the_head_frame()
    followed, _ = in_use_in_the_head_frame(held=())
    assert np.array_equal(held[BROW_POINTS], first[BROW_POINTS])
    assert np.median(first[BROW_POINTS, 1] - followed[BROW_POINTS, 1]) > 0.005    # followed down
    np.testing.assert_array_equal(held[6:], followed[6:])


def test_live_follows_the_brows_until_an_estimate_rests_on_ten_seconds():
    """Live (a 1 s first estimate) raised brows in the first second do not become the
    brows' neutral: the estimates are followed until one rests on `HOLD_FRAMES` frames,
    and held there: brows lowered later are not followed."""
    rng = np.random.default_rng(12)
    raised = P.from_dict({f"frontalis_{k}_{s}": 0.8 for k in ("inner", "major", "outer") for s in "rl"})
    lowered = P.from_dict({"corrugator_r": 0.8, "corrugator_l": 0.8})
    start = brows_then(raised, P.zeros(), FPS, 14 * FPS, rng)
    rest_q = np.median([normalize_points(p) for p in start[2 * FPS:]], axis=0)
    at_rest, first = in_use_after(start, FPS)
    assert np.mean(first[BROW_POINTS, 1] - rest_q[BROW_POINTS, 1]) > 0.02       # the raised first second
    assert np.abs(at_rest[BROW_POINTS, 1] - rest_q[BROW_POINTS, 1]).max() < 0.01   # followed to the rest
    later = start + brows_then(lowered, lowered, 0, 32 * FPS, rng)          # past the 30 s window
    held, _ = in_use_after(later, FPS)
    assert np.abs(held[BROW_POINTS, 1] - rest_q[BROW_POINTS, 1]).max() < 0.01      # held at the rest
