"""benchmarks/pose_sweep.py: what a turn either way round reads as."""
import importlib.util
from pathlib import Path

import numpy as np

_PATH = Path(__file__).resolve().parents[1] / "benchmarks" / "pose_sweep.py"
_spec = importlib.util.spec_from_file_location("pose_sweep", _PATH)
pose_sweep = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(pose_sweep)


def test_a_nod_read_on_either_turn_is_told_from_a_nod_that_follows_the_turn():
    cmd = pose_sweep.schedule()
    rng = np.random.default_rng(1)
    seen = cmd + rng.normal(0, 0.05, cmd.shape)
    seen[:, 1] += 0.12 * np.abs(cmd[:, 0]) + 0.05 * cmd[:, 0]      # even and odd crosstalk into pitch
    seen[:, 2] += 0.07 * cmd[:, 0]                                   # odd only into roll
    seen[40, :] = np.nan                                             # a frame the observer missed
    even = pose_sweep.turn_even(cmd, seen, np.isfinite(seen).all(1))
    assert abs(even[1] - 0.12) < 0.01 and abs(even[2]) < 0.01 and abs(even[0]) < 0.01


def test_a_point_that_rises_on_either_turn_is_told_from_one_that_slides_with_it():
    from streamface.points import N_POINTS, POINT_INDEX
    cmd = pose_sweep.schedule()
    rng = np.random.default_rng(2)
    base = rng.uniform(100, 200, (N_POINTS, 2))
    base[POINT_INDEX["eye_r_outer"]] = (100.0, 150.0)
    base[POINT_INDEX["eye_l_outer"]] = (180.0, 150.0)          # 80 px between the outer corners
    pts = np.repeat(base[None], len(cmd), axis=0) + rng.normal(0, 0.05, (len(cmd), N_POINTS, 2))
    pts[:, :, 0] += 2.0 * cmd[:, :1]                            # every point slides with the turn (odd)
    up = POINT_INDEX["eye_l_outer"]
    pts[:, up, 1] -= 0.4 * np.abs(cmd[:, 0])                    # one rises on either turn (even)
    pts[60:70, POINT_INDEX["nostril_r"]] = np.nan               # a point lost on some frames
    drift = pose_sweep.point_drift(cmd, pts)
    assert abs(drift[up, 1] + 0.4 / 80) < 2e-4
    others = np.delete(drift, up, axis=0)
    assert np.all(np.abs(others) < 2e-4)                         # the odd slide is not an even drift
