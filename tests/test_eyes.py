"""The eye-openness measure: kernel against its oracle, synthetic eyes of known
opening, and the drift case on franck.mp4."""
import cv2
import numpy as np
import pytest

import shared_data as D
from streamface.vision import _eye_reference as R
from streamface.vision import eye_levels, eyes
from streamface.vision.eye_levels import LEVEL_FRAMES
from streamface.vision._eye_kernels import eye_opening
from streamface.vision.shape import Similarity

H, W = int(2 * eyes.WINDOW_HALF[1] * eyes.WINDOW_SCALE), int(2 * eyes.WINDOW_HALF[0] * eyes.WINDOW_SCALE)


def synthetic_eye(opening_px: float, iris_dx: float = 0.0, corner_shadow: float = 0.0, seed: int = 0):
    """An eye window: skin, an almond opening `opening_px` tall (white sclera, dark
    iris, a lash line on the upper margin), blurred and noisy; uint8 levels as float32."""
    img = np.full((H, W), 170.0)
    yy, xx = np.mgrid[0:H, 0:W].astype(float)
    cx, cy, half_w = W / 2, H / 2, 15.5
    t = np.clip(1 - ((xx - cx) / half_w) ** 2, 0, None)
    upper, lower = cy - 0.5 * opening_px * t, cy + 0.5 * opening_px * t
    inside = (yy > upper) & (yy < lower)
    img[inside] = 215.0
    iris = (xx - cx - iris_dx) ** 2 + (yy - cy) ** 2 < 7.0 ** 2
    img[inside & iris] = 55.0
    lash = (np.abs(yy - upper) < 2.5) & (np.abs(xx - cx) < half_w)
    img[lash] = 45.0
    if corner_shadow:      # the corners darken (the socket's shadow), the opening does not change
        shade = corner_shadow * np.exp(-((np.abs(xx - cx) - 12) / 4.0) ** 2) * (np.abs(yy - cy) < 8)
        img = np.where(img > 100, np.maximum(img - shade, 100.0), img)      # sclera and skin only
    img = cv2.GaussianBlur(img, (0, 0), 1.0) + np.random.default_rng(seed).normal(0, 2.0, img.shape)
    return np.clip(np.round(img), 0, 255).astype(np.float32)


def measure(win):
    out = np.zeros(5)
    eye_opening(np.ascontiguousarray(win, np.float32), out)
    return out


def real_windows(n=60):
    """Eye windows of franck.mp4 and cap12 at the reference's eye positions."""
    wins = []
    for name in ("franck", "cap12_edit"):
        ref = D.reference(name)
        cap = cv2.VideoCapture(str(D.clip_path(name)))
        pts = D.reference_points(ref, ["eye_r_outer", "eye_l_outer"])
        for i in range(n):
            ok, frame = cap.read()
            if not ok:
                break
            a, b = pts[i]
            d = b - a
            sim = Similarity(float(np.hypot(*d)), float(np.arctan2(d[1], d[0])), *(0.5 * (a + b)))
            wins += [eyes.eye_window(frame, sim, side) for side in "rl"]
    return wins


def test_kernel_matches_its_numpy_oracle_on_synthetic_eyes():
    for k, h in enumerate((0.0, 2.0, 5.0, 8.5, 11.0, 14.0)):
        for dx in (-5.0, 0.0, 4.0):
            win = synthetic_eye(h, dx, seed=k)
            np.testing.assert_allclose(measure(win), R.eye_opening(win), atol=1e-9)


@pytest.mark.skipif(not D.available(), reason="shared data absent")
def test_kernel_matches_its_numpy_oracle_on_real_eyes():
    for win in real_windows():
        np.testing.assert_allclose(measure(win), R.eye_opening(win), atol=1e-9)


def test_edges_follow_a_known_opening():
    """The lid edges lie about the opening apart, and grow with it."""
    heights = [5.0, 7.0, 9.0, 11.0, 13.0]
    edges = [np.subtract(*measure(synthetic_eye(h))[[3, 2]]) for h in heights]
    assert np.all(np.diff(edges) > 0.8)
    assert np.allclose(edges, heights, atol=2.5)


def test_openness_of_synthetic_eyes_from_open_to_closed():
    """Against the open eye's levels, a closed eye scores near 0 and a partly open one in between."""
    levels = np.array(eyes.measures(measure(synthetic_eye(12.0))))
    score = [eyes.openness(measure(synthetic_eye(h, seed=3)), levels) for h in (12.0, 9.0, 0.0)]
    assert abs(score[0] - 1) < 0.1 and score[2] < 0.25 and score[2] + 0.2 < score[1] < score[0] - 0.2


