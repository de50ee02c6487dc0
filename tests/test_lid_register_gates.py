"""When the registered lid reader runs (`lid_gate`: `eyes.EyeOpenness`'s register_below
and register_every) and what an unsettled frame reads (its held offset, `OFFSET_HOLD`)."""
import math

import numpy as np

from streamface.vision import eyes
from streamface.vision.lid_gate import OFFSET_DECAY
from test_eyes import _face_with_eye


def _counting(eo: eyes.EyeOpenness) -> list:
    """Wrap eo's registration so each call is counted in the returned list."""
    calls, edges = [], eo.register.edges
    eo.register.edges = lambda *a, **k: calls.append(1) or edges(*a, **k)
    return calls


def test_a_large_face_is_read_by_the_window_kernel_alone():
    """At or above register_below (image px per outer-corner distance) the registration
    does not run, and the readings are the kernel's, as with the reader off."""
    on, off = eyes.EyeOpenness(register=True), eyes.EyeOpenness(register=False)
    calls = _counting(on)
    for k in range(12):
        bgr, sim = _face_with_eye(11.0 - 0.3 * k, 0.0, seed=k)
        on.gate.below = sim.scale
        assert on.measure_eye(bgr, sim, "r") == off.measure_eye(bgr, sim, "r")
    assert not calls
    on.gate.below = math.inf
    on.measure_eye(*_face_with_eye(11.0, 0.0, seed=50), "r")
    assert len(calls) == 1


def test_register_every_skips_frames():
    eo = eyes.EyeOpenness(register=True, register_every=3)
    calls = _counting(eo)
    for k in range(9):
        eo.measure_eye(*_face_with_eye(11.0, 0.0, seed=k), "r")
    assert len(calls) == 3


def test_an_unsettled_frame_keeps_the_last_offset_for_a_while():
    """Where the registration stood, its distance; on an unsettled frame after it, the
    kernel's distance plus the last offset (shrinking by OFFSET_DECAY), for OFFSET_HOLD
    frames; a reading out of agreement or past the hold is NaN (the kernel's stands)."""
    eo = eyes.EyeOpenness(register=True, offset_hold=2)
    assert eo.gate.held("r", 9.0, 8.4, 2.0) == 9.0
    assert np.isclose(eo.gate.held("r", np.nan, 7.0, 2.0), 7.0 + 0.6 * OFFSET_DECAY)
    assert np.isclose(eo.gate.held("r", np.nan, 7.0, 2.0), 7.0 + 0.6 * OFFSET_DECAY ** 2)
    assert math.isnan(eo.gate.held("r", np.nan, 7.0, 2.0))
    assert math.isnan(eo.gate.held("r", 12.0, 8.0, 2.0))
    eo.gate.hold = 0
    assert eo.gate.held("l", 9.0, 8.4, 2.0) == 9.0 and math.isnan(eo.gate.held("l", np.nan, 7.0, 2.0))
