import signal

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import shared_data as D
from streamface.errors import StreamfaceError
from streamface.io.params_csv import HEADER, read_params_csv
from streamface.io.sources import Frame, FrameSource, frames_until_failure
from streamface.pipeline.retargeter import Retargeter
from streamface.render.target_renderer import TargetRenderer
from cli_runner import run_cli

needs_data = pytest.mark.skipif(not D.available(), reason="../shared/data is absent")


class Unplugged(FrameSource):
    """A camera that delivers n frames, then fails."""

    def __init__(self, frames, n):
        self.frames, self.n, self.name = frames, n, "fake camera"

    def __iter__(self):
        for i in range(self.n):
            yield Frame(i, i / 25, self.frames[i % len(self.frames)])
        raise OSError("device disconnected")


def test_a_failing_source_ends_the_stream_and_says_why():
    src = Unplugged([np.zeros((100, 100, 3), np.uint8)], 7)
    got = list(frames_until_failure(src))
    assert len(got) == 7 and "device disconnected" in src.failure


class FlakyRenderer:
    """Renders through a real TargetRenderer but raises on its 5th frame."""

    def __init__(self):
        self.inner = TargetRenderer((96, 96), samples=0)
        self.calls = 0
        self.last_deform_s = 0.0
        self.renderer = self.inner.renderer

    def render(self, p, pose=None):
        self.calls += 1
        if self.calls == 5:
            raise RuntimeError("GPU hiccup")
        out = self.inner.render(p, pose)
        self.last_deform_s = self.inner.last_deform_s
        return out


def test_an_exception_in_one_stage_skips_that_frame_only():
    rt = Retargeter(FlakyRenderer(), calibration_frames=1)
    frame = TargetRenderer((320, 320), samples=0).render(np.zeros(22))[:, :, ::-1].copy()
    results = []
    for i in range(10):
        results += rt.push(i, i / 25, frame)
    results += rt.flush()                 # the last frame waits for the pose after it (pipeline.pose_ahead)
    assert [r.index for r in results] == list(range(10))
    assert rt.errors == 1 and "GPU hiccup" in rt.last_error
    assert all(r.image is not None for r in results)


@needs_data
def test_sigkill_leaves_a_parseable_recording(tmp_path):
    rec = tmp_path / "rec.csv"
    D.run_until_file_grows(["retarget", str(D.clip_path("franck")), "--out", "null", "--params-out", str(rec),
                            "--size", "96", "--msaa", "0"], rec, 30000, signal.SIGKILL)
    track = read_params_csv(rec)
    rows = rec.read_text().splitlines()
    assert len(track.params) >= len(rows) - 2                # at most the row being written is lost
    assert list(track.frame) == list(range(len(track.params)))


@settings(max_examples=150, deadline=None)
@given(st.lists(st.text(alphabet="0123456789.,-naNinf abc\\t", max_size=60), max_size=8))
def test_the_recording_reader_never_crashes(tmp_path_factory, lines):
    path = tmp_path_factory.mktemp("fuzz") / "r.csv"
    header = ",".join(HEADER[:3] + ["zygomatic_major_r", "orbicularis_oculi_l"])
    path.write_text("\n".join([header] + lines))
    try:
        t = read_params_csv(path)
    except StreamfaceError:
        return
    assert np.isfinite(t.params).all() and (np.diff(t.time_s) >= 0).all()


@needs_data
def test_face_covered_then_back_is_reacquired_within_ten_frames():
    from streamface.vision.extract import Extractor

    cap = __import__("cv2").VideoCapture(str(D.clip_path("sbia1a")))
    frames = [cap.read()[1] for _ in range(75)]
    ex = Extractor()
    found = []
    for k, f in enumerate(frames):
        g = f.copy()
        if 25 <= k < 50:
            g[40:260, 100:280] = (60, 70, 80)               # a hand over the face
        found.append(ex.process(g, k / 25).found)
    assert all(found[:25]) and not any(found[30:50])
    assert any(found[50:60]) and all(found[60:])             # back within 10 frames, and it stays


@needs_data
def test_retarget_holds_the_last_expression_while_the_face_is_gone(tmp_path):
    import cv2

    cap = cv2.VideoCapture(str(D.clip_path("lbax4n")))
    frames = [cap.read()[1] for _ in range(75)]
    rt = Retargeter(TargetRenderer((96, 96), samples=0), calibration_frames=25)
    results = []
    for k, f in enumerate(frames):
        g = f if not (40 <= k < 60) else np.zeros_like(f)     # the face goes away
        results += rt.push(k, k / 25, g)
    gone = [r for r in results if 41 <= r.index < 60]
    assert not any(r.found for r in gone)
    assert all(np.array_equal(r.params, gone[0].params) for r in gone)


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 300), st.integers(1, 300), st.sampled_from([1, 3, 4]), st.integers(0, 2**31))
def test_the_extractor_never_raises_on_random_frames(h, w, channels, seed):
    from streamface.vision.extract import Extractor

    rng = np.random.default_rng(seed)
    shape = (h, w) if channels == 1 else (h, w, channels)
    ex = Extractor()
    for _ in range(3):
        fp = ex.process(rng.integers(0, 256, shape, dtype=np.uint8))
        assert fp.points.shape == (26, 2) and fp.confidence.shape == (26,)
    assert ex.errors == 0




@pytest.mark.parametrize("content", [b"", b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00", bytes(range(256)) * 20])
def test_broken_png_files_are_one_line_errors(tmp_path, content):
    bad = tmp_path / "face.png"
    bad.write_bytes(content)
    for cmd in (["extract", str(bad), "--out", str(tmp_path / "p.csv")],
                ["retarget", str(bad), "--out", "null"]):
        res = run_cli(*cmd)
        assert res.returncode == 2 and "cannot read" in res.stderr and "Traceback" not in res.stderr


def test_a_missing_camera_is_a_one_line_error(tmp_path):
    res = run_cli("extract", "7", "--out", str(tmp_path / "p.csv"))
    assert res.returncode == 2 and "camera 7 is not available" in res.stderr
    assert res.stderr.strip().count("\n") == 0
