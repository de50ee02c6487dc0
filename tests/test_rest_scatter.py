"""benchmarks/rest_scatter.py: our points' error at the reference's rest frames, slow and fast."""
import importlib.util
import sys
from pathlib import Path

import numpy as np

_BENCH = Path(__file__).resolve().parents[1] / "benchmarks"
sys.path.insert(0, str(_BENCH))
_spec = importlib.util.spec_from_file_location("rest_scatter", _BENCH / "rest_scatter.py")
rest_scatter = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(rest_scatter)


def test_a_slow_error_and_frame_noise_are_told_apart():
    rng = np.random.default_rng(3)
    n = 2000
    slow = 0.03 * np.sin(2 * np.pi * np.arange(n) / 250.0)     # a bias drifting over 10 s
    fast = rng.normal(0, 0.005, n)
    err = slow + fast
    err[50] = np.nan                                            # a frame without points
    rest = np.zeros(n, bool)
    rest[::3] = True
    sd, s_slow, s_fast, step = rest_scatter.split_sd(err, rest)
    assert abs(sd - np.nanstd(err[rest])) < 1e-12
    assert abs(s_slow - np.std(slow[rest])) < 0.15 * np.std(slow[rest])
    assert abs(s_fast - 0.005) < 0.0015
    assert np.isnan(step)                                       # no two rest frames in a row
    rest[:] = True
    assert abs(rest_scatter.split_sd(err, rest)[3] - 0.005 * np.sqrt(2)) < 0.002


def test_runs_of_rest_frames_join_short_gaps():
    rest = np.zeros(40, bool)
    rest[[2, 3, 4, 8, 9, 30, 31]] = True                        # 4 -> 8: a gap of 3 frames, joined
    runs = rest_scatter.segments(rest)
    assert [(int(s[0]), int(s[-1])) for s in runs] == [(2, 9), (30, 31)]
    assert rest_scatter.segments(np.zeros(5, bool)) == []
