"""Video sources: the container's timestamps, and a source that fails mid-stream."""
import fractions

import cv2
import numpy as np
import pytest

import streamface.io.sources as sources
from cli_runner import run_cli
from streamface.io.sources import SourceFailure, VideoFileSource, frames_until_failure, open_source


def write_avi(path, n, size=64, fps=25):
    """An MJPG AVI of n numbered gray frames."""
    w = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), fps, (size, size))
    for i in range(n):
        img = np.full((size, size, 3), (i * 5) % 256, np.uint8)
        cv2.putText(img, str(i), (4, size // 2), cv2.FONT_HERSHEY_SIMPLEX, 0.8, (255, 255, 255), 2)
        w.write(img)
    w.release()
    return path


def cut(path, fraction, out):
    data = path.read_bytes()
    out.write_bytes(data[: int(len(data) * fraction)])
    return out


def test_a_complete_file_ends_cleanly_at_its_frame_times(tmp_path):
    src = open_source(str(write_avi(tmp_path / "full.avi", 50)))
    frames = list(frames_until_failure(src))
    assert len(frames) == 50 and src.failure == ""
    assert np.allclose([f.time_s for f in frames], np.arange(50) / 25)


def test_a_file_cut_mid_way_is_a_source_failure(tmp_path):
    cut_file = cut(write_avi(tmp_path / "full.avi", 50), 0.6, tmp_path / "cut.avi")
    src = open_source(str(cut_file))
    frames = list(frames_until_failure(src))
    assert 5 < len(frames) < 45
    assert "cut or damaged" in src.failure and "2.00 s" in src.failure
    with pytest.raises(SourceFailure):
        list(open_source(str(cut_file)))


def test_retarget_of_a_cut_file_exits_3_and_keeps_every_frame_before_the_cut(tmp_path):
    cut_file = cut(write_avi(tmp_path / "full.avi", 50), 0.6, tmp_path / "cut.avi")
    n = len(list(frames_until_failure(open_source(str(cut_file)))))
    out, rec = tmp_path / "out.avi", tmp_path / "rec.csv"
    res = run_cli("retarget", cut_file, "--out", out, "--params-out", rec, "--size", "64", "--msaa", "0")
    assert res.returncode == 3, res.stderr
    assert f"stopped after {n} frames" in res.stderr and res.stderr.strip().count("\n") == 0
    cap = cv2.VideoCapture(str(out))
    assert int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) == n
    assert len(rec.read_text().splitlines()) == n + 1


class FakeCapture:
    """cv2.VideoCapture stand-in: `good` frames, then failed reads; no container times."""

    def __init__(self, good, fps=30.0):
        self.good, self.fps, self.reads = good, fps, 0

    def isOpened(self):
        return True

    def read(self):
        self.reads += 1
        if self.reads > self.good:
            return False, None
        return True, np.zeros((8, 8, 3), np.uint8)

    def get(self, prop):
        return {cv2.CAP_PROP_FPS: self.fps, cv2.CAP_PROP_POS_MSEC: float("nan")}.get(prop, 0.0)

    def release(self):
        pass


def test_a_camera_that_stops_delivering_is_a_source_failure(monkeypatch):
    cam = FakeCapture(good=4)
    monkeypatch.setattr(sources.cv2, "VideoCapture", lambda index: cam)
    src = open_source("0")
    frames = list(frames_until_failure(src))
    assert len(frames) == 4 and src.failure == "camera 0 stopped delivering frames"
    assert cam.reads == 4 + sources.CAMERA_RETRIES            # a failed read is retried first


def test_without_container_times_frames_are_stamped_i_over_fps(monkeypatch, tmp_path):
    f = tmp_path / "x.avi"
    f.write_bytes(b"not empty")
    monkeypatch.setattr(sources.cv2, "VideoCapture", lambda path: FakeCapture(good=5, fps=20.0))
    src = VideoFileSource(f)
    assert [fr.time_s for fr in src] == pytest.approx([0, 0.05, 0.1, 0.15, 0.2])


def test_a_variable_frame_rate_file_keeps_its_timestamps(tmp_path):
    av = pytest.importorskip("av")
    times_ms = [0, 40, 80, 200, 240, 400, 433, 466, 700, 740]
    path = tmp_path / "vfr.mkv"
    with av.open(str(path), "w") as c:
        s = c.add_stream("mpeg4", rate=25)
        s.width, s.height, s.pix_fmt = 64, 64, "yuv420p"
        s.time_base = s.codec_context.time_base = fractions.Fraction(1, 1000)
        for i, t in enumerate(times_ms):
            frame = av.VideoFrame.from_ndarray(np.full((64, 64, 3), i * 20, np.uint8), format="rgb24")
            frame.pts, frame.time_base = t, fractions.Fraction(1, 1000)
            for pkt in s.encode(frame):
                c.mux(pkt)
        for pkt in s.encode():
            c.mux(pkt)
    src = open_source(str(path))
    frames = list(frames_until_failure(src))
    assert [round(f.time_s * 1000) for f in frames] == times_ms
    assert src.failure == ""            # the container's length estimate is no cut


def test_reading_ahead_gives_the_same_frames_and_failure_and_stops_its_thread_when_left(tmp_path):
    import threading

    from streamface.io.sources import read_ahead

    def readers():
        return [t for t in threading.enumerate() if t.name == "streamface-read-ahead"]

    whole = write_avi(tmp_path / "a.avi", 30)
    cut_file = cut(whole, 0.6, tmp_path / "cut.avi")
    for path in (whole, cut_file):
        plain_src, ahead_src = open_source(str(path)), open_source(str(path))
        plain, ahead = list(frames_until_failure(plain_src)), list(read_ahead(ahead_src, 3))
        assert [f.index for f in ahead] == [f.index for f in plain] and len(plain) > 5
        assert all(np.array_equal(a.image, b.image) and a.time_s == b.time_s for a, b in zip(ahead, plain))
        assert ahead_src.failure == plain_src.failure
    assert ahead_src.failure                                        # the cut file failed, in both
    it = read_ahead(open_source(str(whole)), 2)
    assert next(it).index == 0 and readers()
    it.close()                                                      # left after one frame: the thread ends
    assert not readers()
