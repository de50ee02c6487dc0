"""File-to-file retargeting speed (issue 5 target: >= 100 frames per second, 640x360 in,
512x512 textured out, everything included but the encoder).

    python benchmarks/retarget_speed.py [--frames 600]

Writes a 640x360 copy of the first frames of franck.mp4 to a temporary folder,
retargets it onto the astronaut photo into the null sink (decoding, extraction,
solving, smoothing, deformation and rendering with readback all included) with and
without multisampling, and prints the overall rate and the per-stage medians.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from streamface.commands.retarget import run_retarget  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=600)
    args = ap.parse_args(argv)
    if not D.available():
        print(f"shared data not found at {D.DATA}")
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        clip = D.write_resized_clip("franck", Path(tmp) / "franck_640x360.mp4", (640, 360), args.frames)
        photo = D.DATA / "photos" / "astronaut.png"
        print(f"{'msaa':<6}{'frames':>8}{'fps':>8}  per-stage medians (ms)")
        for msaa in (0, 4):
            r = run_retarget(str(clip), "null", photo, size=(512, 512), msaa=msaa, progress=False)
            stages = "  ".join(f"{k} {v:.2f}" for k, v in r["timings_ms"].items())
            print(f"{msaa:<6}{r['frames']:>8}{r['frames'] / r['wall_s']:>8.1f}  {stages}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
