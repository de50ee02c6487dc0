"""The One Euro filter (Casiez, Roussel, Vogel, CHI 2012), vectorised over channels.

A low-pass filter whose cutoff rises with the signal's speed: still stretches are
smoothed hard (little jitter), fast motion passes with little lag.

    f = OneEuro(min_cutoff=1.0, beta=0.05)
    y = f(x, t)          # x (..., ) array, t seconds; NaN channels pass through and reset

cutoff = min_cutoff + beta * |dx/dt| (Hz), the derivative itself low-passed at
d_cutoff; with a deadband, min_cutoff + beta * max(|dx/dt| - deadband, 0) (a speed
the noise alone gives does not open the filter). Units: x in whatever the channels
use; beta in Hz per (unit / s); deadband in units / s.
"""
from __future__ import annotations

import math

import numpy as np

from streamface.temporal._one_euro_kernel import one_euro_step


def smoothing_factor(cutoff, dt):
    """The smoothing factor a of a first-order low-pass y += a (x - y).

    Parameters
    ----------
    cutoff : float or ndarray
        The cutoff frequency, Hz (per channel or one).
    dt : float
        The step, seconds.

    Returns
    -------
    float or ndarray
        a in (0, 1], the shape of cutoff: 1 / (1 + 1 / (2 pi cutoff dt)).
    """
    if isinstance(cutoff, (float, int)) and cutoff > 0.0 and dt > 0.0:   # the same numbers in plain floats
        return 1.0 / (1.0 + 1.0 / (2.0 * math.pi * float(cutoff)) / dt)
    tau = 1.0 / (2.0 * math.pi * np.asarray(cutoff, float))
    return 1.0 / (1.0 + tau / dt)


class OneEuro:
    """The One Euro filter over a vector of channels.

    Parameters
    ----------
    min_cutoff : float or ndarray, shape (C,)
        The cutoff at rest, Hz (per channel, or one for all; inf = unfiltered).
    beta : float or ndarray, shape (C,)
        How fast the cutoff rises with speed, Hz per (unit / s).
    d_cutoff : float
        The cutoff of the derivative's own low-pass, Hz.
    deadband : float or ndarray, shape (C,)
        The (low-passed) speed below which the cutoff stays at min_cutoff, unit / s
        (per channel, or one for all; 0: the plain One Euro).
    """

    def __init__(self, min_cutoff: float | np.ndarray = 1.0, beta: float | np.ndarray = 0.0,
                 d_cutoff: float = 1.0, deadband: float | np.ndarray = 0.0):
        self.min_cutoff, self.beta, self.d_cutoff, self.deadband = min_cutoff, beta, d_cutoff, deadband
        self._x = None
        self._dx = None
        self._t = None

    def reset(self) -> None:
        """Forget the state: the next sample passes unfiltered."""
        self._x = self._dx = self._t = None

    @property
    def last_time(self) -> float | None:
        """The time (s) of the last sample filtered; None before the first or after `reset`."""
        return self._t

    def _restarted(self, x: np.ndarray, t: float) -> bool:
        """Start afresh from x when there is no state or time did not advance; True if so."""
        if self._x is None or self._t is None or t <= self._t:
            self._x, self._dx, self._t = x.copy(), np.zeros_like(x), t
            return True
        return False

    def __call__(self, x: np.ndarray, t: float) -> np.ndarray:
        """The filtered sample: x (C,) (or any shape, filtered per element) at time t seconds; a new array."""
        x = np.asarray(x, float)
        if self._restarted(x, t):
            return x.copy()
        if x.shape != self._x.shape:
            raise ValueError(f"a sample of shape {x.shape} for a filter of shape {self._x.shape}")
        dt = t - self._t
        a_d = float(smoothing_factor(self.d_cutoff, dt))
        flat = np.ascontiguousarray(x).reshape(-1)
        # the state arrays are this filter's own (never handed out): updated in place
        one_euro_step(flat, self._x.reshape(-1), self._dx.reshape(-1), _per_channel(self.min_cutoff),
                      _per_channel(self.beta), _per_channel(self.deadband), a_d, dt, self._x.reshape(-1), self._dx.reshape(-1))
        self._t = t
        return self._x.copy()

    def step_reference(self, x: np.ndarray, t: float) -> np.ndarray:
        """`__call__` in NumPy expressions: the test oracle of the kernel (`_one_euro_kernel`)."""
        x = np.asarray(x, float)
        if self._restarted(x, t):
            return x.copy()
        dt = t - self._t
        fresh = ~np.isfinite(self._x) & np.isfinite(x)        # channels found again: restart
        with np.errstate(invalid="ignore"):                   # lost channels (NaN, inf) are expected
            dx = (x - self._x) / dt
            dx = np.where(np.isfinite(dx), dx, 0.0)
            a_d = smoothing_factor(self.d_cutoff, dt)
            self._dx = self._dx + a_d * (dx - self._dx)
            cutoff = self.min_cutoff + np.asarray(self.beta) * np.maximum(np.abs(self._dx) - self.deadband, 0.0)
            a = smoothing_factor(cutoff, dt)
            y = self._x + a * (x - self._x)
        y = np.where(fresh | ~np.isfinite(y) | (a >= 1.0), x, y)       # an infinite cutoff passes exactly
        self._dx = np.where(fresh, 0.0, self._dx)
        self._x, self._t = y, t
        return y.copy()


def _per_channel(v) -> np.ndarray:
    """A filter setting (a number, or one per channel) as the kernel's 1-D float64 array."""
    return np.ascontiguousarray(v, np.float64).reshape(-1)
