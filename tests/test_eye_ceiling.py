"""benchmarks/eye_ceiling.py: the shrunk copy on its canvas, and the oracle's lid channels."""
import importlib.util
from pathlib import Path

import numpy as np

from streamface import params as P
from streamface.temporal.blink import CLOSED_RATIO

_PATH = Path(__file__).resolve().parents[1] / "benchmarks" / "eye_ceiling.py"
_spec = importlib.util.spec_from_file_location("eye_ceiling", _PATH)
eye_ceiling = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(eye_ceiling)

R, L = P.CHANNEL_INDEX["orbicularis_oculi_r"], P.CHANNEL_INDEX["orbicularis_oculi_l"]


def test_the_copy_is_shrunk_and_centred_on_the_grey_canvas_and_cut_where_it_overhangs():
    frame = np.zeros((100, 200, 3), np.uint8)
    frame[:, :100] = 200                                   # the left half bright
    out = eye_ceiling.canvas_copy(frame, 0.5, (300, 150))
    assert out.shape == (150, 300, 3)
    assert out[75, 100, 0] == 200 and out[75, 199, 0] == 0    # the copy spans x 100-199, y 50-99
    assert out[75, 99, 0] == 40 and out[75, 201, 0] == 40 and out[49, 150, 0] == 40 and out[100, 150, 0] == 40
    big = eye_ceiling.canvas_copy(frame, 2.0, (100, 100))  # larger than the canvas: its middle kept
    assert big.shape == (100, 100, 3) and (big[:, :50, 0] == 200).all() and (big[:, 50:, 0] == 0).all()


def test_the_oracle_lids_follow_the_source_reading_with_its_gain_and_leave_the_rest():
    n, calib = 60, 25
    eyes = np.full((n, 2), 0.30)
    eyes[40:45, 0] = 0.30 * CLOSED_RATIO                   # the right eye shut
    eyes[50, :] = 0.27                                     # both a tenth narrower
    eyes[55, 1] = np.nan                                   # the left unseen
    params = np.full((n, P.N_CHANNELS), 0.25)
    out = eye_ceiling.oracle_lids(params, eyes, calib)
    others = [i for i in range(P.N_CHANNELS) if i not in (R, L)]
    assert np.array_equal(out[:, others], params[:, others]) and np.array_equal(params, np.full_like(params, 0.25))
    assert np.allclose(out[:40, [R, L]], 0.0)               # at the first second's level: open
    assert np.allclose(out[40:45, R], 1.0) and np.allclose(out[40:45, L], 0.0)
    assert out[55, L] == 0.0
    doubled = eye_ceiling.oracle_lids(params, eyes, calib, gain=2.0)
    assert 0.0 < out[50, R] < doubled[50, R] < 1.0         # a small narrowing drawn larger with the gain
