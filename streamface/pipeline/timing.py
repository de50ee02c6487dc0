"""Per-stage timing: always on and cheap (time.perf_counter into preallocated arrays)."""
from __future__ import annotations

import numpy as np

STAGES = ("decode", "acquire", "extract", "pose", "fit", "solve", "smooth", "deform", "render", "readback",
          "encode", "end_to_end")


class Timings:
    """Durations per stage, in seconds, in fixed-size ring buffers (the newest `capacity`)."""

    def __init__(self, capacity: int = 200_000):
        self.capacity = capacity
        self._data: dict[str, np.ndarray] = {}
        self._n: dict[str, int] = {}

    def add(self, stage: str, seconds: float) -> None:
        """Record one duration.

        Parameters
        ----------
        stage : str
            The stage's name (`STAGES` first in reports, others after them).
        seconds : float
            How long it took.
        """
        buf = self._data.get(stage)
        if buf is None:
            buf = self._data[stage] = np.empty(self.capacity)
            self._n[stage] = 0
        buf[self._n[stage] % self.capacity] = seconds
        self._n[stage] += 1

    def values(self, stage: str) -> np.ndarray:
        """The recorded durations of a stage, seconds, oldest first: (n,) float64."""
        n = self._n.get(stage, 0)
        return self._data[stage][: min(n, self.capacity)] if n else np.empty(0)

    def reset(self) -> None:
        """Forget every recorded duration (after a warm-up); the buffers stay allocated."""
        self._n = {k: 0 for k in self._n}

    def medians_ms(self) -> dict[str, float]:
        """The median duration of every stage with data, {stage: milliseconds}."""
        return {k: 1000 * float(np.median(self.values(k))) for k in self._ordered() if self._n[k]}

    def summary(self) -> dict[str, dict[str, float]]:
        """The percentiles of every stage with data.

        Returns
        -------
        dict
            {stage: {p50_ms, p95_ms, p99_ms, max_ms, mean_ms, count}}, `STAGES`
            first, in order, then any others by name.
        """
        out = {}
        for k in self._ordered():
            v = self.values(k) * 1000
            if v.size:
                out[k] = {"p50_ms": float(np.percentile(v, 50)), "p95_ms": float(np.percentile(v, 95)),
                          "p99_ms": float(np.percentile(v, 99)), "max_ms": float(v.max()),
                          "mean_ms": float(v.mean()), "count": int(v.size)}
        return out

    def _ordered(self) -> list[str]:
        known = [s for s in STAGES if s in self._n]
        return known + sorted(k for k in self._n if k not in STAGES)
