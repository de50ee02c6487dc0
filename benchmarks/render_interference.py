"""What a render between frames costs the next frame's extraction: the extractor (in a
`Retargeter` without a renderer, as `streamface solve` runs it) on a clip, with, between
its frames, nothing, a render of the last frame's parameters onto a target (as the bench
draws it), or a sweep through N MB of memory; the three in alternating blocks of
frames, so the machine's load drifts over all of them alike. Prints, per configuration,
the median and p90 CPU time (`time.thread_time`) of `Extractor.process` per frame and,
for the render, its own median wall time (ms).

    .venv/bin/python benchmarks/render_interference.py [--clip FILE] [--target PHOTO] [--frames 600] [--block 20] [--sweep-mb 4]

A render leaving the extractor slower than nothing while the sweep does the same says
the render's memory traffic (its buffers, the readback) evicts what the extractor keeps
in the caches (docs/speed.md, sessions 9 and 10).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))
import shared_data as D  # noqa: E402
from streamface.io.sources import open_source  # noqa: E402
from streamface.pipeline.loop import cv2_threads  # noqa: E402
from streamface.pipeline.retargeter import Retargeter, Smoothing  # noqa: E402

DATA = D.DATA
DEFAULT_CLIPS = (Path("/tmp/lead/franck640.avi"), DATA / "clips" / "franck.mp4")
MODES = ("nothing", "render", "sweep")


def _timed_extractor(rt: Retargeter) -> dict:
    """Wrap `rt`'s extractor so each call's thread CPU time lands in the returned dict's "s"."""
    ex, last = rt.extractor, {}
    process = ex.process

    def timed(*args, **kwargs):
        t0 = time.thread_time()
        try:
            return process(*args, **kwargs)
        finally:
            last["s"] = time.thread_time() - t0
    ex.process = timed
    return last


def run(clip: Path, target: Path, frames: int, block: int, sweep_mb: float, warmup: int = 60) -> dict:
    """{mode: (extract CPU s per frame list, render wall s list)} over `frames` frames after `warmup`."""
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    renderer = TargetRenderer(None, load_target(target), samples=0)
    rt = Retargeter(None, "lsq", Smoothing(), None, 25)
    last = _timed_extractor(rt)
    junk = np.zeros(int(sweep_mb * (1 << 20)), np.uint8)
    out = {m: ([], []) for m in MODES}
    with cv2_threads(1), open_source(str(clip)) as src:
        for i, f in enumerate(src):
            if i >= warmup + frames:
                break
            mode = MODES[(i // block) % len(MODES)]
            rt.push(f.index, f.time_s, f.image)
            if i >= warmup:
                out[mode][0].append(last["s"])
            if mode == "render" and rt.solver is not None:
                t0 = time.perf_counter()
                renderer.render(rt._last, None)
                out[mode][1].append(time.perf_counter() - t0)
            elif mode == "sweep":
                junk += 1
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--clip", type=Path, default=None)
    ap.add_argument("--target", type=Path, default=DATA / "photos" / "astronaut.png")
    ap.add_argument("--frames", type=int, default=600)
    ap.add_argument("--block", type=int, default=20)
    ap.add_argument("--sweep-mb", type=float, default=4.0)
    a = ap.parse_args(argv)
    clip = a.clip or next((c for c in DEFAULT_CLIPS if c.exists()), None)
    if clip is None or not clip.exists() or not a.target.exists():
        raise SystemExit(f"render_interference: clip or target not found ({clip or DEFAULT_CLIPS[-1]}, {a.target})")
    out = run(clip, a.target, a.frames, a.block, a.sweep_mb)
    print(f"{clip}: {a.frames} frames after 60, blocks of {a.block}; extract CPU per frame (ms)")
    base = np.median(out["nothing"][0])
    for mode in MODES:
        x, r = (np.asarray(v) * 1e3 for v in out[mode])
        label = f"sweep {a.sweep_mb:g} MB" if mode == "sweep" else mode
        extra = f"  (render wall p50 {np.median(r):.2f})" if r.size else ""
        print(f"{label:14s} p50 {np.median(x):.3f}  p90 {np.percentile(x, 90):.3f}  "
              f"p50 / nothing's {np.median(x) / (base * 1e3):.3f}{extra}")


if __name__ == "__main__":
    main()
