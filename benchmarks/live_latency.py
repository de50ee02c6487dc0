"""Live latency: from a frame's arrival to its rendered output (issue 5 target: p99 under
15 ms), with a 640x360 file paced at its own frame rate standing in for a camera.

    python benchmarks/live_latency.py [--seconds 20] [--warmup 3] [--side-by-side]

No window: the output is rendered (textured, onto the astronaut photo) and dropped.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from streamface.commands.live import run_live  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--warmup", type=float, default=3.0)
    ap.add_argument("--side-by-side", action="store_true")
    args = ap.parse_args(argv)
    if not D.available():
        print(f"shared data not found at {D.DATA}")
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        clip = D.write_resized_clip("franck", Path(tmp) / "franck_640x360.mp4", (640, 360),
                                    int((args.seconds + args.warmup + 1) * 24))
        for msaa in (0, 4):
            r = run_live(str(clip), D.DATA / "photos" / "astronaut.png", size=(512, 512), msaa=msaa,
                         side_by_side=args.side_by_side, window=False, warmup_s=args.warmup,
                         max_seconds=args.seconds + args.warmup)
            print(f"msaa {msaa}: {r['measured']} frames measured after {args.warmup:g} s warm-up, "
                  f"{r['dropped']} dropped; latency p50 {r['latency_p50_ms']:.1f} ms, p95 {r['latency_p95_ms']:.1f} ms, "
                  f"p99 {r['latency_p99_ms']:.1f} ms, max {r['latency_max_ms']:.1f} ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
