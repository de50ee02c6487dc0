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
