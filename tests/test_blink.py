import numpy as np
import pytest

from streamface.temporal.blink import BlinkTracker


def test_blinks_and_winks_with_hysteresis():
    bt = BlinkTracker()
    t = np.arange(200) / 25
    ear = np.full((200, 2), 0.28) + np.random.default_rng(0).normal(0, 0.005, (200, 2))
    ear[80:86, :] = 0.06            # a blink of both eyes
    ear[140:146, 0] = 0.07          # a wink of the right eye
    out = [bt.update(e, ti) for e, ti in zip(ear, t)]
    closure = np.array([o[0] for o in out])
    blinking = np.array([o[1] for o in out])
    assert blinking[81:86].all() and not blinking[60:79].any() and not blinking[90:139].any()
    assert (closure[81:86] > 0.9).all() and (closure[60:79] < 0.2).all()
    assert blinking[141:146, 0].all() and not blinking[141:146, 1].any()
    assert abs(bt.eyes[0].baseline - 0.28) < 0.02                # the baseline did not follow the blinks


def test_baseline_adapts_to_the_person_and_nan_keeps_state():
    bt = BlinkTracker()
    for k in range(300):
        bt.update(np.array([0.2, 0.2]), k / 25)
    assert abs(bt.eyes[0].baseline - 0.2) < 1e-6
    c, b = bt.update(np.array([np.nan, 0.2]), 12.1)
    assert c[0] == 0.0 and not b[0]


def _events(ear, fps=25.0):
    from streamface.temporal.blink import blink_events
    bt = BlinkTracker()
    flags = [bt.update(e, k / fps)[1] for k, e in enumerate(ear)]
    return bt, np.array(flags), blink_events(tuple(e.events for e in bt.eyes))


def test_a_blink_is_an_event_that_ends_when_the_eye_reopens():
    ear = np.full((150, 2), 0.28)
    ear[60:65] = 0.05                                  # 200 ms shut
    bt, flags, events = _events(ear)
    assert len(events) == 1 and abs(events[0].start_s - 60 / 25) < 1e-9 and abs(events[0].end_s - 65 / 25) < 1e-9
    assert flags[60:65].all() and not flags[65:].any() and not flags[:60].any()


def test_looking_down_is_not_a_blink():
    """Lids lowered slowly (over 0.6 s) and held for 2 s: the lids follow, no blink event."""
    ear = np.full((200, 2), 0.28)
    ear[40:55] = np.linspace(0.28, 0.08, 15)[:, None]
    ear[55:105] = 0.08
    ear[105:115] = np.linspace(0.08, 0.28, 10)[:, None]
    bt, flags, events = _events(ear)
    assert events == [] and not flags.any()
    # a fast fall held too long (looking down at once) is no blink either: the flag ends
    ear2 = np.full((200, 2), 0.28)
    ear2[40:100] = 0.08
    bt2, flags2, events2 = _events(ear2)
    assert events2 == [] and flags2[40:50].all() and not flags2[60:].any()


def test_a_wink_is_one_eye_and_a_lagging_eye_joins_a_blink():
    ear = np.full((200, 2), 0.28)
    ear[50:55, 1] = 0.05                               # left wink, right open
    ear[120:125, 0] = 0.05                             # blink: right shut, left only partly (lagging measure)
    ear[120:125, 1] = 0.2
    bt, flags, events = _events(ear)
    assert flags[50:55, 1].all() and not flags[50:55, 0].any()
    assert flags[120:125].all()
    assert len(events) == 1 and abs(events[0].start_s - 120 / 25) < 1e-9   # both eyes: the blink only


