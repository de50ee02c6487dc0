import numpy as np

from streamface.temporal.one_euro import OneEuro


def test_smooths_noise_on_a_still_signal():
    rng = np.random.default_rng(0)
    f = OneEuro(min_cutoff=1.0, beta=0.0)
    t = np.arange(300) / 30
    x = 5.0 + rng.normal(0, 1.0, (300, 4))
    y = np.array([f(xi, ti) for xi, ti in zip(x, t)])
    assert np.diff(y[50:], axis=0).std() < 0.3 * np.diff(x[50:], axis=0).std()
    assert abs(y[50:].mean() - 5.0) < 0.2


def test_follows_a_step_quickly_with_beta():
    t = np.arange(60) / 30
    x = np.where(t < 1.0, 0.0, 100.0)
    slow, fast = OneEuro(1.0, 0.0), OneEuro(1.0, 0.5)
    ys = np.array([slow(np.array([xi]), ti)[0] for xi, ti in zip(x, t)])
    yf = np.array([fast(np.array([xi]), ti)[0] for xi, ti in zip(x, t)])
    k = np.flatnonzero(t >= 1.0)[0]
    assert yf[k + 2] > 90 and ys[k + 2] < yf[k + 2]           # speed raises the cutoff: little lag


def test_nan_channels_pass_and_restart():
    f = OneEuro(1.0, 0.0)
    f(np.array([1.0, 1.0]), 0.0)
    y = f(np.array([np.nan, 1.0]), 0.033)
    assert np.isnan(y[0]) and y[1] == 1.0
    y = f(np.array([50.0, 1.0]), 0.066)
    assert y[0] == 50.0                                       # found again: no smoothing from stale state
    assert np.array_equal(f(np.array([3.0, 3.0]), 0.0), [3.0, 3.0])   # time going back resets
