import csv

import cv2
import numpy as np
import pytest

from cli_runner import run_cli
from streamface import expressions as E
from streamface import params as P
from streamface.errors import StreamfaceError
from streamface.io.params_csv import HEADER, ParamsCsvWriter, read_params_csv
from streamface.pipeline.recording import RECORDING_EXTRA
from streamface.samples import CLIP as SAMPLE_CLIP
from streamface.samples import PHOTO as SAMPLE_PHOTO


def write_rows(path, header, rows):
    path.write_text("\n".join([",".join(header)] + [",".join(map(str, r)) for r in rows]) + "\n")


def test_round_trip(tmp_path):
    path = tmp_path / "p.csv"
    ps = [E.preset("happiness"), E.preset("blink"), P.zeros()]
    with ParamsCsvWriter(path) as w:
        for i, p in enumerate(ps):
            w.write(i, i / 25, i != 2, p)
    t = read_params_csv(path)
    assert np.allclose(t.params, ps, atol=1e-5) and list(t.found) == [True, True, False]
    assert not t.problems and not t.missing_channels


def test_reader_takes_what_is_valid(tmp_path):
    path = tmp_path / "odd.csv"
    header = ["time_s", "extra", "zygomatic_major_l", "frame", "orbicularis_oculi_r"]   # reordered, extra, missing
    rows = [[0.0, "x", 0.5, 0, 0.1], [0.04, "y", "abc", 1, 0.2], [0.08, "z", "nan", 2, 0.3],
            [-0.02, "w", 0.4, 3, 0.4], [0.12, "v", 7.0, 4, -3.0], [0.16, "u", 0.2]]
    write_rows(path, header, rows)
    t = read_params_csv(path)
    assert list(t.frame) == [0, 4]
    assert t.params[0, P.CHANNEL_INDEX["zygomatic_major_l"]] == 0.5
    assert t.params[1, P.CHANNEL_INDEX["zygomatic_major_l"]] == 1.0          # clamped
    assert t.params[1, P.CHANNEL_INDEX["orbicularis_oculi_r"]] == -1.0
    text = " ".join(t.problems)
    assert "line 3" in text and "line 4" in text and "line 5" in text and "line 7" in text and "clamped" in text
    assert "zygomatic_major_r" in t.missing_channels


@pytest.mark.parametrize("content, message", [("", "empty"), ("a,b\n1,2\n", "no 'time_s'"),
                                               ("time_s,foo\n0,1\n", "none of the 22"),
                                               ("time_s,corrugator_r\n0,x\n", "no valid row")])
def test_reader_rejects_unusable_files(tmp_path, content, message):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(StreamfaceError, match=message):
        read_params_csv(path)




@pytest.mark.parametrize("zones", ["shared", "exclusive", "overlap"])
def test_synth_then_solve_recovers_the_expression(tmp_path, zones):
    params = tmp_path / "p.csv"
    truth = [P.zeros()] * 3 + [E.preset("surprise")] * 3 + [E.preset("mouth_open")] * 3
    with ParamsCsvWriter(params) as w:
        for i, p in enumerate(truth):
            w.write(i, i / 25, True, p)
    frames = tmp_path / "actor"            # lossless PNG frames: the solver, not a codec, is measured here
    res = run_cli("synth", str(params), "--out", f"{frames}/", "--size", "384", "--zones", zones)
    assert res.returncode == 0, res.stderr
    assert len(list(frames.glob("frame_*.png"))) == len(truth)
    out = tmp_path / "solved.csv"
    # the solving is measured here, from the true neutral (finding it: the next test)
    res = run_cli("solve", str(frames), "--out", str(out), "--zones", zones,
                  "--neutral", str(frames / "frame_000000.png"))
    assert res.returncode == 0, res.stderr
    rows = list(csv.reader(out.open()))
    assert rows[0] == HEADER + list(RECORDING_EXTRA) and len(rows) == len(truth) + 1
    got = np.array([[float(c) for c in r[3:3 + P.N_CHANNELS]] for r in rows[1:]])
    mouth = np.array([n.startswith(("zygomatic", "angular", "orbicularis_oris")) for n in P.CHANNELS])
    assert np.abs(got[:3][:, ~mouth]).max() < 0.15  # the neutral itself, within the extraction noise
    # with shared or overlapping zones the corners' every motion has a channel (width:
    # the radial mouth, 0.15 eye distances per unit; lift and fall: zygomatic, angular
    # depressor), and the finder's corners settle by up to 3% of the eye distance
    # between the acquisition frame and the tracked ones
    assert np.abs(got[:3][:, mouth]).max() < 0.3
    v = P.CHANNEL_INDEX["orbicularis_oris_vertical"]
    assert got[6:, v].mean() > 0.5                                           # mouth opening found
    assert got[3:6, P.CHANNEL_INDEX["frontalis_major_l"]].mean() > 0.3       # brows raised


