"""What the observer reads of a commanded head pose: the render's own pose gain and crosstalk.

    .venv/bin/python benchmarks/pose_sweep.py render --target PHOTO OUT.mp4 [--pitch-relief K]
    $(../shared/tools/observer-venv.sh)/bin/python benchmarks/pose_sweep.py observe OUT.mp4

`render` draws a NEUTRAL photo target (no expression) through `SCHEDULE`: a still
second (the observer's calibration), then pure turns, pure nods and pure tilts, each
a slow sine; `--pitch-relief` sets `render.posed.head_matrix`'s pitch_relief (default:
the renderer's own). `observe` (in the observer's venv: MediaPipe) reads the video's
head rotation as `../shared/tools/fidelity.py` does (Umeyama on its rigid points, away
from the first second) and regresses each observed angle on the three commanded
ones: per degree commanded, the degrees read (the diagonal is the render's gain, the
rest its crosstalk; a faithful render gives the identity).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

FPS = 25
#: (angle index, amplitude degrees, frames) of each sweep after the still second.
SWEEPS = ((0, 20.0, 100), (1, 15.0, 100), (2, 20.0, 100))
def schedule() -> np.ndarray:
    """(n_frames, 3) commanded yaw, pitch, roll, degrees."""
    rows = [np.zeros((FPS, 3))]
    for j, amp, n in SWEEPS:
        s = np.zeros((n, 3))
        s[:, j] = amp * np.sin(2 * np.pi * np.arange(n) / n)
        rows.append(s)
    return np.vstack(rows)


def render(args) -> int:
    """Write the sweep video of a neutral target."""
    import cv2

    import streamface.render.posed as posed
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    if args.pitch_relief is not None:
        plain = posed.head_matrix
        posed.head_matrix = lambda *a, **kw: plain(*a, **{**kw, "pitch_relief": args.pitch_relief})
    synth = TargetRenderer(None, load_target(args.target), samples=4)
    w, h = synth.size
    out = cv2.VideoWriter(args.video, cv2.VideoWriter_fourcc(*"mp4v"), FPS, (w, h))
    for ypr in schedule():
        out.write(cv2.cvtColor(synth.render(np.zeros(22), np.r_[ypr, 0.0, 0.0, 1.0])[..., :3], cv2.COLOR_RGB2BGR))
    out.release()
    print(f"wrote {args.video}")
    return 0


def observe(args) -> int:
    """Print the observer's angles regressed on the commanded ones."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1].parent / "shared" / "tools"))
    import fidelity as observer

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from observer_angles import observer_angles

    rows, _ = observer.track(args.video)
    seen = observer_angles(rows, FPS)
    cmd = schedule()[:len(seen)]
    ok = np.isfinite(seen).all(1)
    coef, *_ = np.linalg.lstsq(np.c_[cmd[ok], np.ones(ok.sum())], seen[ok], rcond=None)
    print(f"{args.video}: {ok.sum()} of {len(seen)} frames seen; observed (rows) per commanded degree (columns)")
    print(f"{'':8s} {'yaw':>7s} {'pitch':>7s} {'roll':>7s}")
    for j, name in enumerate(("yaw", "pitch", "roll")):
        print(f"{name:8s} " + " ".join(f"{coef[i, j]:7.3f}" for i in range(3)))
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="mode", required=True)
    r = sub.add_parser("render", help="write the sweep video of a neutral photo target")
    r.add_argument("video")
    r.add_argument("--target", required=True, help="a target photo")
    r.add_argument("--pitch-relief", type=float, default=None, help="head_matrix's pitch_relief")
    o = sub.add_parser("observe", help="the observer's reading of a sweep video (observer venv)")
    o.add_argument("video")
    a = ap.parse_args(argv)
    return render(a) if a.mode == "render" else observe(a)


if __name__ == "__main__":
    sys.exit(main())
