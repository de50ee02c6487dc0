"""The registered lid reader: kernel against its oracle, and on a synthetic eye a
sub-pixel opening read through a jittering window."""
import math

import numpy as np
import pytest

from streamface.vision import _lid_register_reference as R
from streamface.vision._lid_register_kernels import learn_template, normal_matrix, register_step
from streamface.vision.lid_register import LidRegister, gray_window, moved


def frame(lower_shift: float = 0.0, size: int = 200) -> np.ndarray:
    """A BGR frame with one eye at (100, 100): skin, an almond opening 12 px tall
    (sclera, a dark iris), edges anti-aliased so a lid's sub-pixel move shows; the
    lower lid moved down by `lower_shift` px."""
    yy, xx = np.mgrid[0:size, 0:size].astype(float)
    t = np.clip(1 - ((xx - 100) / 22.0) ** 2, 0, None)
    upper, lower = 100 - 6 * t, 100 + 6 * t + lower_shift * (t > 0)
    inside = np.clip(yy - upper + 0.5, 0, 1) * np.clip(lower - yy + 0.5, 0, 1)
    iris = np.clip(9.0 - np.hypot(xx - 100, yy - 100) + 0.5, 0, 1)
    img = 150 + inside * (70 - iris * 170)
    img = img + 20 * np.sin(xx / 7.0) * np.cos(yy / 9.0)        # the skin's texture, to register on
    return np.repeat(np.clip(img, 0, 255).astype(np.uint8)[:, :, None], 3, axis=2)


def window_map(dx: float = 0.0, dy: float = 0.0, turn_deg: float = 0.0) -> np.ndarray:
    """(2, 3) window (44 x 40 px, 0.8 image px each) -> image map about the eye, jittered."""
    a = math.radians(turn_deg)
    c, s = 0.8 * math.cos(a), 0.8 * math.sin(a)
    x0, y0 = 100 + dx - (c * 21.5 - s * 19.5), 100 + dy - (s * 21.5 + c * 19.5)
    return np.array([[c, -s, x0], [s, c, y0]])


def test_moved_is_the_window_turned_and_shifted():
    m = window_map(0.7, -0.4, 3.0)
    turned = moved(m, np.array([1.0, -2.0, math.radians(10.0), 0.0, 0.0]), 40, 44)
    direct = window_map(0.7 + 0.8 * 1.0 * math.cos(math.radians(3)) + 0.8 * 2.0 * math.sin(math.radians(3)),
                        -0.4 + 0.8 * 1.0 * math.sin(math.radians(3)) - 0.8 * 2.0 * math.cos(math.radians(3)), 13.0)
    np.testing.assert_allclose(turned, direct, atol=1e-9)


def test_kernel_matches_its_oracle():
    rng = np.random.default_rng(3)
    for _ in range(3):
        tpl = np.cumsum(rng.normal(size=(40, 44)), axis=0) * 5 + 100
        cur = (np.roll(tpl, 1, axis=0) + rng.normal(0, 1, tpl.shape)).astype(np.float32)
        p0 = rng.normal(0, 0.5, 5)
        p1, p2 = p0.copy(), p0.copy()
        chol = np.zeros((5, 5))
        normal_matrix(tpl, 13, 25, 3, 12, 33, chol)
        register_step(cur, tpl, 13, 25, 3, 12, 33, chol, p1)
        R.register_step(cur, tpl, 13, 25, 3, 12, 33, p2)
        np.testing.assert_allclose(p1, p2, rtol=1e-7, atol=1e-9)


def test_a_subpixel_opening_is_read_through_a_jittering_window():
    reg = LidRegister(np.asarray, rate=0.0)
    still = frame()
    m0 = window_map()
    assert math.isnan(reg.edges(still, m0, "r", gray_window(still, m0, (44, 40)), True))    # the template
    readings = {}
    for shift in (0.0, 0.4):
        bgr = frame(shift)
        got = []
        for dx, dy, turn in ((1.2, -0.8, 1.5), (-1.0, 1.3, -2.0), (0.4, 0.9, 0.5)):
            m = window_map(dx, dy, turn)
            got.append(reg.edges(bgr, m, "r", gray_window(bgr, m, (44, 40)), False))
        readings[shift] = np.array(got)
    base = readings[0.0]
    assert np.all(np.isfinite(base))
    assert np.ptp(base) < 0.15                           # the window's jitter stays out
    # the lower lid's 0.4 image px is 0.5 window px
    assert np.median(readings[0.4] - base) == pytest.approx(0.5, abs=0.15)


def test_a_large_shift_is_left_to_the_window_kernel():
    reg = LidRegister(np.asarray, rate=0.0)
    m = window_map()
    still = frame()
    reg.edges(still, m, "r", gray_window(still, m, (44, 40)), True)
    far = window_map(0.0, 0.0, 12.0)       # a turn past MAX_TURN: not the same eye's window
    assert math.isnan(reg.edges(still, far, "r", gray_window(still, far, (44, 40)), False))


def test_unshifted_moves_a_band_back():
    win = np.tile(np.arange(40.0)[:, None], (1, 44))
    out = R.unshifted(win, 13, 25, 3, 12, 33, 0.5, -0.25)
    assert out[13, 20] == pytest.approx(13.5) and out[25, 20] == pytest.approx(24.75)
    assert out[13, 5] == 13.0 and out[19, 20] == 19.0


def test_learn_template_matches_its_oracle():
    rng = np.random.default_rng(5)
    tpl = rng.normal(100, 20, (40, 44))
    cur = rng.normal(100, 20, (40, 44)).astype(np.float32)
    a, b = tpl.copy(), tpl.copy()
    learn_template(a, cur, 13, 18, 3, 12, 33, 0.4, -0.7, 0.05)         # the bands overlap: the upper's rows win
    R.learn_template(b, cur, 13, 18, 3, 12, 33, 0.4, -0.7, 0.05)
    np.testing.assert_allclose(a, b, rtol=1e-6)


def test_a_still_eye_in_a_jittering_window_reads_steadier_registered():
    """The tracked face's similarity jitters by a pixel or two and a degree or two (as
    on GRID's clips) over a still eye: the registered edges keep its openness steadier
    than the window kernel's alone; a half-closed eye still reads half closed."""
    from test_eyes import _face_with_eye
    from streamface.vision import eyes
    from streamface.vision.shape import Similarity
    rng = np.random.default_rng(1)
    reads = {True: [], False: []}
    readers = {on: eyes.EyeOpenness(register=on) for on in (True, False)}
    for k in range(60):
        bgr, sim = _face_with_eye(11.0, 0.0, seed=k)
        dx, dy, turn = rng.normal(0, 1.0), rng.normal(0, 1.0), rng.normal(0, math.radians(1.5))
        jittered = Similarity(sim.scale, turn, sim.tx + dx, sim.ty + dy)
        for on, eo in readers.items():
            reads[on].append(eo.measure_eye(bgr, jittered, "r")[0])
    spread = {on: np.std(reads[on][30:]) for on in reads}
    assert spread[True] < 0.7 * spread[False], spread
    half = {on: eo.measure_eye(*_face_with_eye(5.0, 0.0, seed=99), "r")[0] for on, eo in readers.items()}
    assert half[True] < 0.75 and abs(half[True] - half[False]) < 0.1, half