def test_solve_finds_the_neutral_when_the_clip_starts_smiling(tmp_path):
    params = tmp_path / "p.csv"
    truth = [E.preset("happiness")] * 4 + [P.zeros()] * 8 + [E.preset("surprise")] * 3
    with ParamsCsvWriter(params) as w:
        for i, p in enumerate(truth):
            w.write(i, i / 25, True, p)
    frames = tmp_path / "actor"
    assert run_cli("synth", str(params), "--out", f"{frames}/", "--size", "384").returncode == 0
    out = tmp_path / "solved.csv"
    res = run_cli("solve", str(frames), "--out", str(out))
    assert res.returncode == 0, res.stderr
    got = read_params_csv(out).params
    smile = [P.CHANNEL_INDEX[f"zygomatic_major_{s}"] for s in "rl"]
    # a first-frame neutral would read the smile as rest and the rest as its opposite
    # (the tracker's point smoothing takes a few frames to follow a step)
    assert got[:4, smile].mean() > 0.5
    assert np.abs(got[8:12]).max() < 0.2
    assert got[13:, P.CHANNEL_INDEX["frontalis_major_l"]].mean() > 0.3


def test_one_photo_as_the_source_gives_one_frame(tmp_path):
    # the sample photo's right inner brow is not found: the neutral is built without it
    # (it ended in a traceback: no frame of the window had the points to measure)
    out = tmp_path / "still.csv"
    res = run_cli("solve", str(SAMPLE_PHOTO), "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert "Traceback" not in res.stderr and "Warning" not in res.stderr
    got = read_params_csv(out).params
    assert got.shape == (1, P.N_CHANNELS) and np.isfinite(got).all()
    assert np.abs(got).max() < 0.3                  # the photo is its own neutral: at rest


def test_synth_on_a_target_photo(tmp_path):
    params = tmp_path / "p.csv"
    with ParamsCsvWriter(params) as w:
        for i, name in enumerate(["neutral", "blink", "mouth_open"]):
            w.write(i, i / 25, True, E.preset(name))
    video = tmp_path / "astro.mp4"
    res = run_cli("synth", str(params), "--out", str(video), "--target", str(SAMPLE_PHOTO), "--framing", "photo")
    assert res.returncode == 0, res.stderr
    cap = cv2.VideoCapture(str(video))
    frames = [cap.read()[1] for _ in range(3)]
    assert frames[0].shape == (512, 512, 3)
    photo = cv2.imread(str(SAMPLE_PHOTO))
    assert np.abs(frames[0].astype(int) - photo.astype(int)).mean() < 12     # the face sits in its photo
    assert np.abs(frames[2].astype(int) - frames[0].astype(int)).sum() > 0


def test_commands_report_bad_inputs_in_one_line(tmp_path):
    res = run_cli("synth", str(tmp_path / "none.csv"), "--out", str(tmp_path / "x.mp4"))
    assert res.returncode == 2 and "no such recording" in res.stderr and "Traceback" not in res.stderr
    empty = tmp_path / "e.csv"
    empty.write_text("")
    res = run_cli("synth", str(empty), "--out", str(tmp_path / "x.mp4"))
    assert res.returncode == 2 and "empty" in res.stderr
    res = run_cli("solve", str(tmp_path / "none.mp4"), "--out", str(tmp_path / "x.csv"))
    assert res.returncode == 2 and "no such file" in res.stderr
    res = run_cli("synth", str(empty), "--out", str(tmp_path / "x.mp4"), "--target", str(tmp_path / "nope.png"))
    assert res.returncode == 2
    res = run_cli("retarget", str(SAMPLE_CLIP), "--out", "null", "--target", str(SAMPLE_CLIP))
    assert res.returncode == 2 and "--target-video" in res.stderr and "Traceback" not in res.stderr
