"""Speed of the per-frame foundation steps (targets: deform < 50 us, 512x512 render < 3 ms).

    python -m pytest benchmarks/test_bench_foundation.py --benchmark-columns=median,iqr,rounds
"""
import numpy as np
import pytest

from streamface import expressions as E
from streamface import params as P
from streamface.render.renderer import Renderer


def test_deform_full_parameter_vector(benchmark, deformer):
    rng = np.random.default_rng(0)
    p = rng.uniform(P.LOWER, P.UPPER)
    out = np.empty_like(deformer.model.vertices)
    benchmark(deformer.apply, p, out)
    assert np.abs(out - deformer.model.vertices).max() > 0


@pytest.mark.parametrize("samples", [0, 4])
def test_render_512_shaded_with_readback(benchmark, model, deformer, samples):
    r = Renderer(model, 512, 512, samples=samples)
    v = deformer.apply(E.preset("happiness"))
    out = np.empty((512, 512, 3), np.uint8)
    r.render(v, out=out)                      # first frame: shader compile, buffer setup
    benchmark(r.render, v, out=out)
    assert out.any()
    r.close()


def test_deform_and_render_512(benchmark, model, deformer):
    r = Renderer(model, 512, 512)
    p = E.preset("surprise")
    verts = np.empty_like(model.vertices)
    out = np.empty((512, 512, 3), np.uint8)

    def frame():
        deformer.apply(p, out=verts)
        r.render(verts, out=out)

    frame()
    benchmark(frame)
    r.close()