def test_shadowed_corners_do_not_close_the_eye():
    """The drift of the blob finder: corners falling into shadow. The window measure holds."""
    levels = np.array(eyes.measures(measure(synthetic_eye(11.0))))
    for shadow in (20.0, 40.0, 60.0):
        v = eyes.openness(measure(synthetic_eye(11.0, corner_shadow=shadow)), levels)
        assert abs(v - 1) < 0.15, (shadow, v)


def test_lids_are_placed_between_the_corners():
    """Shut: both lids on the midline (the band's middle less the lashes' drop); open:
    `gap` apart, their columns between the corners."""
    model = eyes.MEAN_SHAPE.copy()
    idx = np.array(eyes._idx(*eyes.eye_names("r")))
    eyes.place_lids(model, "r", 0.0, 0.01)
    drop = np.array([eyes.LID_MIDLINE_DROP[1], eyes.LID_MIDLINE_DROP[0]])
    assert np.allclose(model[idx[[1, 2]], 1], 0.01 - drop) and np.allclose(model[idx[[5, 4]], 1], 0.01 - drop)
    eyes.place_lids(model, "r", 0.08, 0.0)
    gap = model[idx[[1, 2]], 1] - model[idx[[5, 4]], 1]
    assert np.allclose(gap.mean(), 0.08) and (model[idx[1:3], 0] > -0.5).all() and (model[idx[1:3], 0] < -0.19).all()


@pytest.mark.skipif(not D.available(), reason="shared data absent")
def test_no_drift_over_franck():
    """From frame 400 on the blob finder's lids collapsed onto the iris while the eyes
    were open (median EAR 0.32 at the start, 0.12 at the end). The window lids hold:
    per 800-frame block our median EAR stays within 15% of the first block's, as the
    reference's does, and follows the reference over the whole clip."""
    from streamface.vision.extract import Extractor
    ref = D.reference("franck")
    cap = cv2.VideoCapture(str(D.clip_path("franck")))
    ex, ear = Extractor(), []
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        ear.append(ex.process(frame, len(ear) / 24.0).ear)
    ear = np.array(ear)
    blocks = np.array([np.nanmedian(ear[k:k + 800], axis=0) for k in range(0, len(ear), 800)])
    assert (np.abs(blocks / blocks[0] - 1) < 0.15).all(), blocks
    for e in range(2):
        ok = np.isfinite(ear[:, e])
        assert np.corrcoef(ear[ok, e], ref["ear"][: len(ear)][ok, e])[0, 1] > 0.55


def _face_with_eye(opening_px: float, drop: float, seed: int = 0):
    """A 3-channel frame holding a synthetic right eye `drop` model units below the
    eye line of the similarity returned with it (100 px per eye distance, upright)."""
    sim = Similarity(eyes.WINDOW_SCALE, 0.0, 160.0, 100.0)
    frame = np.full((200, 320), 170.0, np.float32)
    x0 = int(round(sim.tx + (eyes.EYE_CENTRES["r"] - eyes.WINDOW_HALF[0]) * eyes.WINDOW_SCALE))
    y0 = int(round(sim.ty - (eyes.WINDOW_HALF[1] - drop) * eyes.WINDOW_SCALE))
    frame[y0:y0 + H, x0:x0 + W] = synthetic_eye(opening_px, seed=seed)
    return cv2.cvtColor(np.clip(frame, 0, 255).astype(np.uint8), cv2.COLOR_GRAY2BGR), sim


def test_the_window_follows_an_eye_below_the_eye_line():
    """An eye 0.09 below the tracked eye line (as on the webcam clips) sits near the
    fixed window's lower edge; the window follows it until the band's middle is at
    BAND_ROW, and the eye then reads as open as the same eye on the line."""
    on_line, below = eyes.EyeOpenness(), eyes.EyeOpenness()
    for k in range(60):
        v0, c0, _ = on_line.measure_eye(*_face_with_eye(11.0, 0.0, seed=k), "r")
        v1, c1, _ = below.measure_eye(*_face_with_eye(11.0, 0.09, seed=k), "r")
    assert abs(below.centre["r"] - on_line.centre["r"] + 0.09) < 0.01
    assert abs((c1 - c0) + 0.09) < 0.01            # the measured eye height moved with the eye
    win = eyes.eye_window(*_face_with_eye(11.0, 0.09), "r", below.centre["r"])
    rows = measure(win)
    assert abs(0.5 * (rows[0] + rows[1]) - eyes.BAND_ROW * H) < 1.0
    # then a half-closed eye below the line reads as the same half-closed eye on it
    a = on_line.measure_eye(*_face_with_eye(5.0, 0.0, seed=99), "r")[0]
    b = below.measure_eye(*_face_with_eye(5.0, 0.09, seed=99), "r")[0]
    assert abs(a - b) < 0.1, (a, b)


