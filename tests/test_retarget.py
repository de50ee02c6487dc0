import csv
import subprocess

import cv2
import numpy as np
import pytest

import shared_data as D
from streamface import expressions as E
from streamface import params as P
from streamface.io.params_csv import POSE_COLUMNS, ParamsCsvWriter
from streamface.pipeline.retargeter import Retargeter, Smoothing
from streamface.points import POINT_NAMES
from streamface.render.target_renderer import TargetRenderer
from cli_runner import cli_argv, run_cli, synth_actor

needs_data = pytest.mark.skipif(not D.available(), reason="../shared/data is absent")




def read_video(path):
    cap = cv2.VideoCapture(str(path))
    frames = []
    while True:
        ok, f = cap.read()
        if not ok:
            return frames
        frames.append(f)


@pytest.fixture(scope="module")
def actor_clip(tmp_path_factory):
    """A synthetic actor (shaded generic model): 30 neutral frames, a blink, a mouth opening."""
    d = tmp_path_factory.mktemp("actor")
    seq = [P.zeros()] * 30 + [E.preset("blink")] * 4 + [P.zeros()] * 8 + [E.preset("mouth_open")] * 8
    return synth_actor(d, seq), seq


def test_retarget_one_frame_per_input_and_a_recording(tmp_path, actor_clip):
    video, seq = actor_clip
    out, rec = tmp_path / "out.mp4", tmp_path / "rec.csv"
    res = run_cli("retarget", str(video), "--out", str(out), "--params-out", str(rec), "--size", "256")
    assert res.returncode == 0, res.stderr
    frames = read_video(out)
    assert len(frames) == len(seq) and frames[0].shape == (256, 256, 3)
    rows = list(csv.reader(rec.open()))
    head = rows[0]
    assert head[25:29] == ["ear_r", "ear_l", "blink_r", "blink_l"] and len(rows) == len(seq) + 1
    assert head[29:] == list(POSE_COLUMNS)
    vals = np.array([[float(c) if c else np.nan for c in r[3:25]] for r in rows[1:]])
    assert all(r[27] in ("0", "1") and r[28] in ("0", "1") for r in rows[1:])
    pose = np.array([[float(c) for c in r[29:]] for r in rows[1:]])
    assert np.abs(pose[:, :3]).max() < 3.0 and np.abs(pose[:, 5] - 1).max() < 0.05   # the actor's head is still
    assert vals[44:50, P.CHANNEL_INDEX["orbicularis_oris_vertical"]].mean() > 0.5
    assert np.abs(vals[5:29]).max() < 0.2                              # a still neutral stays near 0


@needs_data
def test_a_source_blink_closes_the_targets_eyes():
    """franck.mp4 blinks at frames 163-171 (human labels); the target's eyes must close."""
    from streamface.target import load_target

    target = load_target(D.DATA / "photos" / "astronaut.png")
    renderer = TargetRenderer((512, 512), target)
    # the head still (pose=False): the eye region is compared at a fixed place
    rt = Retargeter(renderer, smoothing=Smoothing(), calibration_frames=24, pose=False)
    cap = cv2.VideoCapture(str(D.clip_path("franck")))
    results = []
    for i in range(180):
        ok, f = cap.read()
        results += rt.push(i, i / 24, f)
    results += rt.flush()
    assert [r.index for r in results] == list(range(180))
    # the labelled blink, both eyes: flagged from the lids' fall until they reopen (the
    # label also spans the slower opening, to frame 171)
    assert sum(r.blink.all() for r in results[163:172]) >= 4
    # the target's eye region, from its lid rows mapped into the output frame
    m = target.to_image.matrix() * [[512 / target.image.shape[1]], [512 / target.image.shape[0]]]
    ids = np.r_[target.model.rows["lid_upper_r"], target.model.rows["lid_lower_r"]]
    xy = target.model.vertices[ids, :2] @ m[:, :2].T + m[:, 2]
    (x0, y0), (x1, y1) = xy.min(0).astype(int) - 2, xy.max(0).astype(int) + 3
    eye = lambda k: results[k].image[y0:y1, x0:x1].astype(float)   # noqa: E731
    open_diff = max(np.abs(eye(k) - eye(158)).mean() for k in range(159, 163))     # just before it
    blink_diff = max(np.abs(eye(k) - eye(158)).mean() for k in range(164, 172))
    assert blink_diff > 2 * open_diff + 2


def test_retarget_a_real_clip_side_by_side(tmp_path):
    from streamface.samples import CLIP, PHOTO

    out = tmp_path / "sbs.mp4"
    res = run_cli("retarget", str(CLIP), "--target", str(PHOTO), "--out", str(out), "--side-by-side")
    assert res.returncode == 0, res.stderr
    frames = read_video(out)
    assert len(frames) == 75 and frames[0].shape[1] > frames[0].shape[0]


