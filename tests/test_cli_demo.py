
import cv2
import numpy as np

import shared_data as D
from streamface.expressions import timeline
from cli_runner import run_cli




def test_demo_writes_a_playable_video_with_the_requested_frames(tmp_path):
    out = tmp_path / "demo.mp4"
    res = run_cli("demo", "--out", str(out), "--size", "160x128", "--frames", "17", "--fps", "24")
    assert res.returncode == 0, res.stderr
    assert str(out) in res.stdout
    cap = cv2.VideoCapture(str(out))
    frames = []
    while True:
        ok, f = cap.read()
        if not ok:
            break
        frames.append(f)
    assert len(frames) == 17
    assert frames[0].shape == (128, 160, 3)
    assert cap.get(cv2.CAP_PROP_FPS) == 24
    assert not np.array_equal(frames[0], frames[-1])      # the face moves


def test_help_and_version():
    res = run_cli("--help")
    assert res.returncode == 0 and "demo" in res.stdout
    assert run_cli("--version").stdout.startswith("streamface ")


def test_bad_arguments_give_one_line_errors(tmp_path):
    for args in (["demo", "--size", "abc"], ["demo", "--frames", "0"], ["demo", "--fps", "-3"]):
        res = run_cli(*args)
        assert res.returncode == 2 and "Traceback" not in res.stderr
    res = run_cli("demo", "--out", str(tmp_path / "missing" / "x.mp4"), "--frames", "2")
    assert res.returncode == 2
    assert res.stderr.strip().count("\n") == 0 and "does not exist" in res.stderr
    res = run_cli("demo", "--out", str(tmp_path / "x.gif"), "--frames", "2")
    assert res.returncode == 2 and "--out takes" in res.stderr and res.stderr.strip().count("\n") == 0


def test_demo_writes_png_frames_into_a_folder(tmp_path):
    res = run_cli("demo", "--out", str(tmp_path / "frames") + "/", "--size", "48", "--frames", "3")
    assert res.returncode == 0, res.stderr
    pngs = sorted((tmp_path / "frames").glob("frame_*.png"))
    assert [p.name for p in pngs] == ["frame_000000.png", "frame_000001.png", "frame_000002.png"]
    assert cv2.imread(str(pngs[1])).shape == (48, 48, 3)
    for t in ("1.5", "-0.1"):
        res = run_cli("play", "a.csv", "b.csv", "--blend", t, "--out", "null")
        assert res.returncode == 2 and "[0, 1]" in res.stderr and res.stderr.strip().count("\n") == 0


def test_timeline_tours_the_presets_with_blinks():
    t = np.arange(0, 20, 1 / 30)
    p = np.array([timeline(x) for x in t])
    assert p.shape == (len(t), 22)
    step = np.abs(np.diff(p, axis=0)).max(axis=0)
    assert (step[:18] < 0.2).all() and (step[20:] < 0.2).all()   # smooth transitions
    assert (step[18:20] < 0.7).all()                              # blinks are quick but not one frame
    eyes = p[:, 18:20].min(axis=1)
    assert (eyes > 0.95).sum() >= 5                               # blinks close both eyes


def test_ctrl_c_leaves_a_playable_video(tmp_path):
    import signal

    out = tmp_path / "cut.mp4"
    code, stdout, stderr = D.run_until_file_grows(["demo", "--out", str(out), "--size", "64", "--frames", "1000000"],
                                                  out, 20000, signal.SIGINT)
    assert code == 130, stderr
    assert "Traceback" not in stderr and "wrote" not in stdout
    n_written = int(stderr.split("interrupted after ")[1].split()[0])
    cap = cv2.VideoCapture(str(out))
    n_read = 0
    while cap.read()[0]:
        n_read += 1
    assert n_read == n_written > 0
