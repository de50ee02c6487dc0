"""Eyelid closure and blink events from the eye aspect ratio, one eye at a time
(winks stay winks).

Each eye has two open-eye levels that adapt to the person, both frozen while the eye
closes. The ratio of the EAR to them gives

* the closure, in [-1, 1] (`closure_of`), against the open level: the median of the
  first LEVEL_S, then following the open EAR with a time constant of LEVEL_TAU_S: 0 at
  the level, 1 at CLOSED_RATIO of it, so a lowered lid (looking down, a squint) lowers
  the target's lid, and below 0 for an eye opened wider; it drives
  `orbicularis_oculi_*` directly, unsmoothed, so blinks stay crisp. The level is slow
  because an eye's openness changes slowly too (cap12's median EAR falls 11-15% over its
  53 s): the event baseline's 3 s time constant took those changes out of the target's
  lids (`level_tau_s=None` in `BlinkTracker` draws against the event baseline, as before);
* blink events, against the baseline (time constant BASELINE_TAU_S): the ratio falls
  below CLOSE_AT having dropped by DROP or more within FALL_S (a blink shuts fast; a
  glance down lowers the lids more slowly), and the eye reopens (the ratio back above
  OPEN_AT, or risen by REOPEN from its lowest, as when a blink ends in a downcast
  gaze) within MAX_BLINK_S; a longer closure is
  lowered lids, not a blink. The per-frame flag is on from the fall until the eye
  reopens or MAX_BLINK_S has passed; `events` lists the blinks, once each has ended.

Both eyes shut together in a blink, and one eye's measure may lag the other's: an
eye partly closed (below OPEN_AT) while the other is closed (below CLOSE_AT) counts
as closed as the other (`BlinkTracker`); an eye that stays open makes a wink.

The two eyes also open and narrow together: the reference's two EARs correlate 0.88-0.94
on the shared webcam clips, ours 0.73-0.90, since each eye's lid finder errs on its own.
So the two EARs are read as one openness and a difference between the eyes
(`EyePair`) while both are open (above CLOSE_AT): a difference that lasts (one eye held
narrower) is kept, and a quick one loses PAIR_SHARE of itself up to PAIR_NOISE of the
open level, so a one-frame error of one eye's lids moves that eye by three quarters of
it, the other by a quarter; a closing or closed eye is read on its own, so blinks and
winks are as before.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

CLOSE_AT, OPEN_AT = 0.6, 0.8           # fractions of the open-eye baseline
CLOSED_RATIO = 0.35                    # the EAR, as a fraction of the baseline, at full closure
CLOSURE_POWER = 1.9                    # partial closures drawn less closed (see `closure_of`)
WIDEN_GAIN = 1.5                       # an eye opened wider: channel per unit of EAR ratio (`closure_of`)
NARROW_CAP = 0.3                       # a narrowing is drawn at least as WIDEN_GAIN times it, up to this
BASELINE_TAU_S = 3.0                   # time constant of the baseline while the eye is open
DROP, FALL_S = 0.35, 0.25              # a blink's fall: this share of the baseline within this time
REOPEN = 0.25                          # risen this much from its lowest, a closed eye has reopened
MAX_BLINK_S = 0.5                      # a blink reopens within this of its fall
LEVEL_S = 1.0                          # the closure's open level: the median of this first stretch,
LEVEL_TAU_S = 60.0                     # then this time constant while the eye is open
PAIR_NOISE = 0.2                       # a quick difference between the eyes' ratios up to this ...
PAIR_SHARE = 0.5                       # ... is this much noise (the rest, and beyond it, kept)
PAIR_TAU_S = 5.0                       # the lasting difference's time constant, both eyes open


def closure_of(ratio: float, narrow_cap: float = NARROW_CAP) -> float:
    """The eyelid channel for an EAR `ratio` to the open-eye baseline, in [-1, 1]: 0 at
    the baseline, 1 (shut) at CLOSED_RATIO, and below 0 for an eye opened wider:
    WIDEN_GAIN times the ratio's excess (the model's lids open by 1.1 of their opening
    per unit of the channel, but the observer saw a photo target's eyes widen by only
    0.16-0.19 at -0.5, so a gain of 1 drew webcam widening too small).

    Between the two the closure rises as a power (CLOSURE_POWER) of the linear share:
    the source's EAR floor (CLOSED_RATIO) is well above a drawn lid's, so a linear map
    drew a squint as a half-closed lid, and the target read as closed in 12.2% of
    franck's frames against the source's 6.7%; with the power, 8.8% (the observer,
    franck -> astronaut; eye openness r 0.78 / 0.75 -> 0.78 / 0.79).

    The power alone drew a small narrowing as almost nothing (a ratio of 0.9 as 0.03,
    while 1.1 widens by 0.15), and the webcam clips' eye motion is mostly that: a
    narrowing is drawn at least as the widening is, WIDEN_GAIN times it, up to
    `narrow_cap` (0: the power alone, as before), so the mapping has one slope
    through the open level and still draws a squint short of a blink."""
    if ratio >= 1.0:
        return max(WIDEN_GAIN * (1.0 - ratio), -1.0)
    c = min((1.0 - ratio) / (1.0 - CLOSED_RATIO), 1.0)
    return max(c ** CLOSURE_POWER, min(WIDEN_GAIN * (1.0 - ratio), narrow_cap))


@dataclass(frozen=True)
class BlinkEvent:
    """One eye's blink: from the frame time it fell to the one it reopened (s)."""
    start_s: float
    end_s: float


