"""benchmarks/render_split.py: what the rendered target loses of its model, and its pose leak."""
import importlib.util
from pathlib import Path

import numpy as np

_PATH = Path(__file__).resolve().parents[1] / "benchmarks" / "render_split.py"
_spec = importlib.util.spec_from_file_location("render_split", _PATH)
render_split = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(render_split)


def test_a_render_that_halves_its_model_and_reads_a_nod_as_expression_is_told_apart():
    rng = np.random.default_rng(5)
    n = 3000
    t = np.arange(n) / 25.0
    model = 0.05 * np.sin(0.9 * t) + rng.normal(0, 0.005, n)
    src_pose = np.c_[5 * np.sin(0.3 * t), 3 * np.sin(0.5 * t + 1), 2 * np.sin(0.4 * t + 2)]
    out_pose = 1.1 * src_pose + rng.normal(0, 0.2, (n, 3))
    src = model + 0.004 * src_pose[:, 1] / 10 + rng.normal(0, 0.002, n)       # a real head's small leak
    out = 0.5 * model + 0.02 * out_pose[:, 1] / 10 + rng.normal(0, 0.002, n)  # half the motion, a nod read
    out[7] = np.nan                                                            # a frame without a face
    s = render_split.split_measure(src, out, model, src_pose, out_pose)
    assert s["frames"] == n - 1
    assert abs(s["render_gain"] - 0.5) < 0.03
    assert abs(s["out_leak_per_10deg"]["pitch"] - 0.02) < 0.002 and abs(s["out_leak_per_10deg"]["yaw"]) < 0.002
    assert abs(s["src_leak_per_10deg"]["pitch"] - 0.004) < 0.002
    assert s["with_pose_r"] > max(s["render_r"] + 0.02, 0.98)                  # the nod explains the rest
