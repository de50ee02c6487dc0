"""What decoding beside the extractor costs it: the extractor alone on a clip's frames
(decoded beforehand), with nothing else running, with a thread decoding one frame of
the clip while each frame is extracted (as `io.sources.read_ahead` did), and with
another process doing so; configurations alternate frame by frame, each with its own
`Extractor`. Prints, per configuration, the median and p90 wall time per frame and
the median CPU time of the extracting thread (ms).

    .venv/bin/python benchmarks/read_ahead_interference.py [--clip FILE] [--frames 300]
"""
from __future__ import annotations

import argparse
import multiprocessing as mp
import queue
import sys
import threading
import time
from pathlib import Path

import cv2
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from streamface.vision.extract import Extractor  # noqa: E402

DEFAULT_CLIP = ROOT / "streamface" / "samples" / "grid_bbaf2n.mp4"


class ThreadDecoder:
    """Decodes one frame of `clip` in a thread of this process per `start`."""

    def __init__(self, clip: str):
        self.clip, self.cap = clip, cv2.VideoCapture(clip)
        self.go, self.done = queue.Queue(), queue.Queue()
        threading.Thread(target=self._run, daemon=True).start()

    def _run(self) -> None:
        while self.go.get():
            if not self.cap.read()[0]:                    # round again at the end
                self.cap = cv2.VideoCapture(self.clip)
                self.cap.read()
            self.done.put(1)

    def start(self) -> None:
        self.go.put(1)

    def wait(self) -> None:
        self.done.get()


def _decode_in_process(clip: str, conn) -> None:
    cap = cv2.VideoCapture(clip)
    while conn.recv():
        if not cap.read()[0]:
            cap = cv2.VideoCapture(clip)
            cap.read()
        conn.send(1)


class ProcessDecoder:
    """Decodes one frame of `clip` in another process per `start`."""

    def __init__(self, clip: str):
        self.conn, child = mp.Pipe()
        mp.get_context("fork").Process(target=_decode_in_process, args=(clip, child), daemon=True).start()

    def start(self) -> None:
        self.conn.send(1)

    def wait(self) -> None:
        self.conn.recv()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clip", default=str(DEFAULT_CLIP))
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("--warmup", type=int, default=30)
    a = ap.parse_args()
    cap = cv2.VideoCapture(a.clip)
    frames = [f for ok, f in (cap.read() for _ in range(a.frames + a.warmup)) if ok]
    configs = {"nothing beside it": None, "a decoding thread": ThreadDecoder(a.clip),
               "a decoding process": ProcessDecoder(a.clip)}
    extractors = {name: Extractor() for name in configs}
    wall = {name: [] for name in configs}
    cpu = {name: [] for name in configs}
    for i, frame in enumerate(frames):
        names = list(configs) if i % 2 == 0 else list(configs)[::-1]
        for name in names:
            decoder = configs[name]
            if decoder is not None:
                decoder.start()
            t0, c0 = time.perf_counter(), time.thread_time()
            extractors[name].process(frame, i / 25)
            t1, c1 = time.perf_counter(), time.thread_time()
            if decoder is not None:
                decoder.wait()
            if i >= a.warmup:
                wall[name].append(1000 * (t1 - t0))
                cpu[name].append(1000 * (c1 - c0))
    print(f"{a.clip}: {len(frames) - a.warmup} frames after {a.warmup}, extractor ms per frame")
    for name in configs:
        w = np.array(wall[name])
        print(f"{name:<20} wall p50 {np.median(w):6.2f}  p90 {np.percentile(w, 90):6.2f}   "
              f"CPU p50 {np.median(cpu[name]):6.2f}")


if __name__ == "__main__":
    main()