def test_the_ear_reads_the_lids_over_the_steady_eye_width():
    """A corner found 10% too far out no longer reads as a narrower eye: the lid gaps
    are scaled with the found width, so the EAR is the gap over the steady width."""
    from streamface.points import eye_aspect_ratio
    scale = 80.0
    pts = eyes.MEAN_SHAPE * [scale, -scale] + [320.0, 200.0]
    steady = np.array([np.hypot(*(eyes.MEAN_SHAPE[i] - eyes.MEAN_SHAPE[j]))
                       for i, j in (eyes._idx("eye_r_outer", "eye_r_inner"), eyes._idx("eye_l_outer", "eye_l_inner"))])
    ear0 = eye_aspect_ratio(eyes.lids_over_steady_width(pts, steady, scale))
    np.testing.assert_allclose(ear0, eye_aspect_ratio(pts))          # at the steady width: unchanged
    wide = pts.copy()
    o, i = eyes._idx("eye_r_outer", "eye_r_inner")
    wide[o] += 0.1 * (wide[o] - wide[i])                                 # the outer corner found too far out
    assert eye_aspect_ratio(wide)[0] < 0.93 * ear0[0]                      # plain EAR: narrower
    ear = eye_aspect_ratio(eyes.lids_over_steady_width(wide, steady, scale))
    np.testing.assert_allclose(ear, ear0, rtol=1e-9)


def test_a_catchlight_in_the_iris_does_not_split_the_dark_band():
    """A bright speck in the iris (a catchlight) cut the band at its row; cleared
    first, the band of the lit eye is the unlit eye's."""
    plain = synthetic_eye(11.0, seed=5)
    lit = plain.copy()
    cy, cx = H // 2 + 2, W // 2
    lit[cy - 1:cy + 2, cx - 1:cx + 2] = 230.0
    band = lambda rows: rows[1] - rows[0]  # noqa: E731
    assert band(measure(lit)) < 0.8 * band(measure(plain))                 # the speck splits it
    assert abs(band(measure(eyes.without_specks(lit))) - band(measure(plain))) < 1.0
    assert abs(band(measure(eyes.without_specks(plain))) - band(measure(plain))) < 1.0


def test_the_shape_caps_the_openness_only_below_its_margin():
    """The dark width flips between the iris alone and the whole eye while the eye stays
    open: a shape reading a little under its level does not close the eye, a crescent does."""
    levels = np.array(eyes.measures(measure(synthetic_eye(12.0))))
    rows = measure(synthetic_eye(12.0))
    wider = rows.copy()
    wider[4] = rows[4] / 0.92                                 # the shape at 0.92 of its level
    assert eyes.openness(wider, levels) > 0.97
    crescent = rows.copy()
    crescent[4] = rows[4] / 0.5                               # twice as wide: a long, low crescent
    assert eyes.openness(crescent, levels) < 0.5 / eyes.SHAPE_MARGIN + 1e-9


def test_a_spread_reading_teaches_no_level_while_the_other_eye_is_closed():
    """Lid edges far outside the band (a closed eye's crease taken for its lower lid)
    do not move the eye's open levels while the other eye reads closed; with the other
    eye open, or edges where an open eye's lie, or `both_open=False`, they do."""
    def levels_after(m, other_open, both_open=True):
        eo = eyes.EyeOpenness(both_open=both_open)
        for x, mi in zip(eo.levels["r"], (10.0, 10.0, 0.8)):
            x.level = mi                                  # an eye whose open levels are known
        for _ in range(20):
            eo.pending["r"] = (m, 0.9)                    # read open (v 0.9)
            eo.learn_levels("r", other_open)
        return np.array([x.level for x in eo.levels["r"]])

    spread = (9.5, 9.5 * eye_levels.EDGE_SPREAD + 2.0, 0.5)     # band, edges, shape
    usual = (9.5, 9.5, 0.5)
    assert np.allclose(levels_after(spread, other_open=False), [10.0, 10.0, 0.8])
    for moved in (levels_after(spread, other_open=True), levels_after(usual, other_open=False),
                  levels_after(spread, other_open=False, both_open=False)):
        assert (np.abs(moved - [10.0, 10.0, 0.8]) > 0.05 * np.array([10.0, 10.0, 0.8])).any(), moved


def test_place_lids_learns_each_eye_once_a_frame():
    """Through `place_lids` each eye's open levels take one step a frame, as they did
    when `measure_eye` learned at once."""
    eo = eyes.EyeOpenness()
    frame, sim = _face_with_eye(11.0, 0.0)
    for _ in range(LEVEL_FRAMES + 3):
        eo.place_lids(frame, sim, eyes.MEAN_SHAPE.copy())
    assert len(eo.levels["r"][0].first) == LEVEL_FRAMES
    assert eo.levels["r"][0].level is not None

