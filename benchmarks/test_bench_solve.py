"""Speed of the per-frame fitting and solving (target: fitting plus solving < 0.5 ms).

    python -m pytest benchmarks/test_bench_solve.py --benchmark-columns=median,iqr,rounds
"""
import numpy as np
import pytest

from streamface import expressions as E
from streamface.model.face import load_generic
from streamface.solve.frame import FrameSolver
from streamface.vision.shape import Similarity


@pytest.fixture(scope="module")
def frames(model, deformer):
    sim = Similarity(90.0, 0.05, 220.0, 170.0)
    neutral = sim.to_image(model.vertices[model.feature_points, :2])
    expr = sim.to_image(deformer.apply(E.preset("happiness"))[model.feature_points, :2])
    return neutral, expr


@pytest.mark.parametrize("zones", ["exclusive", "overlap"])
@pytest.mark.parametrize("method", ["thesis", "lsq"])
def test_fit_and_solve_one_frame(benchmark, frames, method, zones):
    neutral, expr = frames
    fs = FrameSolver(neutral, load_generic(zones), method=method)
    fs.solve(expr)                                       # warm the kernels
    r = benchmark(fs.solve, expr)
    assert r.confidence.all() and np.abs(r.params).max() > 0.1
