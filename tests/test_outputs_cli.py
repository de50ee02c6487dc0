"""The output options on the command line, run on the shipped samples: the README's
retarget example, --vmc to a real UDP receiver, --out choices, Ctrl-C, warnings, plot."""
import csv
import signal
import socket
import subprocess
import threading

import av
import cv2
import numpy as np
import pytest

import shared_data as D
from cli_runner import cli_argv, run_cli
from streamface.samples import CLIP, PHOTO

osc_bundle = pytest.importorskip("pythonosc.osc_bundle")


class Collector(threading.Thread):
    """A UDP receiver on 127.0.0.1 that keeps every datagram until `stop`, then reads what is
    still queued (a loaded machine can start the sender late, after tens of seconds of start-up,
    or leave datagrams in the socket after the sender has exited)."""

    def __init__(self):
        super().__init__(daemon=True)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        # a starved reader thread must not lose datagrams: room for the whole clip's bundles
        # (the kernel caps this at net.core.rmem_max)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 22)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(0.2)
        self.stopping = threading.Event()
        self.address = f"127.0.0.1:{self.sock.getsockname()[1]}"
        self.datagrams = []
        self.start()

    def run(self):
        while True:
            try:
                self.datagrams.append(self.sock.recvfrom(65536)[0])
            except socket.timeout:
                if self.stopping.is_set():           # stopped and the queue read empty
                    return
            except OSError:
                return

    def stop(self):
        self.stopping.set()
        self.join(30)
        self.sock.close()


