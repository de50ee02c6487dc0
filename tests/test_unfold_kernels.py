"""`render._unfold_kernels` against their NumPy oracles (`Unfold.folded_reference`,
`Unfold.apply_reference`), to the bit, on folds made by the muscles and at random."""
import numpy as np

from streamface import params as P
from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.model.fitting import fit_neutral
from streamface.render import _unfold_kernels as K
from streamface.render.unfold import Unfold
from streamface.vision.shape import MEAN_SHAPE


def _deformed_frames(model, n=40, seed=0):
    """Models deformed by random strong parameters (many of them folded), (N, 3) each."""
    rng = np.random.default_rng(seed)
    deformer = Deformer(model)
    frames = []
    for _ in range(n):
        p = np.clip(rng.normal(0.0, 0.6, P.N_CHANNELS), -1.0, 1.0)
        frames.append(deformer.apply(p).copy())
    return frames


def test_the_folded_triangles_kernel_equals_its_oracle():
    model = fit_neutral(load_generic(), MEAN_SHAPE)
    unfold = Unfold(model)
    rng = np.random.default_rng(1)
    frames = _deformed_frames(model)
    frames += [model.vertices + rng.normal(0.0, 0.02, model.vertices.shape) for _ in range(20)]
    frames.append(np.full_like(model.vertices, np.nan))
    assert sum(len(unfold.folded_reference(v)) > 0 for v in frames) >= 20      # the test sees folds
    for v in frames:
        assert np.array_equal(unfold.folded(v), unfold.folded_reference(v))
        v32 = v.astype(np.float32)
        assert np.array_equal(unfold.folded(v32), unfold.folded_reference(v32))


def test_the_free_vertices_kernel_equals_numpy_unique_without_the_fixed():
    rng = np.random.default_rng(2)
    tris = rng.integers(0, 50, (80, 3)).astype(np.int64)
    fixed = rng.random(50) < 0.3
    mark = np.zeros(50, bool)
    out = np.empty(50, np.int64)
    for n_bad in (0, 1, 7, 80):
        bad = np.sort(rng.choice(80, n_bad, replace=False)).astype(np.int64)
        want = np.unique(tris[bad])
        want = want[~fixed[want]]
        k = K.free_vertices(tris, np.r_[bad, np.zeros(80 - n_bad, np.int64)], n_bad, fixed, mark, out)
        assert np.array_equal(out[:k], want)
        assert not mark.any()                          # the scratch is left clear


def test_unfolding_with_the_kernels_equals_its_numpy_oracle_to_the_bit():
    model = fit_neutral(load_generic(), MEAN_SHAPE)
    unfold = Unfold(model)
    folded = 0
    for v in _deformed_frames(model, seed=3):
        a, b = unfold.apply(v.copy()), unfold.apply_reference(v.copy())
        assert np.array_equal(a, b)
        folded += unfold.last_folded > 0
    assert folded >= 10
