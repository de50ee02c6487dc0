"""Video files through PyAV: H.264 in .mp4, VP9 in .webm, MJPEG in .avi; errors in one line."""
import sys

import av
import numpy as np
import pytest

from streamface.errors import StreamfaceError
from streamface.io.sinks import open_sink
from streamface.io.video import VideoWriter


def frames(n, w, h):
    """Moving gradients: a content the encoders must keep recognisable."""
    y, x = np.mgrid[0:h, 0:w]
    return [np.stack([(x * 255 // w + 7 * i) % 256, y * 255 // h, np.full_like(x, 40 + 5 * i)], -1).astype(np.uint8)
            for i in range(n)]


def decode(path):
    with av.open(str(path)) as c:
        s = c.streams.video[0]
        images = [f.to_ndarray(format="rgb24") for f in c.decode(video=0)]
        return s.codec_context.name, s.codec_context.pix_fmt, images


@pytest.mark.parametrize("ending,codec,pix_fmt", [(".mp4", "h264", "yuv420p"), (".webm", "vp9", "yuv420p"),
                                                  (".avi", "mjpeg", "yuvj420p")])
@pytest.mark.parametrize("threaded", [True, False])
def test_codec_and_content(tmp_path, ending, codec, pix_fmt, threaded):
    src = frames(12, 160, 96)
    path = tmp_path / f"v{ending}"
    with VideoWriter(path, 160, 96, 25, threaded=threaded) as w:
        for f in src:
            w.write(f)
        assert w.codec == codec
    name, fmt, images = decode(path)
    assert (name, fmt) == (codec, pix_fmt)
    assert len(images) == 12 and images[0].shape == (96, 160, 3)
    err = [np.abs(a.astype(int) - b.astype(int)).mean() for a, b in zip(images, src)]
    assert max(err) < 6, err


def test_odd_size_is_padded_to_even(tmp_path):
    path = tmp_path / "odd.mp4"
    with VideoWriter(path, 101, 77, 25) as w:
        for f in frames(3, 101, 77):
            w.write(f)
    name, _, images = decode(path)
    assert name == "h264" and images[0].shape == (78, 102, 3)


def test_interrupted_writer_leaves_a_playable_file(tmp_path):
    path = tmp_path / "cut.mp4"
    with pytest.raises(KeyboardInterrupt):
        with VideoWriter(path, 64, 64, 25) as w:
            for k, f in enumerate(frames(30, 64, 64)):
                w.write(f)
                if k == 9:
                    raise KeyboardInterrupt
    assert len(decode(path)[2]) == 10


def test_wrong_frame_size_and_closing_twice(tmp_path):
    w = VideoWriter(tmp_path / "a.mp4", 64, 64, 25)
    with pytest.raises(ValueError):
        w.write(np.zeros((32, 64, 3), np.uint8))
    w.write(np.zeros((64, 64, 3), np.uint8))
    w.close()
    w.close()
    assert len(decode(tmp_path / "a.mp4")[2]) == 1


def test_without_pyav_one_line(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "av", None)          # import av raises ImportError
    with pytest.raises(StreamfaceError, match="pip install av"):
        VideoWriter(tmp_path / "a.mp4", 64, 64, 25)


@pytest.mark.parametrize("spec,message", [("o", "--out takes a video file"), ("out.mkv", "--out takes"),
                                          ("missing/o.mp4", "does not exist")])
def test_sink_choices(tmp_path, spec, message):
    with pytest.raises(StreamfaceError, match=message) as e:
        open_sink(str(tmp_path / spec), 25)
    assert "\n" not in str(e.value)
    if spec == "o":
        assert all(w in str(e.value) for w in (".mp4", ".webm", "ending in /", "vcam", "null"))


def test_png_folder_needs_a_slash_or_an_existing_folder(tmp_path):
    with open_sink(f"{tmp_path}/frames/", 25) as sink:
        sink.write(np.zeros((8, 8, 3), np.uint8))
    assert (tmp_path / "frames" / "frame_000000.png").is_file()
    assert type(open_sink(str(tmp_path / "frames"), 25)).__name__ == "PngSink"


def test_virtual_camera_without_a_device_is_one_line():
    pytest.importorskip("pyvirtualcam")
    sink = open_sink("vcam", 25)
    try:
        sink.write(np.zeros((64, 64, 3), np.uint8))
    except StreamfaceError as e:
        assert "\n" not in str(e) and "virtual camera" in str(e)
    else:                                   # a machine with v4l2loopback: the frame went out
        assert sink.frames == 1
    finally:
        sink.close()
