import csv

import cv2
import numpy as np
import pytest

import shared_data as D
from streamface.points import EYE_R, POINT_NAMES, FacePoints, eye_aspect_ratio
from streamface.vision.extract import Extractor, as_bgr
from streamface.vision.shape import MEAN_SHAPE, Similarity, fit_similarity
from cli_runner import run_cli

needs_data = pytest.mark.skipif(not D.available(), reason="../shared/data is absent")


def clip_frames(name, n):
    cap = cv2.VideoCapture(str(D.clip_path(name)))
    frames = []
    for _ in range(n):
        ok, f = cap.read()
        if not ok:
            break
        frames.append(f)
    return frames


def test_similarity_round_trip():
    sim = Similarity(70.0, 0.3, 200.0, 150.0)
    img = sim.to_image(MEAN_SHAPE)
    fit = fit_similarity(MEAN_SHAPE, img)
    assert np.allclose([fit.scale, fit.angle, fit.tx, fit.ty], [70, 0.3, 200, 150])
    assert np.allclose(fit.to_model(img), MEAN_SHAPE)
    # the subject's right eye is on the image's left
    assert img[POINT_NAMES.index("eye_r_outer"), 0] < img[POINT_NAMES.index("eye_l_outer"), 0] or sim.angle > 1.5


def test_eye_aspect_ratio():
    pts = np.full((26, 2), np.nan)
    pts[list(EYE_R)] = [(0, 0), (1, -1), (2, -1), (3, 0), (2, 1), (1, 1)]
    ear = eye_aspect_ratio(pts)
    assert ear[0] == pytest.approx((2 + 2) / (2 * 3)) and np.isnan(ear[1])


@pytest.mark.parametrize("frame", [
    np.zeros((360, 640, 3), np.uint8),                    # black
    np.full((360, 640, 3), 255, np.uint8),                # overexposed
    np.zeros((40, 40, 3), np.uint8),                      # smaller than 64 px
    np.zeros((1, 1, 3), np.uint8),                        # 1x1
    np.full((63, 63, 3), 128, np.uint8),                  # 63x63
    np.zeros((4320, 7680, 3), np.uint8),                  # 8K
    np.random.default_rng(0).integers(0, 255, (288, 360), dtype=np.uint8),   # grayscale noise
    np.zeros((100, 100, 4), np.uint8),                    # BGRA
    np.full((120, 160), np.nan, np.float32),              # float with NaN
    np.zeros((0, 0, 3), np.uint8),                        # empty
    np.zeros((10, 10, 2), np.uint8),                      # two channels
    "not an image",
])
def test_bad_frames_give_not_found_and_never_raise(frame):
    fp = Extractor().process(frame)
    assert isinstance(fp, FacePoints) and not fp.found and np.isnan(fp.points).all()


def test_as_bgr_conversions():
    assert as_bgr(np.zeros((5, 5), np.uint16)).shape == (5, 5, 3)
    assert as_bgr(np.ones((5, 5, 4), np.uint8)).shape == (5, 5, 3)
    assert as_bgr(np.full((5, 5, 3), 0.5, np.float32)).max() == 127
    assert as_bgr(np.zeros((5, 5, 3), np.int64)) is None


@needs_data
def test_real_clip_found_and_close_to_reference():
    name = "sbia1a"
    frames = clip_frames(name, 75)
    ref = D.reference_points(D.reference(name), POINT_NAMES)[: len(frames)]
    ex = Extractor()
    fps = [ex.process(f) for f in frames]
    found = np.array([fp.found for fp in fps])
    assert found.mean() > 0.95 and ex.acquisitions == 1       # Haar once, then tracking
    per_frame, _ = D.nme(np.array([fp.points for fp in fps]), ref, POINT_NAMES)
    assert np.nanmedian(per_frame[found]) < 0.06
    ear = np.array([fp.ear for fp in fps])[found]
    assert np.isfinite(ear).all() and (ear > 0.05).all() and (ear < 0.8).all()


def test_named_points_are_the_finders_points_moved_by_the_offsets():
    from streamface.points import POINT_INDEX
    from streamface.vision import parts
    ex = Extractor()
    raw = MEAN_SHAPE.copy()
    out = ex._named(raw)
    lid = [POINT_INDEX[f"eye_{e}_lower_{c}"] for e in "rl" for c in ("inner", "outer")]
    rest = np.setdiff1d(np.arange(len(raw)), lid)
    assert np.allclose(out[rest], raw[rest] + parts.POINT_OFFSETS[rest])
    assert (out[lid, 1] < raw[lid, 1]).all()                  # open eye: lower lid moves down
    closed = raw.copy()
    for e in "rl":
        for c in ("inner", "outer"):
            closed[POINT_INDEX[f"eye_{e}_lower_{c}"], 1] = closed[POINT_INDEX[f"eye_{e}_upper_{c}"], 1]
    assert np.allclose(ex._named(closed)[lid], closed[lid] + parts.POINT_OFFSETS[lid])   # stays closed
    plain = Extractor(offsets=np.zeros((26, 2)), lid_gain=0.0)
    assert np.array_equal(plain._named(raw), raw)


