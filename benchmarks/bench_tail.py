"""What makes the end-to-end tail of `streamface bench`: the slowest frames, stage by stage.

    .venv/bin/python benchmarks/bench_tail.py [--clip FILE] [--target PHOTO] [--frames 600] [--top 0.02]

Runs `commands.bench.run_bench` (the same pipeline, warm-up and null sink as
`streamface bench`) and records, per measured frame, every stage's time, the
garbage collector's pauses (`gc.callbacks`) and the neutral's re-estimates
(`temporal.calibrate.rest_neutral`, every 25 frames). Prints the end-to-end
percentiles, then for the slowest `--top` share of the frames how far each stage ran
over its own median, on average (ms), and what of it fell outside the stages; the
collector's pauses (count and time by generation); and the end-to-end median of the
frames with a re-estimate against the others. Default clip: the bench's 640x360
franck (`/tmp/lead/franck640.avi` if present, else the shared franck.mp4), onto the
shared astronaut photo.
"""
from __future__ import annotations

import argparse
import gc
import time
from pathlib import Path

import numpy as np

from streamface.pipeline import timing
from streamface.temporal import calibrate

DATA = Path(__file__).resolve().parents[1] / ".." / "shared" / "data"
DEFAULT_CLIPS = (Path("/tmp/lead/franck640.avi"), DATA / "clips" / "franck.mp4")
STAGES = ("decode", "extract", "pose", "fit", "solve", "smooth", "deform", "render", "readback", "encode")


class Recorder:
    """Per-frame stage times, GC pauses and neutral re-estimates, on the perf_counter clock."""

    def __init__(self):
        self.frames: list[dict] = []         # {stage: s}, with "end" (its perf_counter) and "end_to_end"
        self.gc: list[tuple[float, float, int]] = []        # (start, seconds, generation)
        self.estimates: list[tuple[float, float]] = []      # (start, seconds)
        self._row: dict = {}
        self._gc_start = 0.0

    def install(self) -> None:
        """Wrap `Timings.add` and `calibrate.rest_neutral`; add a GC callback."""
        add, rest_neutral = timing.Timings.add, calibrate.rest_neutral

        def timed_add(timings, stage, seconds):
            self._row[stage] = self._row.get(stage, 0.0) + seconds
            if stage == "end_to_end":
                self._row["end"] = time.perf_counter()
                self.frames.append(self._row)
                self._row = {}
            add(timings, stage, seconds)

        def timed_rest_neutral(*args, **kwargs):
            t = time.perf_counter()
            out = rest_neutral(*args, **kwargs)
            self.estimates.append((t, time.perf_counter() - t))
            return out

        def on_gc(phase, info):
            if phase == "start":
                self._gc_start = time.perf_counter()
            else:
                self.gc.append((self._gc_start, time.perf_counter() - self._gc_start, info["generation"]))

        timing.Timings.add = timed_add
        calibrate.rest_neutral = timed_rest_neutral
        gc.callbacks.append(on_gc)

    def frame_of(self, t: float, ends: np.ndarray, e2e: np.ndarray) -> int:
        """The measured frame whose end-to-end span holds time t, or -1."""
        i = int(np.searchsorted(ends, t))
        return i if i < len(ends) and ends[i] - e2e[i] <= t else -1


def report(rec: Recorder, n: int, top: float) -> None:
    """Print the tail's attribution for the last n measured frames."""
    rows = rec.frames[-n:]
    ends = np.array([r["end"] for r in rows])
    e2e = np.array([r["end_to_end"] for r in rows])
    stages = np.array([[r.get(k, 0.0) for k in STAGES] for r in rows]) * 1e3
    ms = e2e * 1e3
    print(f"end to end: p50 {np.percentile(ms, 50):.2f}, p95 {np.percentile(ms, 95):.2f}, "
          f"p99 {np.percentile(ms, 99):.2f}, max {ms.max():.2f} ms over {n} frames")
    slow = np.argsort(ms)[-max(1, int(round(top * n))):]
    over = (stages[slow] - np.median(stages, axis=0)).mean(axis=0)
    outside = ms - stages.sum(axis=1)
    print(f"slowest {len(slow)} frames: mean {ms[slow].mean():.2f} ms; over each stage's median (ms): "
          + ", ".join(f"{k} {v:+.2f}" for k, v in zip(STAGES, over) if abs(v) >= 0.005)
          + f"; outside the stages {outside[slow].mean() - np.median(outside):+.2f}")
    in_run = [g for g in rec.gc if rec.frame_of(g[0], ends, e2e) >= 0]
    by_gen = {g: [d for _, d, gen in in_run if gen == g] for g in (0, 1, 2)}
    print("garbage collections during the frames: " + ", ".join(
        f"generation {g}: {len(v)} ({1e3 * sum(v):.2f} ms in all, longest {1e3 * max(v, default=0):.2f})"
        for g, v in by_gen.items()))
    hit = np.zeros(n, bool)
    for t, _ in rec.estimates:
        k = rec.frame_of(t, ends, e2e)
        if k >= 0:
            hit[k] = True
    took = [1e3 * d for t, d in rec.estimates if rec.frame_of(t, ends, e2e) >= 0]
    if hit.any():
        print(f"neutral re-estimates: {hit.sum()} frames, each {np.median(took):.3f} ms (median); their "
              f"end to end {np.median(ms[hit]):.2f} ms against {np.median(ms[~hit]):.2f} for the others (medians); "
              f"{np.isin(slow, np.flatnonzero(hit)).sum()} of the slowest {len(slow)}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clip", type=Path, default=next((c for c in DEFAULT_CLIPS if c.exists()), DEFAULT_CLIPS[-1]))
    ap.add_argument("--target", type=Path, default=DATA / "photos" / "astronaut.png")
    ap.add_argument("--frames", type=int, default=600)
    ap.add_argument("--top", type=float, default=0.02, help="the share of the slowest frames looked at")
    args = ap.parse_args()
    rec = Recorder()
    rec.install()
    from streamface.commands.bench import run_bench
    r = run_bench(str(args.clip), args.target, frames=args.frames)
    s = r["stages"]
    print(f"{args.clip}: extract + fit + solve p50 "
          f"{s['extract']['p50_ms'] + s['fit']['p50_ms'] + s['solve']['p50_ms']:.2f} ms "
          f"(extract {s['extract']['p50_ms']:.3f}, fit {s['fit']['p50_ms']:.3f}, solve {s['solve']['p50_ms']:.3f})")
    report(rec, r["frames"], args.top)


if __name__ == "__main__":
    main()
