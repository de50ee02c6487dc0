"""The outer eye corners held through a closure (`vision.corner_hold`), on synthetic points and
on the shipped sample, whose blinks raised the brows 0.08-0.09 eye distances (frontalis 0.1 -> 1.0)."""
from pathlib import Path

import cv2
import numpy as np

from streamface.points import POINT_INDEX, POINT_NAMES
from streamface.solve.normalize import normalize_points
import streamface.vision.corner_hold as ch
from streamface.points import eye_aspect_ratio as aspect_ratios
from streamface.vision.corner_hold import HOLD_FRAMES, CornerHold
from streamface.vision.extract import Extractor

SAMPLE = Path(__file__).resolve().parents[1] / "streamface" / "samples" / "grid_bbaf2n.mp4"
_OUT = [POINT_INDEX["eye_r_outer"], POINT_INDEX["eye_l_outer"]]


def _face(opening: float, corner_drop: float = 0.0) -> np.ndarray:
    """26 points (model units): two eyes of width 0.3 whose lids are `opening` apart, the outer
    corners `corner_drop` lower."""
    q = np.zeros((len(POINT_NAMES), 2))
    for side, cx in (("r", -0.35), ("l", 0.35)):
        out = -1 if side == "r" else 1
        p = {"outer": (cx + out * 0.15, -corner_drop), "inner": (cx - out * 0.15, 0.0),
             "upper_outer": (cx + out * 0.05, opening / 2), "upper_inner": (cx - out * 0.05, opening / 2),
             "lower_outer": (cx + out * 0.05, -opening / 2), "lower_inner": (cx - out * 0.05, -opening / 2)}
        for k, v in p.items():
            q[POINT_INDEX[f"eye_{side}_{k}"]] = v
    return q


def test_aspect_ratio_of_the_synthetic_eye():
    assert np.allclose(aspect_ratios(_face(0.09)), 0.3)


def test_closed_frames_keep_the_last_open_corners_and_open_ones_pass():
    hold = CornerHold()
    for _ in range(5):
        hold(_face(0.09))
    shut = hold(_face(0.01, corner_drop=0.04))
    assert hold.closed and np.allclose(shut[_OUT, 1], 0.0)
    opened = hold(_face(0.09, corner_drop=0.01))
    assert not hold.closed and np.allclose(opened[_OUT, 1], -0.01)
    off = CornerHold(enabled=False)
    off(_face(0.09))
    assert np.allclose(off(_face(0.01, corner_drop=0.04))[_OUT, 1], -0.04)


def test_one_eye_closing_holds_nothing_and_the_hold_ends():
    hold = CornerHold()
    hold(_face(0.09))
    wink = _face(0.09, corner_drop=0.03)
    wink[POINT_INDEX["eye_r_upper_outer"], 1] = wink[POINT_INDEX["eye_r_upper_inner"], 1] = -0.04
    assert np.allclose(hold(wink)[_OUT, 1], -0.03) and not hold.closed
    hold(_face(0.09))
    for _ in range(HOLD_FRAMES):
        hold(_face(0.01, corner_drop=0.04))
    assert hold.closed
    assert np.allclose(hold(_face(0.01, corner_drop=0.04))[_OUT, 1], -0.04) and not hold.closed


def test_the_fit_after_a_held_frame_takes_the_held_corners():
    class Shift:                       # a similarity that maps model units to pixels by adding 10
        def to_image(self, q):
            return np.asarray(q) + 10.0
    hold, pts, conf = CornerHold(), np.zeros((len(POINT_NAMES), 2)), np.ones(len(POINT_NAMES))
    hold(_face(0.09))
    offsets = np.zeros((len(POINT_NAMES), 2))
    assert hold.refit_points(pts, conf, Shift(), offsets)[0] is pts          # nothing held
    hold(_face(0.01, corner_drop=0.04))
    p, c = hold.refit_points(pts, conf, Shift(), offsets)
    assert np.allclose(p[_OUT], _face(0.09)[_OUT] + 10.0) and np.allclose(p[:6], 0.0) and c is conf
    assert np.allclose(pts, 0.0)                                             # the input untouched
    for mode, dropped in (("without", True), ("found", False)):
        ch.REFIT = mode
        try:
            p, c = hold.refit_points(pts, conf, Shift(), offsets)
        finally:
            ch.REFIT = "held"
        assert p is pts and (c[_OUT] == 0).all() == dropped


def _brow_heights(closure_corners: bool) -> np.ndarray:
    ex, cap, out = Extractor(closure_corners=closure_corners), cv2.VideoCapture(str(SAMPLE)), []
    while len(out) < 60:
        ok, frame = cap.read()
        if not ok:
            break
        q = normalize_points(ex.process(frame).points)
        out.append([q[0:3, 1].mean(), q[3:6, 1].mean()])
    return np.array(out)


def test_the_samples_blink_does_not_raise_its_brows():
    """Frames 51-57 (the eyes shut) against 35-41 (open): MediaPipe's brow heights (the reference)
    0.025 / 0.026 higher; ours with the corners held 0.017 / 0.016, as found 0.093 / 0.101."""
    for held, low, high in ((True, -0.01, 0.05), (False, 0.06, 0.2)):
        b = _brow_heights(held)
        rise = b[51:58].mean(axis=0) - b[35:42].mean(axis=0)
        assert ((rise > low) & (rise < high)).all(), (held, rise)