def test_the_readme_example_retargets_the_samples(tmp_path):
    """README: streamface retarget <sample clip> --target <sample photo> --out out.mp4 --side-by-side --params-out params.csv"""
    res = run_cli("retarget", CLIP, "--target", PHOTO, "--out", "out.mp4", "--side-by-side",
                  "--params-out", "params.csv", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert "face found in 75" in res.stdout and "warning" not in res.stderr
    with av.open(str(tmp_path / "out.mp4")) as c:
        stream = c.streams.video[0]
        assert (stream.codec_context.name, stream.codec_context.pix_fmt) == ("h264", "yuv420p")
        assert sum(1 for _ in c.decode(video=0)) == 75
    assert len(list(csv.reader((tmp_path / "params.csv").open()))) == 76


def test_vmc_reaches_a_receiver_every_frame(tmp_path):
    rx = Collector()
    try:
        res = run_cli("retarget", CLIP, "--target", PHOTO, "--out", "null", "--size", "128", "--msaa", "0",
                      "--vmc", rx.address)
    finally:
        rx.stop()
    assert res.returncode == 0, res.stderr
    assert len(rx.datagrams) == 75                      # one bundle per output frame
    times = []
    for data in rx.datagrams:
        msgs = list(osc_bundle.OscBundle(data))
        addresses = [m.address for m in msgs]
        assert addresses.count("/VMC/Ext/Blend/Apply") == 1 and addresses[-1] == "/VMC/Ext/Blend/Apply"
        head = [m for m in msgs if m.address == "/VMC/Ext/Bone/Pos" and m.params[0] == "Head"]
        assert len(head) == 1 and all(isinstance(v, float) for v in head[0].params[1:])
        values = {m.params[0]: m.params[1] for m in msgs if m.address == "/VMC/Ext/Blend/Val"}
        assert {"eyeBlinkLeft", "jawOpen", "mouthSmileLeft", "browInnerUp", "A", "Joy", "Blink_L"} <= set(values)
        assert all(isinstance(v, float) and 0.0 <= v <= 1.0 for v in values.values())
        times.append([m.params[0] for m in msgs if m.address == "/VMC/Ext/T"][0])
    assert times == sorted(times) and times[-1] == pytest.approx(74 / 25, abs=1e-3)
    # the speaker's mouth moves: jawOpen is not constant over the clip
    jaw = [{m.params[0]: m.params[1] for m in osc_bundle.OscBundle(d) if m.address == "/VMC/Ext/Blend/Val"}["jawOpen"]
           for d in rx.datagrams]
    assert max(jaw) - min(jaw) > 0.1


def test_an_unsendable_vmc_target_does_not_stop_the_stream():
    res = run_cli("retarget", CLIP, "--out", "null", "--size", "64", "--msaa", "0", "--vmc", "255.255.255.255:39539")
    assert res.returncode == 0, res.stderr
    assert "wrote null (75 frames" in res.stdout
    assert "75 VMC datagram(s) to 255.255.255.255:39539 could not be sent" in res.stderr


@pytest.mark.parametrize("args,message", [
    (["--out", "o"], "--out takes a video file"),
    (["--out", "null", "--vmc", "host:port"], "--vmc: expected HOST:PORT"),
    (["--out", "null", "--params-out", "missing/p.csv"], "folder missing does not exist"),
    (["--out", "vcam"], "vcam"),
    (["--out", "missing/frames/"], "folder missing does not exist"),      # frames: not made with parents
    (["--out", "null", "--gain", "abc"], "--gain: expected a number"),     # argparse's errors: one line too
    (["--out", "null", "--msaa", "3"], "invalid choice"),
    (["--out", "null", "--side_by_side"], "retarget: error: unrecognized arguments: --side_by_side "
                                          "(see streamface retarget --help)"),
])
def test_output_errors_are_one_line(tmp_path, args, message):
    res = run_cli("retarget", CLIP, "--size", "64", "--msaa", "0", *args, cwd=tmp_path)
    assert res.returncode != 0 and message in res.stderr, res.stderr
    assert "Traceback" not in res.stderr and len(res.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("outputs,message", [
    (["--out", "src.mp4"], "--out src.mp4 is one of the inputs"),
    (["--out", "null", "--params-out", "./src.mp4"], "--params-out src.mp4 is one of the inputs"),
    (["--out", "null", "--params-out", "photo.jpg"], "--params-out photo.jpg is one of the inputs"),
    (["--out", "same.mp4", "--params-out", "same.mp4"], "--out same.mp4 is also another output"),
])
def test_an_output_never_overwrites_an_input(tmp_path, outputs, message):
    for name, sample in (("src.mp4", CLIP), ("photo.jpg", PHOTO)):
        (tmp_path / name).write_bytes(sample.read_bytes())
    res = run_cli("retarget", "src.mp4", "--target", "photo.jpg", "--size", "64", *outputs, cwd=tmp_path)
    assert res.returncode == 2 and message in res.stderr, res.stderr
    assert "Traceback" not in res.stderr and len(res.stderr.strip().splitlines()) == 1
    for name, sample in (("src.mp4", CLIP), ("photo.jpg", PHOTO)):
        assert (tmp_path / name).read_bytes() == sample.read_bytes()
    assert not (tmp_path / "same.mp4").exists()


def test_extract_into_a_missing_folder_is_one_line(tmp_path):
    res = run_cli("extract", CLIP, "--out", tmp_path / "missing" / "p.csv")
    assert res.returncode == 2 and "does not exist" in res.stderr and "Traceback" not in res.stderr


def test_a_source_without_a_face_warns(tmp_path):
    clip = tmp_path / "wall.mp4"
    out = cv2.VideoWriter(str(clip), cv2.VideoWriter_fourcc(*"mp4v"), 25, (160, 120))
    rng = np.random.default_rng(0)
    for _ in range(20):
        out.write(cv2.GaussianBlur(rng.integers(0, 255, (120, 160, 3), dtype=np.uint8), (9, 9), 3))
    out.release()
    for cmd in (["retarget", clip, "--out", "null", "--size", "64", "--msaa", "0"],
                ["extract", clip, "--out", tmp_path / "p.csv"]):
        res = run_cli(*cmd)
        assert res.returncode == 0, res.stderr
        assert "warning: no face found in any of the 20 frames" in res.stderr


def test_ctrl_c_during_live_exits_like_retarget(tmp_path):
    """One rule: Ctrl-C -> 'interrupted' on stderr and exit 130, in live as in retarget."""
    import screen

    if not screen.available():
        pytest.skip("Xvfb and xwd (x11-apps) are not installed")
    rec, long_clip = tmp_path / "rec.csv", tmp_path / "long.mp4"
    cap = cv2.VideoCapture(str(CLIP))
    frames = [f for ok, f in iter(cap.read, (False, None)) if ok][:75]
    out = cv2.VideoWriter(str(long_clip), cv2.VideoWriter_fourcc(*"mp4v"), 25, frames[0].shape[1::-1])
    for f in frames * 8:                     # 24 s: still playing when the signal comes, however loaded the machine
        out.write(f)
    out.release()
    with screen.XScreen() as x:
        proc = subprocess.Popen(cli_argv("live", "--source", long_clip, "--size", "96", "--params-out", rec,
                                         "--max-seconds", "60"),
                                env=x.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        import time
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and (not rec.exists() or len(rec.read_text().splitlines()) < 3):
            time.sleep(0.1)
        proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "interrupted" in stderr and "Traceback" not in stderr


def test_plot_command(tmp_path):
    pytest.importorskip("matplotlib")
    rec = D.ROOT / "recordings" / "grid_bbaf2n.csv"
    res = run_cli("plot", rec, "--out", tmp_path / "rec.png", "--at", "30:50")
    assert res.returncode == 0, res.stderr
    assert "radar at frames 30-50" in res.stdout
    assert cv2.imread(str(tmp_path / "rec.png")).shape == (750, 1400, 3)


@pytest.mark.parametrize("vmc", ["127.0.0.1:abc", "no.such.host.invalid:39539"])
def test_a_bad_vmc_address_leaves_an_existing_recording_as_it_was(tmp_path, vmc):
    rec = tmp_path / "keep.csv"
    rec.write_text("an earlier run's recording\n")
    res = run_cli("retarget", CLIP, "--out", "null", "--params-out", rec, "--vmc", vmc)
    assert res.returncode == 2 and "--vmc" in res.stderr and "Traceback" not in res.stderr
    assert rec.read_text() == "an earlier run's recording\n"
