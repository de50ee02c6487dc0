import numpy as np
import pytest

from streamface import params as P
from streamface.pipeline.retargeter import BROWS, EYES, MOUTH, Smoothing


def run(smoothing, x, fps=25.0):
    f = smoothing.filter()
    return np.array([f(xi, i / fps) for i, xi in enumerate(x)])


@pytest.mark.parametrize("group", [BROWS, MOUTH])
def test_default_smoothing_calms_still_stretches_and_keeps_steps(group):
    rng = np.random.default_rng(0)
    n = 120
    x = 0.2 + rng.normal(0, 0.02, (n, P.N_CHANNELS))
    x[70:] += 0.6                                          # a step change at frame 70
    y = run(Smoothing(), x)
    still = slice(15, 65)
    ratio = np.var(np.diff(y[still][:, group], axis=0)) / np.var(np.diff(x[still][:, group], axis=0))
    assert ratio < 0.3                                     # frame-to-frame variance cut by 70% at least

    def crossing(sig, level):
        return int(np.argmax(sig[70:] > level))

    for level in (0.5, 0.71):                              # 50% and 85% of the step
        delays = [crossing(y[:, c], level) - crossing(x[:, c], level) for c in group]
        assert max(delays) <= 2, (level, delays)


def test_eyes_are_not_smoothed_by_default_and_off_means_off():
    x = np.zeros((10, P.N_CHANNELS))
    x[5:, EYES] = 1.0
    y = run(Smoothing(), x)
    assert np.array_equal(y[:, EYES], x[:, EYES])
    assert Smoothing(None, None, None).filter() is None


def test_the_brows_default_follows_a_raise_without_a_frame_of_lag():
    """A 0.6 s brow raise and return with a little noise: the default brow filter's output
    matches the input best in time (lag 0), the earlier (1.0, 1.5) a frame late."""
    rng = np.random.default_rng(3)
    t = np.arange(200)
    x = np.zeros((len(t), P.N_CHANNELS)) + (0.5 * (1 - np.cos(2 * np.pi * np.clip((t - 50) / 15.0, 0, 1))))[:, None]
    x += rng.normal(0, 0.01, x.shape)

    def best_lag(smoothing):
        y = run(smoothing, x)[:, BROWS[0]]
        return int(np.argmax([np.corrcoef(x[20:195, BROWS[0]], y[20 + k:195 + k])[0, 1] for k in range(5)]))
    assert best_lag(Smoothing()) == 0
    assert best_lag(Smoothing(brows=(1.0, 1.5))) >= 1


def test_the_command_lines_smoothing_defaults_are_smoothings():
    """retarget's --smooth-brows / --smooth-mouth help and defaults are `Smoothing`'s own
    (temporal.channel_smoothing), not a copy that could drift from them."""
    from streamface.cli import build_parser
    from streamface.temporal.channel_smoothing import as_flag
    ap = build_parser()
    args = ap.parse_args(["retarget", "x", "--out", "null"])
    assert args.smooth_mouth == Smoothing().mouth and args.smooth_brows is None
    helps = {a.dest: a.help for a in args.subparser._actions}
    assert f"default: {as_flag(Smoothing().brows)};" in helps["smooth_brows"]
    assert f"default: {as_flag(Smoothing().mouth)})" in helps["smooth_mouth"]
    assert as_flag((1.0, 10.0)) == "1,10" and as_flag((0.5, 1.5)) == "0.5,1.5"
