"""What the live window shows, captured from a private X screen (Xvfb + xwd)."""
import subprocess

import cv2
import numpy as np
import pytest

import screen
from cli_runner import cli_argv
from streamface import params as P
from streamface.render.target_renderer import TargetRenderer
from streamface.target import load_target

pytestmark = pytest.mark.skipif(not screen.available(), reason="Xvfb and xwd (x11-apps) are not installed")


def _still_clip(path, image_rgb, seconds=20, fps=25):
    h, w = image_rgb.shape[:2]
    out = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, (w, h))
    bgr = cv2.cvtColor(image_rgb, cv2.COLOR_RGB2BGR)
    for _ in range(seconds * fps):
        out.write(bgr)
    out.release()
    return path


def _correlation(a, b):
    ga = cv2.cvtColor(a, cv2.COLOR_RGB2GRAY).astype(float)
    gb = cv2.cvtColor(cv2.resize(b, (a.shape[1], a.shape[0]), interpolation=cv2.INTER_AREA),
                      cv2.COLOR_RGB2GRAY).astype(float)
    if ga.std() == 0 or gb.std() == 0:
        return 0.0
    return float(np.corrcoef(ga.ravel(), gb.ravel())[0, 1])


def _capture_live(args, shows, wait_s=15.0):
    """The live window's picture once `shows(picture)` holds (checked each second,
    after calibration and the first draws) or, failing that, after `wait_s` seconds:
    a loaded machine may take several seconds to show the target."""
    import time

    with screen.XScreen() as x:
        proc = subprocess.Popen(cli_argv("live", *args, "--max-seconds", "90"),
                                env=x.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            x.capture_window("streamface live", timeout_s=90.0)  # the window exists (slow on a loaded machine)
            deadline = time.monotonic() + wait_s
            while True:
                time.sleep(1.0)
                shot = x.capture_window("streamface live")
                if shows(shot) or time.monotonic() > deadline:
                    break
        finally:
            proc.terminate()
            out, err = proc.communicate(timeout=60)
    return shot, err


def test_live_window_shows_the_generic_face(tmp_path):
    size = 256
    neutral = TargetRenderer((size, size), None, samples=0).render(P.zeros())
    clip = _still_clip(tmp_path / "still.mp4", neutral)
    shot, err = _capture_live(["--source", str(clip), "--size", str(size)],
                              lambda shot: shot.max() > 0 and _correlation(shot, neutral) >= 0.5)
    assert shot.shape[:2] == (size, size), err
    assert shot.max() > 0, "the window is black"
    assert _correlation(shot, neutral) >= 0.5


def test_live_window_shows_the_target_photo(tmp_path):
    from streamface.samples import CLIP, PHOTO as photo

    ok, first = cv2.VideoCapture(str(CLIP)).read()           # a GRID speaker's first frame, held still
    assert ok
    face = cv2.cvtColor(first, cv2.COLOR_BGR2RGB)
    clip = _still_clip(tmp_path / "still.mp4", face)
    target = cv2.cvtColor(cv2.imread(str(photo)), cv2.COLOR_BGR2RGB)
    x0, y0, x1, y1 = (round(c) for c in TargetRenderer((256, 256), load_target(photo), samples=0,
                                                       framing="face").crop)     # live's default framing
    face_crop = target[y0:y1, x0:x1]
    shot, err = _capture_live(["--source", str(clip), "--target", str(photo), "--size", "256"],
                              lambda shot: _correlation(shot, face_crop) >= 0.5)
    assert _correlation(shot, face_crop) >= 0.5, err


def test_the_readouts_fps_is_the_last_seconds_rate_not_one_gaps():
    from streamface.commands.live import LiveView

    view = LiveView(None, np.zeros((4, 4, 3), np.uint8), None, None)
    t, rates = 100.0, []
    for i in range(72):                          # 24 fps, every sixth frame 30 ms late, the next on time
        t += 1 / 24 + (0.03 if i % 6 == 0 else -0.03 if i % 6 == 1 else 0.0)
        rates.append(view._rate(t))
    assert all(22.0 < r < 26.0 for r in rates[30:]), rates[30:]   # (1 / one gap read 11.6 to 86 fps)


def test_live_summary_says_when_no_latency_was_measured(capsys):
    from streamface.cli_outputs import live_summary

    r = {"interrupted": False, "shown": 28, "seconds": 1.1, "dropped": 0, "latency_p50_ms": 0.0,
         "latency_p99_ms": 0.0, "measured": 0}
    live_summary(r)
    assert "no latency measured" in capsys.readouterr().out
    live_summary({**r, "measured": 5, "latency_p50_ms": 11.0, "latency_p99_ms": 19.5})
    assert "p50 11.0 ms, p99 19.5 ms" in capsys.readouterr().out
