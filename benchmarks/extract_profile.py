"""Where the extract, fit and solve stages spend a frame: a per-part table.

    .venv/bin/python benchmarks/extract_profile.py [--clip FILE] [--frames 300] [--warmup 40] [--clock wall|cpu]

Runs the solve path (`Retargeter` without a renderer, as `streamface solve` does) on
a clip and times each part of the extractor and of the frame solver per frame, by
wrapping the functions named in `PARTS` with timers (each wrapper costs about a
microsecond a call). Prints, per part, its calls per frame and the median and mean
of its time per frame (microseconds, inclusive of the parts under it, which are
indented); "(rest)" rows are the stage's time outside the parts listed. The stage
totals are measured again without the wrappers (the first rows), alternating frame
by frame with the wrapped run's, so the wrappers' own cost shows. Default clip: the
bench's 640x360 franck (`/tmp/lead/franck640.avi` if present, else the shared
franck.mp4). --clock cpu times the thread's CPU time instead of the wall clock's
(the parts' figures then leave out the time the thread waited for a core: on a
machine shared with other jobs they say more).
"""
from __future__ import annotations

import argparse
import time
from collections import defaultdict
from pathlib import Path

import cv2
import numpy as np

from streamface.io.sources import open_source
from streamface.pipeline.retargeter import Retargeter, Smoothing
from streamface.solve import frame as solve_frame
from streamface.solve import pose as solve_pose
from streamface.solve import solvers
from streamface.model import fitting
from streamface.temporal import one_euro
from streamface.vision import brow_tracking, extract, eyes, mouth, parts

DATA = Path(__file__).resolve().parents[1] / ".." / "shared" / "data"
DEFAULT_CLIPS = (Path("/tmp/lead/franck640.avi"), DATA / "clips" / "franck.mp4")


class _TimedCv2:
    """cv2 for one module, with the named functions timed as one part."""

    def __init__(self, names: tuple[str, ...], timer):
        self._timed = {n: timer(getattr(cv2, n)) for n in names}

    def __getattr__(self, name):
        return self._timed.get(name) or getattr(cv2, name)


#: (depth, label, owner, attribute): the parts timed, in the table's order; an owner is a
#: module or class, or ("cv2", module, names) for that module's cv2 calls.
PARTS = [
    (0, "extract", extract.Extractor, "process"),
    (1, "prefilter (large faces: two resizes)", extract, "prefiltered"),
    (1, "patch warp, grey, Lab (cv2)", ("cv2", extract, ("warpAffine", "cvtColor")), None),
    (1, "expected windows", extract.Extractor, "_expected"),
    (1, "eye finders (2)", eyes, "find_eye"),
    (1, "brow finders (2)", parts, "find_brow"),
    (1, "nostrils", parts, "find_nostrils"),
    (1, "mouth", mouth, "find_mouth"),
    (2, "lip colour blob", mouth, "_lip_blob"),
    (2, "dark line", mouth, "_dark_line"),
    (2, "inner lips", mouth, "_inner_lips"),
    (2, "corner wedges", mouth, "corner_wedge"),
    (2, "lower lip edge", mouth, "lip_edge"),
    (1, "rigid refit", extract.Extractor, "_refit"),
    (1, "brow tracker", extract.Extractor, "_track_brows"),
    (1, "lid windows (both eyes)", eyes.EyeOpenness, "place_lids"),
    (2, "window warp + grey (cv2)", ("cv2", eyes, ("warpAffine", "cvtColor")), None),
    (2, "speck clearing", eyes, "without_specks"),
    (2, "eye_opening kernel", eyes, "eye_opening"),
    (1, "point filter (One Euro)", one_euro.OneEuro, "__call__"),
    (1, "lids over steady width", extract.Extractor, "_steady_lids"),
    (0, "solve (fit, pose, solve)", solve_frame.FrameSolver, "solve"),
    (1, "normalise (head pose, unrotate)", solve_frame.FrameSolver, "_normalised"),
    (2, "head pose estimate", solve_pose.HeadTracker, "estimate"),
    (1, "missing parts", solve_frame.FrameSolver, "missing_parts"),
    (1, "expression fit", fitting.ExpressionFitter, "fit"),
    (1, "expression fit, the rows read", fitting.ExpressionFitter, "fit_rows"),
    (1, "mouth model", solve_frame, "mouth_model"),
    (1, "muscle solve", solvers.MuscleSolver, "solve"),
    (1, "expression offsets", solve_frame.FrameSolver, "_expression_offsets"),
]


#: the clock of the part timers (`main` sets it from --clock)
CLOCK = {"wall": time.perf_counter, "cpu": time.thread_time}
_clock = time.perf_counter


