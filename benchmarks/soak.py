"""Soak run: many frames through the full pipeline into the null sink, watching resident
memory and per-frame latency (issue 7: memory growth under 5% after warm-up, no drift).

    python benchmarks/soak.py [--frames 100000] [--block 5000]

The source is franck.mp4 at 640x360, decoded once and looped (frame times keep
increasing), retargeted onto the astronaut photo at 512x512 without multisampling.
Prints, per block of frames: resident memory (MB) and the per-frame p50/p99 (ms).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from streamface.pipeline.retargeter import Retargeter  # noqa: E402
from streamface.render.target_renderer import TargetRenderer  # noqa: E402
from streamface.target import load_target  # noqa: E402


def rss_mb() -> float:
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * 4096 / 2**20


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=100_000)
    ap.add_argument("--block", type=int, default=5_000)
    ap.add_argument("--loop", type=int, default=480, help="distinct frames decoded and looped")
    args = ap.parse_args(argv)
    cap = cv2.VideoCapture(str(D.clip_path("franck")))
    frames = []
    for _ in range(args.loop):
        ok, f = cap.read()
        if not ok:
            break
        frames.append(cv2.resize(f, (640, 360)))
    rt = Retargeter(TargetRenderer((512, 512), load_target(D.DATA / "photos" / "astronaut.png"), samples=0),
                    calibration_frames=24)
    times = np.empty(args.block)
    print(f"{'frames':>8}{'RSS MB':>9}{'p50 ms':>8}{'p99 ms':>8}")
    first_rss = None
    t_all = time.perf_counter()
    for i in range(args.frames):
        t0 = time.perf_counter()
        rt.push(i, i / 24.0, frames[i % len(frames)])
        times[i % args.block] = time.perf_counter() - t0
        if (i + 1) % args.block == 0:
            rss = rss_mb()
            if first_rss is None:
                first_rss = rss                         # after the first block: warm
            print(f"{i + 1:>8}{rss:>9.1f}{1000 * np.median(times):>8.2f}{1000 * np.percentile(times, 99):>8.2f}",
                  flush=True)
    growth = 100 * (rss_mb() - first_rss) / first_rss
    print(f"resident memory growth after the first block: {growth:+.2f}%; "
          f"{args.frames} frames in {time.perf_counter() - t_all:.0f} s; "
          f"extractor errors {rt.extractor.errors}, frames with a face: see above")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