def test_retarget_bad_inputs(tmp_path):
    res = run_cli("retarget", str(tmp_path / "none.mp4"), "--out", str(tmp_path / "o.mp4"))
    assert res.returncode == 2 and "no such file" in res.stderr
    res = run_cli("retarget", "0", "--out", str(tmp_path / "o.mp4"), "--smooth-brows", "x")
    assert res.returncode == 2 and "HZ,BETA" in res.stderr


def test_playing_a_recording_reproduces_the_retarget_output(tmp_path, actor_clip):
    video, seq = actor_clip
    out, rec, played = tmp_path / "out.mp4", tmp_path / "rec.csv", tmp_path / "played.mp4"
    assert run_cli("retarget", str(video), "--out", str(out), "--params-out", str(rec), "--size", "256").returncode == 0
    res = run_cli("play", str(rec), "--out", str(played), "--fps", "25", "--size", "256")
    assert res.returncode == 0, res.stderr
    a, b = read_video(out), read_video(played)
    assert len(a) == len(b) == len(seq)
    assert max(np.abs(x.astype(int) - y.astype(int)).mean() for x, y in zip(a, b)) < 1.5


def test_play_resamples_by_time(tmp_path):
    rec = tmp_path / "r.csv"
    with ParamsCsvWriter(rec) as w:
        for i in range(26):                                  # 1 s at 25 fps
            w.write(i, i / 25, True, E.preset("happiness") * (i / 25))
    out = tmp_path / "p.mp4"
    res = run_cli("play", str(rec), "--out", str(out), "--fps", "10", "--size", "128")
    assert res.returncode == 0, res.stderr
    assert len(read_video(out)) == 11                         # 0.0, 0.1, ... 1.0 s


def test_shipped_recordings_are_valid():
    from pathlib import Path

    from streamface.io.params_csv import read_params_csv
    files = sorted((Path(__file__).resolve().parents[1] / "recordings").glob("*.csv"))
    assert len(files) >= 3
    for f in files:
        t = read_params_csv(f)
        assert len(t.params) >= 50 and not t.problems and t.found.mean() > 0.9
        assert np.abs(t.params).max() > 0.1                   # they hold expressions, not zeros


def test_sinks_null_and_png_sequence(tmp_path, actor_clip):
    video, seq = actor_clip
    res = run_cli("retarget", str(video), "--out", "null", "--size", "128", "--msaa", "0")
    assert res.returncode == 0 and f"({len(seq)} frames" in res.stdout
    folder = tmp_path / "frames"
    res = run_cli("retarget", str(video), "--out", str(folder) + "/", "--size", "128")
    assert res.returncode == 0, res.stderr
    pngs = sorted(folder.glob("frame_*.png"))
    assert len(pngs) == len(seq) and cv2.imread(str(pngs[0])).shape == (128, 128, 3)


def test_realtime_runs_a_file_through_the_paced_path(actor_clip):
    video, seq = actor_clip                  # the pacing itself: test_loop.py, on a fake clock
    res = run_cli("retarget", str(video), "--out", "null", "--size", "64", "--msaa", "0", "--realtime")
    assert res.returncode == 0, res.stderr
    assert f"({len(seq)} frames" in res.stdout


