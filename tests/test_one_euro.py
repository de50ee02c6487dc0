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


def _twins(mc, beta, d_cutoff=1.0, deadband=0.0):
    return OneEuro(mc, beta, d_cutoff, deadband), OneEuro(mc, beta, d_cutoff, deadband)


def test_the_kernel_gives_the_numpy_steps_numbers_to_the_bit():
    rng = np.random.default_rng(3)
    n = 22
    mc = np.where(rng.random(n) < 0.2, np.inf, rng.uniform(0.1, 3.0, n))     # some channels unfiltered
    beta = rng.uniform(0.0, 2.0, n)
    deadband = np.where(rng.random(n) < 0.3, 0.0, rng.uniform(0.0, 500.0, n))
    for settings in ((mc, beta, 1.0), (1.0, 0.0, 1.0), (1.5, 0.7, 0.5), (mc, 0.3, 2.0), (mc, beta, 1.0, deadband),
                     (0.5, 1.0, 1.0, 20.0)):
        kernel, numpy_steps = _twins(*settings)
        t = 0.0
        for k in range(300):
            t += rng.choice([1 / 25, 1 / 30, 0.004, 0.2])
            if k == 150:
                t -= 1.0                                   # time going back: both reset
            x = rng.normal(0, 50, n) * rng.choice([0.01, 1.0, 10.0])
            x[rng.random(n) < 0.1] = np.nan                # channels lost and found again
            x[rng.random(n) < 0.02] = np.inf
            if k % 7 == 0 and hasattr(kernel, "beta"):
                kernel.beta = numpy_steps.beta = rng.uniform(0, 3)     # as the extractor sets it
            a, b = kernel(x, t), numpy_steps.step_reference(x, t)
            assert np.array_equal(a, b, equal_nan=True), (settings, k)
            assert np.array_equal(kernel._dx, numpy_steps._dx, equal_nan=True)


def test_a_sample_of_another_shape_is_refused():
    f = OneEuro(1.0, 0.0)
    f(np.zeros(4), 0.0)
    try:
        f(np.zeros(3), 0.04)
    except ValueError:
        return
    raise AssertionError("a sample of another shape was filtered")


def test_a_speed_within_the_deadband_leaves_the_cutoff_at_rest():
    """Below the deadband the filter is the plain low-pass at min_cutoff (its speed
    does not open it); above it, it opens by beta per unit of speed beyond."""
    t = np.arange(60) / 25.0
    x = np.where(t > 1.0, 3.0 * (t - 1.0), 0.0)            # still, then a ramp of 3 units / s
    low, plain, banded, wide = OneEuro(1.0, 0.0), OneEuro(1.0, 1.0), OneEuro(1.0, 1.0, deadband=1.0), \
        OneEuro(1.0, 1.0, deadband=1e6)
    out = np.array([[f(np.array([v]), s)[0] for f in (low, plain, banded, wide)] for v, s in zip(x, t)])
    assert np.array_equal(out[:, 3], out[:, 0])                     # never past the band: the low-pass
    lag = x[-1] - out[-1]
    assert lag[1] < lag[2] < lag[0]                                 # the band opens it less, but opens it