class OpenLevel:
    """The open-eye EAR the closure is drawn against: the median of the first LEVEL_S,
    then an exponential follower (time constant `tau_s`) of the EAR while the eye is open."""

    def __init__(self, tau_s: float = LEVEL_TAU_S) -> None:
        self.tau_s = tau_s
        self.value: float | None = None
        self._first: list[float] = []
        self._t0: float | None = None

    def update(self, ear: float, t: float, dt: float, is_open: bool) -> None:
        """Take this frame's EAR (finite) at time t (s), dt after the last frame."""
        if self._t0 is None:
            self._t0 = t
        if t - self._t0 < LEVEL_S:
            self._first.append(ear)
            self.value = float(np.median(self._first))
        elif is_open:
            self.value += (1.0 - math.exp(-dt / self.tau_s)) * (ear - self.value)


class EyeBlink:
    """One eye: ratio(ear, t) and step(ratio, t) -> closure; `.blinking` the event
    flag; `.events` the blinks that have ended. level_tau_s: the closure's open level
    (`OpenLevel`), or None to draw the closure against the event baseline."""

    def __init__(self, level_tau_s: float | None = LEVEL_TAU_S) -> None:
        self.baseline: float | None = None
        self.level = OpenLevel(level_tau_s) if level_tau_s is not None else None
        self.closed = False                 # below CLOSE_AT, not yet reopened
        self.blinking = False
        self.events: list[BlinkEvent] = []
        self._t: float | None = None
        self._fell_at: float | None = None  # the current blink's fall, while it may still be one
        self._lowest = 1.0
        self._recent: deque[tuple[float, float]] = deque(maxlen=64)    # (t, ratio)

    @property
    def open_level(self) -> float | None:
        """The open EAR the closure is drawn against (the event baseline without a
        level), None before the first EAR."""
        return self.level.value if self.level is not None and self.level.value is not None else self.baseline

    def ratio(self, ear: float, t: float) -> float:
        """This frame's EAR over the open-eye baseline (NaN if either is unknown)."""
        if not math.isfinite(ear):
            return math.nan
        if self.baseline is None:
            self.baseline, self._t = ear, t
        return ear / max(self.baseline, 1e-6)

    def step(self, ratio: float, ear: float, t: float) -> float:
        """Advance the state by one frame; returns the closure in [-1, 1]. NaN keeps the last state."""
        if not math.isfinite(ratio):
            return 1.0 if self.closed else 0.0
        dt = max(t - self._t, 1e-3) if self._t is not None else 0.04
        self._t = t
        self._events(ratio, t)
        closure = closure_of(ratio)
        is_open = not self.closed and ratio > CLOSE_AT and math.isfinite(ear)
        if self.level is not None and math.isfinite(ear):
            if self.level.value is not None:           # the same eye state in the level's units
                closure = closure_of(ratio * self.baseline / max(self.level.value, 1e-6))
            self.level.update(ear, t, dt, is_open)
        if is_open:
            self.baseline += (1.0 - math.exp(-dt / BASELINE_TAU_S)) * (ear - self.baseline)
        return closure

    def update(self, ear: float, t: float) -> float:
        """Closure in [-1, 1] for this frame's EAR at time t (s), this eye alone."""
        return self.step(self.ratio(ear, t), ear, t)

    def _events(self, ratio: float, t: float) -> None:
        while self._recent and t - self._recent[0][0] > FALL_S:
            self._recent.popleft()
        peak = max([r for _, r in self._recent], default=ratio)
        self._recent.append((t, ratio))
        if self.closed and (ratio > OPEN_AT or ratio > self._lowest + REOPEN):
            if self._fell_at is not None and t - self._fell_at <= MAX_BLINK_S:
                self.events.append(BlinkEvent(self._fell_at, t))
            self.closed, self.blinking, self._fell_at = ratio <= OPEN_AT and ratio < CLOSE_AT, False, None
            self._lowest = ratio
            return
        if ratio < CLOSE_AT:
            if not self.closed:
                self.closed, self._lowest = True, ratio
            self._lowest = min(self._lowest, ratio)
            if self._fell_at is None and peak - ratio >= DROP:
                self._fell_at, self.blinking, self._lowest = t, True, ratio
        if self._fell_at is not None and t - self._fell_at > MAX_BLINK_S:
            self.blinking = False


