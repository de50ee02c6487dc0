"""A photo target's eye corners where its lids meet (`vision.photo_eyes`, `target.EYE_CORNERS`)."""
import cv2
import numpy as np
import pytest

from streamface.points import POINT_INDEX
from streamface.target import EYE_CORNERS, load_target, photo_points
from streamface.vision.photo_eyes import photo_eye_corners, valleys

import shared_data as D

needs_data = pytest.mark.skipif(not D.available(), reason="needs ../shared/data")
CORNER_NAMES = ("eye_r_outer", "eye_r_inner", "eye_l_inner", "eye_l_outer")
CORNERS = [POINT_INDEX[n] for n in CORNER_NAMES]
#: MediaPipe's eye corners on obama.jpg (static mode, refined landmarks; 33, 133, 362, 263),
#: pixels, from `benchmarks/photo_points.py observe`.
OBAMA_MEDIAPIPE = np.array([[421.5, 216.5], [467.6, 217.6], [525.7, 215.8], [571.7, 214.7]])


def test_valleys_finds_each_dip_with_its_half_depth_middle():
    col = np.array([100, 100, 60, 60, 100, 100, 97, 100, 120, 80, 120], float)
    found = valleys(col)
    # the first dip: 40 deep, half depth (80) crossed at 1.5 and 3.5; the 3-deep one is noise;
    # the last: bounded by 120 on both sides, 40 deep, half depth (100) crossed at 8.5 and 9.5
    assert [(round(float(m), 6), float(d)) for m, d in found] == [(2.5, 40.0), (9.0, 40.0)]
    assert [float(m) for m, _ in valleys(col[:8], min_depth=2.0)] == [2.5, 6.0]   # the 3-deep one counts
    assert valleys(np.linspace(0, 100, 12)) == []          # no dip: nothing


def _eye_photo(eye_y=150.0, crease_drop=6.0):
    """A synthetic pair of eyes (gray skin, each fissure between two dark lid margins that
    meet at the canthi, at height eye_y, its sclera shadowed where the fissure is narrow, as
    toward a real eye's corners), a darker crease `crease_drop` px below each eye's
    lower lid running past its corners, and the 26 points with the lids in place and the
    corners on the crease, below the canthi. Returns (bgr (300, 400, 3), points (26, 2))."""
    img = np.full((300, 400), 170, np.uint8)
    pts = np.full((26, 2), np.nan)
    for side, (outer, inner) in (("r", (90.0, 160.0)), ("l", (310.0, 240.0))):
        a, b = min(outer, inner), max(outer, inner)
        xs = np.arange(a - 12, b + 13)
        t = np.clip((xs - a) / (b - a), 0.0, 1.0)
        upper, lower = eye_y - 14 * np.sin(np.pi * t), eye_y + 8 * np.sin(np.pi * t)
        for x, u, lo, crease in zip(xs.astype(int), upper, lower, lower + crease_drop):
            img[int(round(u)) + 1:int(round(lo)), x] = 80 + 135 * min(1.0, (lo - u) / 8.0)   # the sclera
            for y in (u, lo):                                                  # the lids' margins
                img[int(round(y)) - 1:int(round(y)) + 1, x] = 50
            img[int(round(crease)), x] = 110                                   # the crease below
        for name, x in (("outer", outer), ("inner", inner)):
            pts[POINT_INDEX[f"eye_{side}_{name}"]] = (x, eye_y + crease_drop)     # on the crease
            f = (x - a) / (b - a) * 0.6 + 0.2                                   # the lids' columns
            s = np.sin(np.pi * f)
            pts[POINT_INDEX[f"eye_{side}_upper_{name}"]] = (a + f * (b - a), eye_y - 14 * s)
            pts[POINT_INDEX[f"eye_{side}_lower_{name}"]] = (a + f * (b - a), eye_y + 8 * s)
    return cv2.cvtColor(img, cv2.COLOR_GRAY2BGR), pts


def test_a_corner_on_the_crease_below_goes_up_to_where_the_lids_meet():
    bgr, pts = _eye_photo()
    out = photo_eye_corners(bgr, pts)
    # the lids' margins meet about the canthus's row (150, their pixel centres at 150.5 in
    # MediaPipe's convention): each corner within a pixel of it; before, 6 px below
    assert np.all(np.abs(out[CORNERS, 1] - 150.0) < 1.0), out[CORNERS]
    assert np.all(np.abs(pts[CORNERS, 1] - 150.0) >= 6.0)
    assert np.array_equal(out[CORNERS, 0], pts[CORNERS, 0])                 # x stays
    rest = np.setdiff1d(np.arange(26), CORNERS)
    assert np.array_equal(out[rest], pts[rest], equal_nan=True)             # nothing else moves


def test_a_corner_above_its_lower_lid_keeps_its_place():
    bgr, pts = _eye_photo()
    high = pts.copy()
    high[CORNERS, 1] = 150.0 - 3.0          # above the canthus, far above the lower lid points (154.7)
    assert np.array_equal(photo_eye_corners(bgr, high), high, equal_nan=True)
    low = pts.copy()
    low[CORNERS, 1] = 154.0                 # within LOW_CORNER (2.2 px) above them: looked for again
    assert np.all(np.abs(photo_eye_corners(bgr, low)[CORNERS, 1] - 150.0) < 1.0)


def test_a_featureless_photo_keeps_its_corners():
    _, pts = _eye_photo()
    flat = np.full((300, 400, 3), 170, np.uint8)
    assert np.array_equal(photo_eye_corners(flat, pts), pts, equal_nan=True)


@needs_data
def test_obamas_corners_sit_where_mediapipe_finds_his_canthi():
    img = cv2.imread(str(D.DATA / "photos" / "obama.jpg"))
    blob, valley = (photo_points(img, "obama", eye_corners=w)[CORNERS] for w in ("blob", "valley"))
    # the extractor's corners lie 2.5-5.0 px below MediaPipe's; these within 1 px (150 px between the eyes)
    assert np.all(blob[:, 1] - OBAMA_MEDIAPIPE[:, 1] > 2.0)
    assert np.all(np.abs(valley[:, 1] - OBAMA_MEDIAPIPE[:, 1]) < 1.0), valley - OBAMA_MEDIAPIPE
    assert np.array_equal(valley[:, 0], blob[:, 0])


@needs_data
def test_load_target_takes_either_way():
    assert EYE_CORNERS == "blob"              # off by default (docs/extraction.md, session 16)
    photo = D.DATA / "photos" / "obama.jpg"
    a, b = load_target(photo), load_target(photo, eye_corners="valley")
    lid = a.model.rows["lid_upper_r"]
    # the fitted right inner corner (the upper lid row's end nearer the nose, larger image x)
    # higher in the photo by the valley
    ends = [t.to_image.to_image(t.model.vertices[lid][[0, -1], :2]) for t in (a, b)]
    ya, yb = (e[np.argmax(e[:, 0]), 1] for e in ends)
    assert yb < ya - 2.0
    with pytest.raises(ValueError, match="eye_corners"):
        load_target(photo, eye_corners="canthus")
