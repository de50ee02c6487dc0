"""benchmarks/pose_split.py: a run's pose miss split into the estimate and the render."""
import importlib.util
from pathlib import Path

import numpy as np

_PATH = Path(__file__).resolve().parents[1] / "benchmarks" / "pose_split.py"
_spec = importlib.util.spec_from_file_location("pose_split", _PATH)
pose_split = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(pose_split)


def _series(n=2000, seed=3):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / 25.0
    source = np.c_[5 * np.sin(0.7 * t), 3 * np.sin(1.1 * t + 1), 2 * np.sin(0.5 * t + 2)]
    commanded = source + rng.normal(0, 0.3, source.shape)          # the estimate's own error
    params = np.clip(rng.normal(0.2, 0.2, (n, 22)), 0, 1)
    return source, commanded, params, rng


def test_render_crosstalk_and_expression_are_told_apart():
    source, commanded, params, rng = _series()
    output = commanded + rng.normal(0, 0.05, commanded.shape)
    output[:, 1] += 0.15 * commanded[:, 0]                          # yaw drawn into pitch
    output[:, 2] += 4.0 * params[:, 5]                               # an expression read as roll
    s = pose_split.split_run(source, output, commanded, params)
    assert s["frames"] == len(source)
    assert s["pitch"]["crosstalk_r2"] > 0.8 and s["pitch"]["expression_r2"] < 0.1
    assert s["roll"]["expression_r2"] > 0.8 and s["roll"]["crosstalk_r2"] < 0.1
    # without the part each explains, the total comes back to the estimate's
    assert abs(s["pitch"]["total_r_without_crosstalk"] - s["pitch"]["est"][0]) < 0.01
    assert abs(s["roll"]["total_r_without_expression"] - s["roll"]["est"][0]) < 0.01
    assert s["roll"]["total"][0] < s["roll"]["est"][0] - 0.05
    # the yaw is drawn faithfully: render r near 1, slope 1
    assert s["yaw"]["render"][0] > 0.99 and abs(s["yaw"]["render"][1] - 1) < 0.02


def test_frames_with_nan_are_left_out():
    source, commanded, params, _ = _series(n=300)
    output = commanded.copy()
    output[10:20] = np.nan
    params[30, 4] = np.nan
    s = pose_split.split_run(source, output, commanded, params)
    assert s["frames"] == 300 - 11
    assert s["roll"]["render"][0] > 0.999


def test_a_turn_read_as_nod_either_way_is_not_counted_as_the_expression_that_comes_with_it():
    source, commanded, params, rng = _series()
    params[:, 0] = np.clip(np.abs(commanded[:, 0]) / 8 + rng.normal(0, 0.05, len(params)), 0, 1)  # a smile with turns
    output = commanded + rng.normal(0, 0.05, commanded.shape)
    output[:, 1] += 0.2 * np.abs(commanded[:, 0])                    # a turn either way read as a nod
    s = pose_split.split_run(source, output, commanded, params)["pitch"]
    assert s["expression_r2"] > 0.5                                 # the smile alone seems to explain it
    assert s["turns_r2"] > 0.9 and s["expression_beyond_turns_r2"] < 0.05
    assert s["crosstalk_r2"] < 0.1                                   # the turn's odd part alone does not
    assert abs(s["total_r_without_turns"] - s["est"][0]) < 0.01
    assert abs(s["total_r_without_both"] - s["est"][0]) < 0.01