def test_closure_shuts_fully_at_the_closed_ratio_and_draws_partial_closures_less_closed():
    from streamface.temporal.blink import CLOSED_RATIO, WIDEN_GAIN, closure_of
    ratios = np.linspace(0.0, 1.5, 151)
    c = np.array([closure_of(r) for r in ratios])
    assert closure_of(CLOSED_RATIO) == 1.0 and closure_of(0.0) == 1.0 and closure_of(1.0) == 0.0
    assert np.all(np.diff(c) <= 1e-12)                       # less open, more closed: monotone
    assert closure_of(1.3) == pytest.approx(-0.3 * WIDEN_GAIN)   # wider than the baseline opens the lids
    assert closure_of(3.0) == -1.0
    linear = (1 - 0.6) / (1 - CLOSED_RATIO)
    assert 0.0 < closure_of(0.6) < 0.75 * linear             # a squint is not drawn as a half blink


def test_a_small_narrowing_is_drawn_as_much_as_a_small_widening():
    """One slope through the open level: 0.9 of it closes the lids as far as 1.1 opens
    them (the power alone drew 0.03 against 0.15), up to NARROW_CAP; 0 keeps the power alone."""
    from streamface.temporal.blink import CLOSED_RATIO, CLOSURE_POWER, NARROW_CAP, closure_of
    for d in (0.02, 0.05, 0.1, 0.15):
        assert closure_of(1 - d) == pytest.approx(-closure_of(1 + d))
    assert closure_of(0.6) == pytest.approx(max(NARROW_CAP, (0.4 / (1 - CLOSED_RATIO)) ** CLOSURE_POWER))
    assert closure_of(0.9, narrow_cap=0.0) == pytest.approx((0.1 / (1 - CLOSED_RATIO)) ** CLOSURE_POWER)


def test_slow_narrowing_reaches_the_lids_and_the_event_baseline_does_not_take_it_out():
    """The eyes narrow by 15% over 40 s (as over cap12): the closure follows against the
    slow open level, while the event baseline (3 s) has followed the EAR."""
    from streamface.temporal.blink import closure_of
    t = np.arange(1500) / 25
    ear = np.full((1500, 2), 0.28)
    ear[250:1250] = np.linspace(0.28, 0.238, 1000)[:, None]
    ear[1250:] = 0.238
    bt = BlinkTracker()
    closure = np.array([bt.update(e, ti)[0] for e, ti in zip(ear, t)])
    # at the ramp's end the level has followed by about a quarter of the 15%
    assert closure[1249, 0] > 0.5 * closure_of(0.238 / 0.265)
    assert closure[1249, 0] < closure_of(0.238 / 0.28) + 1e-9
    assert not any(e.events for e in bt.eyes)                        # and it is no blink
    old = BlinkTracker(level_tau_s=None)
    before = np.array([old.update(e, ti)[0] for e, ti in zip(ear, t)])
    assert before[-1, 0] < 1e-3 < closure[-1, 0]                    # the 3 s baseline took it out
    assert abs(bt.eyes[0].level.value - 0.238) < abs(0.28 - 0.238)  # the level does follow, slowly


def test_the_eyes_are_read_together_but_a_wink_stays_a_wink():
    """EyePair: a quick one-eye error under PAIR_NOISE moves that eye by three quarters of
    it and the other by a quarter, a lasting difference (one eye held narrower) is kept, a
    wink is left as it is (with open_only=False: kept but for PAIR_SHARE * PAIR_NOISE)."""
    from streamface.temporal.blink import PAIR_NOISE, PAIR_SHARE, EyePair
    level = (0.3, 0.25)
    for open_only in (True, False):
        pair = EyePair(open_only=open_only)
        for k in range(250):                                # 10 s, the right eye 0.9 of its level
            out = pair.pool(np.array([0.27, 0.25]), level, k / 25)
        assert np.allclose(out, [0.27, 0.25], atol=1e-3)  # the lasting difference is kept
        err = pair.pool(np.array([0.27 - 0.3 * 0.08, 0.25]), level, 250 / 25)  # one frame, right lids 0.08 low
        assert abs(err[0] / 0.3 - (0.9 - 0.06)) < 2e-3 and abs(err[1] / 0.25 - (1.0 - 0.02)) < 2e-3
        wink = pair.pool(np.array([0.3 * 0.2, 0.25]), level, 251 / 25)      # the right eye shut
        if open_only:
            assert np.array_equal(wink, [0.3 * 0.2, 0.25])
        else:
            quick = (0.2 - 1.0) - (0.9 - 1.0)
            assert abs((wink[0] / 0.3 - wink[1] / 0.25) - (-0.1 + quick + PAIR_SHARE * PAIR_NOISE)) < 5e-3
            assert wink[0] / 0.3 < 0.35 and wink[1] / 0.25 > 0.9
    assert np.isnan(pair.pool(np.array([np.nan, 0.25]), level, 252 / 25)[0])
    assert np.array_equal(pair.pool(np.array([0.1, 0.2]), (None, 0.25), 0.0), [0.1, 0.2])