class Profile:
    """Timers wrapped around `PARTS`; per frame, each part's time and calls."""

    def __init__(self):
        self.frame = defaultdict(float)
        self.calls = defaultdict(int)
        self.rows: list[tuple[dict, dict]] = []
        self._saved = []

    def timer(self, label, fn):
        frame, calls, clock = self.frame, self.calls, _clock

        def timed(*args, **kwargs):
            t0 = clock()
            try:
                return fn(*args, **kwargs)
            finally:
                frame[label] += clock() - t0
                calls[label] += 1
        return timed

    def install(self):
        for _, label, owner, attr in PARTS:
            if isinstance(owner, tuple):
                _, module, names = owner
                self._saved.append((module, "cv2", module.cv2))
                module.cv2 = _TimedCv2(names, lambda fn, label=label: self.timer(label, fn))
                continue
            if not hasattr(owner, attr):
                continue                       # (an older tree without this part: its row reads 0)
            fn = owner.__dict__[attr] if isinstance(owner, type) else getattr(owner, attr)
            self._saved.append((owner, attr, fn))
            setattr(owner, attr, self.timer(label, fn))

    def uninstall(self):
        for owner, attr, fn in reversed(self._saved):
            setattr(owner, attr, fn)
        self._saved = []

    def end_frame(self):
        self.rows.append((dict(self.frame), dict(self.calls)))
        self.frame.clear()
        self.calls.clear()


def _stage_times(rt: Retargeter, f) -> tuple[float, float]:
    """(extract s, solve s: its fit, pose and solve; NaN while calibrating) of frame `f`
    pushed through `rt`, by the clock of the part timers."""
    spent = {}
    saved = []
    for owner, attr in ((rt.extractor, "process"), (rt.solver, "solve")):
        if owner is None:
            continue
        fn = getattr(owner, attr)

        def timed(*args, fn=fn, attr=attr, **kwargs):
            t0 = _clock()
            try:
                return fn(*args, **kwargs)
            finally:
                spent[attr] = spent.get(attr, 0.0) + _clock() - t0
        saved.append((owner, attr))
        setattr(owner, attr, timed)
    try:
        rt.push(f.index, f.time_s, f.image)
    finally:
        for owner, attr in saved:
            del owner.__dict__[attr]           # back to the class's method
    return spent.get("process", np.nan), spent.get("solve", np.nan)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--clip", type=Path, default=None)
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("--warmup", type=int, default=40)
    ap.add_argument("--clock", choices=tuple(CLOCK), default="wall")
    a = ap.parse_args(argv)
    global _clock
    _clock = CLOCK[a.clock]
    clip = a.clip or next((c for c in DEFAULT_CLIPS if c.exists()), None)
    if clip is None or not clip.exists():
        raise SystemExit(f"extract_profile: no clip ({clip or DEFAULT_CLIPS[-1]} not found)")
    plain, wrapped = (Retargeter(None, "lsq", Smoothing(None, None, None), None, 25) for _ in range(2))
    prof = Profile()
    totals = {"plain": [], "wrapped": []}

    with open_source(str(clip)) as src:
        for i, f in enumerate(src):
            if i >= a.warmup + a.frames:
                break
            order = (("plain", plain), ("wrapped", wrapped)) if i % 2 else (("wrapped", wrapped), ("plain", plain))
            for name, rt in order:
                if name == "wrapped":
                    prof.install()
                    t = _stage_times(rt, f)
                    prof.uninstall()
                    if i >= a.warmup:
                        prof.end_frame()
                    else:
                        prof.frame.clear()
                        prof.calls.clear()
                else:
                    t = _stage_times(rt, f)
                if i >= a.warmup:
                    totals[name].append(t)
    _print(clip, prof, totals)


def _print(clip, prof: Profile, totals: dict) -> None:
    print(f"{clip}: {len(prof.rows)} frames after the warm-up; microseconds per frame")
    print(f"{'part':<46}{'calls':>6}{'p50':>8}{'mean':>8}")
    print("-" * 68)
    for name in ("plain", "wrapped"):
        t = np.array(totals[name]) * 1e6
        for k, stage in enumerate(("extract (Extractor.process)", "solve (FrameSolver.solve)")):
            col = t[:, k][np.isfinite(t[:, k])]
            print(f"{stage + ', ' + name:<46}{'':>6}{np.median(col):>8.0f}{col.mean():>8.0f}")
    print("-" * 68)
    _rows(prof, 0, len(PARTS), 0)


def _rows(prof: Profile, lo: int, hi: int, depth: int) -> None:
    """The table's rows of PARTS[lo:hi] at `depth`, each followed by its own parts and,
    if it has any, their "(rest)"."""
    j = lo
    while j < hi:
        label = PARTS[j][1]
        end = j + 1
        while end < hi and PARTS[end][0] > depth:
            end += 1
        _row(prof, depth, label, [prof_row[0].get(label, 0.0) for prof_row in prof.rows],
             np.mean([r[1].get(label, 0) for r in prof.rows]))
        if end > j + 1:
            _rows(prof, j + 1, end, depth + 1)
            kids = [PARTS[k][1] for k in range(j + 1, end) if PARTS[k][0] == depth + 1]
            _row(prof, depth + 1, "(rest)", [r[0].get(label, 0.0) - sum(r[0].get(k, 0.0) for k in kids)
                                             for r in prof.rows], None)
        j = end


def _row(prof, depth, label, seconds, calls) -> None:
    us = np.array(seconds) * 1e6
    c = "" if calls is None else f"{calls:.1f}"
    print(f"{'  ' * depth + label:<46}{c:>6}{np.median(us):>8.0f}{us.mean():>8.0f}")


if __name__ == "__main__":
    main()