class EyePair:
    """The two eyes' EARs read together: pool(ear (2,), level (2,), t) -> (2,) EARs
    whose ratios to their open levels keep their mean, and whose difference is the
    lasting one (an exponential follower, time constant PAIR_TAU_S, of the difference
    while both eyes are open) plus the quick rest less `share` of it up to `noise` (the
    share of the eyes' independent errors taken out; a difference beyond `noise` loses
    only share * noise). A missing eye or level, the first LEVEL_S (the open levels' own
    first stretch) and with `open_only` an eye at or below CLOSE_AT of its level (closing,
    shut: a blink or a wink) leave the EARs as they are."""

    def __init__(self, noise: float = PAIR_NOISE, share: float = PAIR_SHARE, open_only: bool = True) -> None:
        self.noise, self.share, self.open_only = noise, share, open_only
        self.lasting: float | None = None       # the eyes' lasting ratio difference, right - left
        self._t: float | None = None
        self._start: float | None = None

    def pool(self, ear: np.ndarray, level: tuple, t: float) -> np.ndarray:
        """This frame's EARs (2,) at time t (s), each eye's open `level` (None if unknown)."""
        ear = np.asarray(ear, dtype=float)
        l0, l1 = level
        if l0 is None or l1 is None:
            return ear
        e0, e1 = ear.tolist()                   # plain floats: NumPy's arithmetic, a fraction of its cost
        if not (math.isfinite(e0) and math.isfinite(e1)):
            return ear
        if self._start is None:
            self._start = t
        x0, x1 = e0 / max(l0, 1e-6), e1 / max(l1, 1e-6)
        d = x0 - x1
        low = min(x0, x1)
        if t - self._start < LEVEL_S or (self.open_only and low <= CLOSE_AT):
            return ear                          # the first second teaches the open levels as before
        if self.lasting is None:
            self.lasting = d
        elif low > CLOSE_AT:
            dt = max(t - self._t, 1e-3) if self._t is not None else 0.04
            self.lasting += (1.0 - math.exp(-dt / PAIR_TAU_S)) * (d - self.lasting)
        self._t = t
        quick = d - self.lasting
        d = self.lasting + quick - self.share * min(max(quick, -self.noise), self.noise)
        mean = 0.5 * (x0 + x1)
        return np.array([(mean + 0.5 * d) * l0, (mean - 0.5 * d) * l1])


class BlinkTracker:
    """Both eyes: update(ear (2,), t) -> (closure (2,), blinking (2,) bool).
    level_tau_s: see `EyeBlink` (None: the closure against the event baseline, as before);
    pair_noise: `EyePair`'s noise (0: each eye on its own, as before). `.ear` is the
    last frame's EARs as the eyes were read (paired)."""

    def __init__(self, level_tau_s: float | None = LEVEL_TAU_S, pair_noise: float = PAIR_NOISE) -> None:
        self.eyes = (EyeBlink(level_tau_s), EyeBlink(level_tau_s))
        self.pair = EyePair(pair_noise) if pair_noise > 0 else None
        self.ear = np.full(2, np.nan)

    def update(self, ear: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Closure and blink flags of [right, left] for this frame's EARs at time t (s)."""
        if self.pair is not None:
            right, left = self.eyes
            ear = self.pair.pool(ear, (right.open_level, left.open_level), t)
        self.ear = np.asarray(ear, dtype=float)
        r = [e.ratio(float(x), t) for e, x in zip(self.eyes, ear)]
        both = list(r)
        for k in (0, 1):
            other = r[1 - k]
            if math.isfinite(r[k]) and math.isfinite(other) and other < CLOSE_AT and r[k] < OPEN_AT:
                both[k] = min(r[k], other)
        c = np.array([e.step(x, float(a), t) for e, x, a in zip(self.eyes, both, ear)])
        return c, np.array([e.blinking for e in self.eyes])


def blink_events(per_eye: tuple[list[BlinkEvent], list[BlinkEvent]]) -> list[BlinkEvent]:
    """Blinks of both eyes: the events of the two eyes (right, left) that overlap, each
    pair as one event from the earlier start to the later end, overlapping ones merged."""
    right, left = per_eye
    pairs = [BlinkEvent(min(a.start_s, b.start_s), max(a.end_s, b.end_s))
             for a in right for b in left if a.start_s <= b.end_s and b.start_s <= a.end_s]
    merged: list[BlinkEvent] = []
    for e in sorted(pairs, key=lambda e: e.start_s):
        if merged and e.start_s <= merged[-1].end_s:
            merged[-1] = BlinkEvent(merged[-1].start_s, max(merged[-1].end_s, e.end_s))
        else:
            merged.append(e)
    return merged
