"""The edge hold: a frame whose lid edges lie inside the band cannot say the eye closes."""
import numpy as np

from streamface.vision import eye_hold
from streamface.vision.eye_hold import EdgeHold, edges_inside_band


def test_edges_inside_the_band_are_told_from_an_eyes():
    assert not edges_inside_band(np.array([12.0, 24.0, 11.0, 25.0, 14.0]))     # edges outside
    assert not edges_inside_band(np.array([12.0, 24.0, 12.8, 23.5, 14.0]))     # within the tolerance
    assert edges_inside_band(np.array([14.3, 23.6, 16.4, 24.3, 9.0]))          # cap12 left, frame 103
    assert edges_inside_band(np.array([12.0, 24.0, 11.0, 22.0, 14.0]))         # the lower edge inside
    assert not edges_inside_band(np.full(5, np.nan))


def test_a_lone_inconsistent_eye_reads_no_less_open_for_a_while():
    hold = EdgeHold()
    assert hold.reading("l", (1.0, 0.1, 0.2), False, 1.0, False) == (1.0, 0.1, 0.2)
    for _ in range(eye_hold.HOLD_FRAMES):       # the other eye open and consistent: held
        assert hold.reading("l", (0.5, 0.0, 0.2), True, 1.0, False) == (1.0, 0.1, 0.2)
    # then no longer
    assert hold.reading("l", (0.5, 0.0, 0.2), True, 1.0, False) == (0.5, 0.0, 0.2)


def test_a_rise_passes_and_so_do_blinks_and_the_switched_off_hold():
    hold = EdgeHold()
    hold.reading("r", (0.8, 0.0, 0.2), False, 1.0, False)
    assert hold.reading("r", (1.1, 0.0, 0.2), True, 1.0, False)[0] == 1.1    # reads more open: taken
    hold.reading("r", (1.0, 0.0, 0.2), False, 1.0, False)
    assert hold.reading("r", (0.3, 0.0, 0.2), True, 0.3, False)[0] == 0.3    # the other eye closing too
    hold.reading("r", (1.0, 0.0, 0.2), False, 1.0, False)
    assert hold.reading("r", (0.3, 0.0, 0.2), True, 1.0, True)[0] == 0.3     # both inconsistent
    off = EdgeHold(enabled=False)
    off.reading("r", (1.0, 0.0, 0.2), False, 1.0, False)
    assert off.reading("r", (0.3, 0.0, 0.2), True, 1.0, False)[0] == 0.3


def test_a_reset_forgets_the_last_reading():
    # a face lost and found again: its first inconsistent frame is not held at the
    # lost face's reading
    hold = EdgeHold()
    hold.reading("l", (1.0, 0.1, 0.2), False, 1.0, False)
    hold.reset()
    assert hold.reading("l", (0.5, 0.0, 0.2), True, 1.0, False) == (0.5, 0.0, 0.2)