def test_a_fading_line_ends_where_it_is_still_dark():
    from streamface.vision import mouth
    gray = np.full((40, 120), 200, np.uint8)
    gray[20, 30:90] = 120                               # the lips' line
    gray[20, 30:36] = gray[20, 84:90] = 60              # darker at the corners
    gray[20, 10:30] = gray[20, 90:110] = 170            # faint shading running on into the cheeks
    walked = mouth.walk_dark_band(gray, 5, 115, 60, 10, 30, keep=0.1)
    ended = mouth.walk_dark_band(gray, 5, 115, 60, 10, 30, keep=0.1, end_share=0.6)
    assert walked[0][0] < 15 and walked[1][0] > 105
    assert ended[0][0] == pytest.approx(30.5, abs=1) and ended[1][0] == pytest.approx(89.5, abs=1)


def test_the_lips_line_leaves_out_shading_running_out_of_its_window():
    # a faint line between the lips (rows 12-14) and, beyond its left end, a moustache
    # darkening up to the window's top row (10): the plain walk steps onto it (a jump
    # within its step) and ends there; inside the window, the line ends where it does
    from streamface.vision import mouth
    gray = np.full((40, 120), 180, np.uint8)
    gray[12:15, 40:90] = 140                           # the line, contrast 40
    for r in range(8, 16):                             # the moustache: darker towards the top
        gray[r, 20:40] = 90 + 8 * (r - 8)
    plain = mouth.walk_dark_band(gray, 5, 115, 65, 10, 30, keep=0.3, end_share=0.6)
    inside = mouth.walk_dark_band(gray, 5, 115, 65, 10, 30, keep=0.3, end_share=0.6, inside=True)
    assert plain[0][0] < 30 and plain[0][1] == pytest.approx(10.5)     # onto the moustache, the window's top row
    assert inside[0][0] == pytest.approx(40.5, abs=1) and inside[1][0] == pytest.approx(89.5, abs=1)
    assert inside[0][1] == pytest.approx(13.5, abs=0.5)


@needs_data
def test_a_closed_mouth_photo_gives_a_closed_mouth():
    # franck's neutral photo: weakly red lips, a chin nearly as red; the torn target
    # mouth that the old finder's open "gap" gave
    from streamface.points import POINT_INDEX
    img = cv2.imread(str(D.DATA / "photos" / "franck_neutral.png"))
    ref = D.reference_points(D.reference("franck"), POINT_NAMES)[0]
    fp = Extractor(smooth=False).process(img)
    eye = np.linalg.norm(ref[POINT_INDEX["eye_r_outer"]] - ref[POINT_INDEX["eye_l_outer"]])
    gap = fp.points[POINT_INDEX["lip_lower_inner"], 1] - fp.points[POINT_INDEX["lip_upper_inner"], 1]
    assert gap < 0.05 * eye
    for name in ("mouth_r_corner", "mouth_l_corner"):
        assert np.linalg.norm(fp.points[POINT_INDEX[name]] - ref[POINT_INDEX[name]]) < 0.08 * eye


@needs_data
def test_offsets_change_the_output_not_the_tracking():
    frames = clip_frames("lbax4n", 15)
    named, plain = Extractor(smooth=False), Extractor(smooth=False, offsets=np.zeros((26, 2)), lid_gain=0.0)
    for f in frames:
        a, b = named.process(f), plain.process(f)
        assert a.found and b.found
        assert named.similarity == plain.similarity           # the same tracking state
        assert not np.allclose(a.points, b.points)


@needs_data
@pytest.mark.parametrize("degrees, scale", [(15, 1.0), (-15, 1.0), (0, 1.4), (0, 0.75), (10, 1.2)])
def test_head_roll_and_scale_are_followed(degrees, scale):
    name = "lbax4n"
    frames = clip_frames(name, 20)
    ref = D.reference_points(D.reference(name), POINT_NAMES)[:20]
    h, w = frames[0].shape[:2]
    big = (int(w * 1.5), int(h * 1.5))
    m = cv2.getRotationMatrix2D((w / 2, h / 2), degrees, scale)
    m[:, 2] += ((big[0] - w) / 2, (big[1] - h) / 2)
    ex = Extractor()
    errs = []
    for f, r in zip(frames, ref):
        fp = ex.process(cv2.warpAffine(f, m, big, borderMode=cv2.BORDER_REPLICATE))
        assert fp.found
        rr = r @ m[:, :2].T + m[:, 2]
        errs.append(D.nme(fp.points[None], rr[None], POINT_NAMES)[0][0])
    assert np.median(errs) < 0.08