@pytest.mark.skipif(__import__("shutil").which("xvfb-run") is None, reason="xvfb-run is not installed")
def test_live_window_under_xvfb_with_a_file_for_a_camera(tmp_path, actor_clip):
    video, seq = actor_clip
    rec = tmp_path / "live.csv"
    res = subprocess.run(["xvfb-run", "-a", *cli_argv("live", "--source", video, "--size", "192",
                                                    "--params-out", rec, "--max-seconds", "20")],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert "showed" in res.stdout and "latency" in res.stdout
    shown = int(res.stdout.split("showed ")[1].split()[0])
    dropped = int(res.stdout.split("dropped ")[1].split(";")[0])
    assert shown >= 1 and shown + dropped == len(seq)                # every frame read is shown or dropped
    rows = list(csv.reader(rec.open()))
    assert len(rows) - 1 == shown                                     # every frame read is recorded


def test_live_without_a_display_is_a_one_line_error(actor_clip):
    import os
    video, _ = actor_clip
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    res = run_cli("live", "--source", video, "--max-seconds", "2", timeout=120, env=env)
    assert res.returncode == 2 and "no display" in res.stderr and res.stderr.strip().count("\n") == 0


def test_average_and_blend_of_recordings():
    from streamface.io.params_csv import ParamsTrack
    from streamface.temporal.tracks import combine

    t = np.arange(26) / 25
    a = ParamsTrack(np.arange(26), t, np.ones(26, bool), np.tile(E.preset("happiness"), (26, 1)))
    b = ParamsTrack(np.arange(21), t[:21] + 0.1, np.ones(21, bool), np.tile(E.preset("surprise"), (21, 1)))
    avg = combine([a, b], 10.0, "average")
    assert len(avg) == 9 and np.allclose(avg, (E.preset("happiness") + E.preset("surprise")) / 2)   # 0.1 .. 0.9 s
    assert np.allclose(combine([a, b], 10.0, "blend", 0.0), E.preset("happiness"))
    assert np.allclose(combine([a, b], 10.0, "blend", 1.0), E.preset("surprise"))
    assert len(combine([a], 10.0)) == 11


@needs_data
def test_target_from_a_video_clip():
    from streamface.target import load_target_video

    t = load_target_video(D.clip_path("lwbsza"))
    assert t.image.shape == (288, 360, 3)
    fp = t.to_image.to_image(t.model.vertices[t.model.feature_points, :2])
    ref = D.reference_points(D.reference("lwbsza"), POINT_NAMES)
    err, _ = D.nme(fp[None], np.nanmedian(ref[:25], axis=0)[None], POINT_NAMES)
    assert err[0] < 0.1                                        # the target's points sit on that face


@needs_data
def test_ctrl_c_during_retarget_keeps_playable_outputs(tmp_path):
    import signal

    out, rec = tmp_path / "cut.mp4", tmp_path / "cut.csv"
    code, stdout, stderr = D.run_until_file_grows(
        ["retarget", str(D.clip_path("franck")), "--out", str(out), "--params-out", str(rec), "--size", "128",
         "--msaa", "0"], rec, 20000, signal.SIGINT)
    assert code == 130, stderr
    assert "wrote" not in stdout
    assert "stopping: finishing the frames already read" in stderr      # said before the held frames are drawn
    n = int(stderr.split("interrupted after ")[1].split()[0])
    assert 24 < n < 4800
    assert f"{out} and {rec} hold them" in stderr
    assert len(read_video(out)) == n
    assert len(list(csv.reader(rec.open()))) == n + 1


@needs_data
def test_a_smiling_photo_keeps_its_teeth_and_a_closed_mouth_its_dark_cavity():
    from streamface.points import POINT_INDEX
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target
    astro = load_target(D.DATA / "photos" / "astronaut.png")          # an open smile
    assert "teeth" in astro.part_texcoords and astro.teeth is not None
    assert "mouth_cavity" in load_target(D.DATA / "photos" / "astronaut.png", mouth="squeezed").part_texcoords
    closed = load_target(D.DATA / "photos" / "franck_neutral.png")
    assert not {"mouth_cavity", "teeth"} & set(closed.part_texcoords) and closed.teeth is None
    # at rest the rendered mouth is the photo's: teeth, not a dark slit
    rest = TargetRenderer(None, astro, samples=0).render(P.zeros()).astype(int)
    pts = astro.to_image.to_image(astro.model.vertices[astro.model.feature_points, :2])
    (x0, y0), (x1, _) = pts[POINT_INDEX["mouth_r_corner"]], pts[POINT_INDEX["mouth_l_corner"]]
    y0, y1 = int(pts[POINT_INDEX["lip_upper_inner"], 1]) - 1, int(pts[POINT_INDEX["lip_lower_inner"], 1]) + 2
    mouth = (slice(y0, y1), slice(int(x0) + 3, int(x1) - 2))
    assert np.abs(rest[mouth] - astro.image[mouth].astype(int)).mean() < 20


def test_an_opening_mouth_shows_the_photos_inside_not_its_lips_again():
    from streamface.points import POINT_INDEX
    from streamface.target import inside_the_lips
    pts = np.zeros((26, 2))
    pts[POINT_INDEX["lip_upper_inner"], 1], pts[POINT_INDEX["lip_lower_inner"], 1] = -0.80, -0.86
    cavity = np.array([[-0.2, -0.75], [0.0, -0.95], [0.2, -1.10], [0.1, -0.85]])
    uv = inside_the_lips(cavity, pts)
    assert np.array_equal(uv[:, 0], cavity[:, 0])
    assert uv[:, 1].max() == pytest.approx(-0.83 + 0.024) and uv[:, 1].min() == pytest.approx(-0.83 - 0.024)
    assert (np.diff(uv[np.argsort(cavity[:, 1]), 1]) > 0).all()           # order kept top to bottom