class _EyePairReference:
    """EyePair.pool as it was on NumPy arrays (session 12): the oracle of the float version."""

    def __init__(self, noise, share, open_only):
        import math
        self.math, self.noise, self.share, self.open_only = math, noise, share, open_only
        self.lasting = self._t = self._start = None

    def pool(self, ear, level, t):
        from streamface.temporal.blink import CLOSE_AT, LEVEL_S, PAIR_TAU_S
        ear = np.asarray(ear, dtype=float)
        if any(v is None for v in level) or not np.isfinite(ear).all():
            return ear
        if self._start is None:
            self._start = t
        x = ear / np.maximum(level, 1e-6)
        d = float(x[0] - x[1])
        if t - self._start < LEVEL_S or (self.open_only and min(x) <= CLOSE_AT):
            return ear
        if self.lasting is None:
            self.lasting = d
        elif min(x) > CLOSE_AT:
            dt = max(t - self._t, 1e-3) if self._t is not None else 0.04
            self.lasting += (1.0 - self.math.exp(-dt / PAIR_TAU_S)) * (d - self.lasting)
        self._t = t
        quick = d - self.lasting
        d = self.lasting + quick - self.share * min(max(quick, -self.noise), self.noise)
        mean = 0.5 * float(x[0] + x[1])
        return np.array([(mean + 0.5 * d) * level[0], (mean - 0.5 * d) * level[1]])


def test_eye_pair_on_floats_equals_its_numpy_oracle():
    """EyePair.pool's plain-float arithmetic gives the NumPy version's EARs bit for bit:
    open eyes, blinks and winks, missing EARs and levels, levels near 0."""
    from streamface.temporal.blink import EyePair
    rng = np.random.default_rng(7)
    for open_only in (True, False):
        pair, ref = EyePair(0.2, 0.5, open_only), _EyePairReference(0.2, 0.5, open_only)
        for k in range(600):
            ear = 0.28 * rng.uniform(0.1, 1.3, 2)
            if k % 97 == 5:
                ear[rng.integers(2)] = np.nan
            level = (0.3 + 0.01 * rng.normal(), 1e-7 if k % 53 == 0 else 0.25)
            if k % 71 == 3:
                level = (None, 0.25)
            t = k / 25 + (0.5 if k > 300 else 0.0)
            got, want = pair.pool(ear, level, t), ref.pool(ear, level, t)
            assert np.array_equal(got, want, equal_nan=True) and got.tobytes() == want.tobytes()
            assert pair.lasting == ref.lasting


def test_a_one_eye_error_moves_the_lids_less_when_paired():
    rng = np.random.default_rng(1)
    ear = np.full((300, 2), 0.28) + rng.normal(0, 0.004, (300, 2))
    ear[150, 1] = 0.25                                      # one frame, the left lids found low
    paired, alone = BlinkTracker(), BlinkTracker(pair_noise=0.0)
    c_p = np.array([paired.update(e, k / 25)[0] for k, e in enumerate(ear)])
    c_a = np.array([alone.update(e, k / 25)[0] for k, e in enumerate(ear)])
    assert c_a[150, 1] > 0.12 and c_p[150, 1] < 0.8 * c_a[150, 1] and c_p[150, 0] > 0.02
    assert c_p[50:149].std(axis=0).max() < 0.9 * c_a[50:149].std(axis=0).min()   # each eye's own noise, shared