@needs_data
def test_follows_one_face_when_another_appears():
    a = clip_frames("sbia1a", 30)
    b = clip_frames("lwbsza", 30)
    ex = Extractor()
    for k in range(30):
        canvas = np.full((400, 900, 3), 127, np.uint8)
        canvas[40:328, 0:360] = a[k]                                # the larger face at acquisition
        scale = 0.6 if k < 10 else 1.3                              # then the other one grows larger
        fb = cv2.resize(b[k], None, fx=scale, fy=scale)
        canvas[:min(400, fb.shape[0]), 900 - fb.shape[1]:][:fb.shape[0]] = fb[:400]
        fp = ex.process(canvas)
        assert fp.found
        assert np.nanmax(fp.points[:, 0]) < 360, f"jumped to the other face at frame {k}"




def test_extract_command_writes_csv_and_overlay(tmp_path):
    from streamface.samples import CLIP

    out, ov = tmp_path / "p.csv", tmp_path / "ov.mp4"
    res = run_cli("extract", str(CLIP), "--out", str(out), "--overlay", str(ov),
                  "--max-frames", "30")
    assert res.returncode == 0, res.stderr
    rows = list(csv.reader(out.open()))
    assert rows[0][:3] == ["frame", "time_s", "found"] and rows[0][3:5] == ["brow_r_inner_x", "brow_r_inner_y"]
    assert rows[0][-2:] == ["ear_r", "ear_l"] and len(rows[0]) == 3 + 52 + 2
    assert len(rows) == 31 and rows[1][0] == "0" and float(rows[2][1]) == pytest.approx(1 / 25, abs=1e-3)
    assert all(r[2] == "1" for r in rows[1:])
    cap = cv2.VideoCapture(str(ov))
    n = 0
    while cap.read()[0]:
        n += 1
    assert n == 30


def test_extract_from_folder_and_image_with_bad_files(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    face = np.full((120, 160, 3), 90, np.uint8)
    cv2.imwrite(str(folder / "b.png"), face)
    cv2.imwrite(str(folder / "a.jpg"), face)
    (folder / "c.png").write_bytes(b"not a png")
    (folder / "notes.txt").write_text("ignored")
    out = tmp_path / "p.csv"
    res = run_cli("extract", str(folder), "--out", str(out), "--fps", "10")
    assert res.returncode == 0, res.stderr
    rows = list(csv.reader(out.open()))
    assert [r[0] for r in rows[1:]] == ["0", "1"] and rows[2][1] == "0.1000"
    assert rows[1][2] == "0" and rows[1][3] == ""              # no face: empty cells, not zeros
    assert "skipped 1" in res.stderr
    res = run_cli("extract", str(folder / "b.png"), "--out", str(out))
    assert res.returncode == 0 and len(list(csv.reader(out.open()))) == 2


@pytest.mark.parametrize("make, message", [
    (lambda p: p, "no such file"),
    (lambda p: (p.write_bytes(b""), p)[1], "empty"),
    (lambda p: (p.write_bytes(np.random.default_rng(1).bytes(5000)), p)[1], "cannot read"),
])
def test_unreadable_sources_give_one_line_errors(tmp_path, make, message):
    src = make(tmp_path / "clip.mp4")
    res = run_cli("extract", str(src), "--out", str(tmp_path / "p.csv"))
    assert res.returncode == 2 and message in res.stderr
    assert res.stderr.strip().count("\n") == 0 and "Traceback" not in res.stderr
    empty = tmp_path / "empty_dir"
    empty.mkdir(exist_ok=True)
    res = run_cli("extract", str(empty), "--out", str(tmp_path / "p.csv"))
    assert res.returncode == 2 and "no images" in res.stderr


@needs_data
def test_smoothing_keeps_up_with_fast_motion():
    """The face slides 7 px per frame; the filtered points follow it within a frame's lag."""
    name = "sbia1a"
    frames = clip_frames(name, 40)
    ref = D.reference_points(D.reference(name), POINT_NAMES)[:40]
    h, w = frames[0].shape[:2]
    ex = Extractor()
    errs = []
    for k, (f, r) in enumerate(zip(frames, ref)):
        dx = 7.0 * (k - 10) if k >= 10 else 0.0
        canvas = np.full((h, w + 300, 3), 127, np.uint8)
        canvas[:, int(dx):int(dx) + w] = f
        fp = ex.process(canvas, k / 25.0)
        assert fp.found
        if k >= 12:
            errs.append(D.nme(fp.points[None], (r + [int(dx), 0])[None], POINT_NAMES)[0][0])
    assert np.median(errs) < 0.08


@needs_data
def test_still_face_points_do_not_jitter():
    name = "sbia1a"
    frames = clip_frames(name, 60)
    ref = D.reference_points(D.reference(name), POINT_NAMES)[:60]
    ex = Extractor()
    pts = np.array([ex.process(f, k / 25.0).points for k, f in enumerate(frames)])
    still = np.linalg.norm(np.diff(ref, axis=0), axis=2) < 0.3
    ours = np.linalg.norm(np.diff(pts, axis=0), axis=2)
    assert still[10:].sum() > 100
    assert np.median(ours[10:][still[10:]]) < 1.0
