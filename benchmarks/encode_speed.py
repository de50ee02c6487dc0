"""Video encoding speed (issue 13: encoding must not become the slow stage at 640x360
and 512x512).

    python benchmarks/encode_speed.py [--frames 300]

1. The encoder alone: textured astronaut frames (an expression stream) written with
   the writer thread off, so each write is the whole cost of one frame (RGB -> YUV,
   encoding, muxing): median and p95 ms per frame, per codec and size.
2. In the pipeline: `run_retarget` of a clip (the first frames of franck.mp4 at
   640x360 when ../shared/data is there, else the shipped sample clip) onto the
   astronaut, into null, .mp4 and .webm: the overall frames per second and the
   median of the `encode` stage (what the frame loop waits for: handing the frame
   to the writer thread); each configuration runs `--repeats` times, interleaved,
   and the fastest run is kept (on a shared machine the others show its load).
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from streamface import expressions as E  # noqa: E402
from streamface.io.video import VideoWriter  # noqa: E402
from streamface.commands.retarget import run_retarget  # noqa: E402
from streamface.samples import CLIP, PHOTO  # noqa: E402
from streamface.render.target_renderer import TargetRenderer  # noqa: E402
from streamface.target import load_target  # noqa: E402

SIZES = ((640, 360), (512, 512))
ENDINGS = (".mp4", ".webm")


def encoder_alone(tmp: Path, n: int) -> None:
    target = load_target(PHOTO)
    names = ["neutral", "happiness", "surprise", "mouth_open", "blink"]
    print(f"{'encoder alone':<16}{'size':>10}{'p50 ms':>9}{'p95 ms':>9}{'kB/frame':>10}")
    for size in SIZES:
        synth = TargetRenderer(size, target, samples=0, framing="face")
        frames = [synth.render(E.interpolate(E.preset(names[k // 30 % 5]), E.preset(names[(k // 30 + 1) % 5]),
                                             (k % 30) / 30)).copy() for k in range(n)]
        for ending in ENDINGS:
            path = tmp / f"enc{ending}"
            times = []
            with VideoWriter(path, *size, 25.0, threaded=False) as w:
                for f in frames:
                    t0 = time.perf_counter()
                    w.write(f)
                    times.append(time.perf_counter() - t0)
            ms = np.array(times) * 1000
            print(f"{ending:<16}{size[0]:>6}x{size[1]:<3}{np.median(ms):>9.2f}{np.percentile(ms, 95):>9.2f}"
                  f"{path.stat().st_size / 1024 / n:>10.1f}")


def in_pipeline(tmp: Path, n: int, repeats: int) -> None:
    if D.available():
        clip = D.write_resized_clip("franck", tmp / "franck_640x360.mp4", (640, 360), n)
    else:
        clip = CLIP
    print(f"\nin the pipeline: {clip.name} onto the astronaut, no multisampling; "
          f"best of {repeats} interleaved runs (the least disturbed by other load)")
    print(f"{'out':<8}{'size':>10}{'frames':>8}{'fps':>8}{'encode p50 ms':>15}{'render p50 ms':>15}")
    for size in SIZES:
        best: dict[str, dict] = {}
        for _ in range(repeats):
            for out in ("null", *ENDINGS):
                dest = out if out == "null" else str(tmp / f"out{out}")
                r = run_retarget(str(clip), dest, PHOTO, size=size, msaa=0, progress=False)
                r["fps"] = r["frames"] / r["wall_s"]
                if out not in best or r["fps"] > best[out]["fps"]:
                    best[out] = r
        for out, r in best.items():
            t = r["timings_ms"]
            print(f"{out:<8}{size[0]:>6}x{size[1]:<3}{r['frames']:>8}{r['fps']:>8.1f}"
                  f"{t.get('encode', 0):>15.3f}{t.get('render', 0) + t.get('readback', 0):>15.2f}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("--repeats", type=int, default=3, help="pipeline runs per configuration (best kept)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        encoder_alone(Path(tmp), args.frames)
        in_pipeline(Path(tmp), args.frames, args.repeats)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
