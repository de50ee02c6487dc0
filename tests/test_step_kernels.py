"""The lsq solver's Gauss-Newton step with its constant part computed once
(`solve._step_kernels`) gives its oracle's numbers to the bit (`_kernels.gauss_newton_step`)."""
import numpy as np
import pytest

from streamface import params as P
from streamface.model.fitting import fit_neutral
from streamface.solve import _kernels as K
from streamface.solve._step_kernels import cached_gauss_newton_step, step_constants
from streamface.solve.solvers import FD_STEP, SPHINCTERS, MuscleSolver
from streamface.vision.shape import MEAN_SHAPE


def _steps(s, b, c, lower, upper, proj, l1):
    """c after one step of the plain kernel and of the cached one, (2, 22)."""
    d = s._observed_deformer
    args = (d._base, d._ev, d._ech, d._evec, d._elim, lower, upper, s._observed_xy, s._w, s._A, s._ridge, b)
    plain, cached = c.copy(), c.copy()
    K.gauss_newton_step(*args, plain, FD_STEP, SPHINCTERS[0], 200, proj, l1)
    m, n = s._A.shape
    pa0, g0 = np.empty((m, n)), np.empty((n, n))
    step_constants(proj, s._A, SPHINCTERS[0], pa0, g0)
    cached_gauss_newton_step(*args, cached, FD_STEP, SPHINCTERS[0], 200, proj, l1, pa0, g0)
    return plain, cached


@pytest.mark.parametrize("seed", range(6))
def test_the_cached_step_is_the_plain_kernels_step_to_the_bit(model, seed):
    rng = np.random.default_rng(seed)
    s = MuscleSolver(fit_neutral(model, MEAN_SHAPE + rng.normal(0, 0.01, MEAN_SHAPE.shape)))
    truth = rng.uniform(P.LOWER, P.UPPER) * (rng.random(P.N_CHANNELS) < 0.5)
    b = s._observed_displacement(truth) + rng.normal(0, 0.002, 2 * len(s.observed))
    start = np.clip(truth + rng.normal(0, 0.1, P.N_CHANNELS), P.LOWER, P.UPPER) * (rng.random(P.N_CHANNELS) < 0.7)
    lo, hi = P.LOWER.astype(float), P.UPPER.astype(float)
    l1 = rng.uniform(0, 0.05, P.N_CHANNELS) * np.einsum("ij,ij->j", s._A, s._A)
    held_lo, held_hi = lo.copy(), hi.copy()                 # a sphincter held at 0 (the relaxed solve)
    held = P.CHANNEL_INDEX["orbicularis_oris_radial"]
    held_lo[held] = held_hi[held] = 0.0
    for proj in (s._proj, s._no_proj):                      # "lsq", "lsq-anchored"
        for weights, lower, upper in ((np.zeros(P.N_CHANNELS), lo, hi), (l1, lo, hi), (l1, held_lo, held_hi)):
            plain, cached = _steps(s, b, start, lower, upper, proj, weights)
            assert np.abs(plain - start).max() > 1e-4              # the step moved
            assert plain.tobytes() == cached.tobytes()


def test_the_solver_keeps_each_projections_step_constants_with_its_rows(model):
    s = MuscleSolver(fit_neutral(model, MEAN_SHAPE))
    pa0, g0 = s._rows["lsq"][4]
    for method in ("lsq", "lsq-anchored"):             # what the kernel computes for that projection
        proj = s._rows[method][2]
        want_pa0, want_g0 = np.empty_like(pa0), np.empty_like(g0)
        step_constants(proj, s._A, SPHINCTERS[0], want_pa0, want_g0)
        assert np.array_equal(s._rows[method][4][0], want_pa0) and np.array_equal(s._rows[method][4][1], want_g0)
    assert not np.array_equal(s._rows["lsq-anchored"][4][0], pa0)
    assert not pa0[:, SPHINCTERS[0]:].any() and pa0[:, :SPHINCTERS[0]].any()


@pytest.mark.parametrize("seed", range(4))
def test_the_relaxed_bounds_kernel_gives_the_numpy_expressions_bounds_and_onset(model, seed):
    from streamface.solve._step_kernels import relaxed_bounds
    rng = np.random.default_rng(seed)
    s = MuscleSolver(fit_neutral(model, MEAN_SHAPE))
    lower, upper = s._lower, s._upper
    for _ in range(50):
        c = rng.uniform(lower, upper) * (rng.random(P.N_CHANNELS) < 0.5)
        l1 = rng.uniform(0, 1, P.N_CHANNELS) * (rng.random(P.N_CHANNELS) < 0.6)
        if rng.random() < 0.2:
            c[l1 > 0] = 0.0                                   # the dead zone kept nothing: no relaxing
        s._c = c
        lo, hi, onset = (np.full(P.N_CHANNELS, -7.0) for _ in range(3))
        relaxed = relaxed_bounds(c, l1, lower, upper, s._deadzone, lo, hi, onset)
        assert relaxed == bool((c[l1 > 0.0] != 0.0).any())
        if not relaxed:
            assert (lo == -7.0).all() and (hi == -7.0).all()  # nothing written
            continue
        keep = (c != 0.0) | (l1 == 0.0)
        assert lo.tobytes() == np.where(keep, lower, 0.0).tobytes()
        assert hi.tobytes() == np.where(keep, upper, 0.0).tobytes()
        assert onset.tobytes() == s._onset(l1).tobytes()


def test_the_observed_rows_kernel_gives_the_numpy_targets_and_finiteness(model):
    from streamface.solve._step_kernels import observed_rows
    rng = np.random.default_rng(1)
    s = MuscleSolver(fit_neutral(model, MEAN_SHAPE))
    for trial in range(20):
        expression = s.neutral.vertices + rng.normal(0, 0.01, s.neutral.vertices.shape)
        if trial % 4 == 3:
            expression[rng.integers(len(expression)), rng.integers(2)] = np.inf if trial % 8 == 3 else np.nan
        d = expression[:, :2] - s._xy
        b = np.empty(2 * len(s.observed))
        assert observed_rows(expression, s._xy, s.observed, s._w, b) == bool(np.isfinite(d).all())
        assert b.tobytes() == (s._w * d[s.observed].reshape(-1)).tobytes()
    with pytest.raises(ValueError):
        s.solve(expression)                                    # the last one is not finite
    assert s.solve(s.neutral.vertices[:, :2].tolist()).params.shape == (P.N_CHANNELS,)   # a list: NumPy's way
