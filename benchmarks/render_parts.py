"""What each part of a target's render costs: thread CPU per frame, part by part.

    .venv/bin/python benchmarks/render_parts.py PARAMS.csv [--target PHOTO] [--every 4] [--frames 1200] [--skip 100]

Draws a stored parameter stream (a `streamface solve` / `retarget --params-out` CSV; with
its pose columns, posed) onto a photo target at 512x512 without multisampling, in one
thread and no read-ahead beside it, and times each part of `TargetRenderer.render` by
wrapping it (the deformation, the carried lips and skin, the unfolding, the cavity, the
teeth, the eyeballs, the drawn depth, the shut lids, the posed head, the draw and
readback). Prints per part the p50 / p90 / p99 of its thread CPU time per frame
(microseconds; a part called several times a frame is summed), then the deform's parts
summed and the whole render. Thread CPU leaves out the waits for a core and for the
interpreter's lock (a read-ahead thread's hand-over, docs/speed.md session 12), so two
trees compare on a loaded machine: run it with PYTHONPATH set to each, alternating.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

DATA = Path(__file__).resolve().parents[1] / ".." / "shared" / "data"
#: the parts of the deform stage (`TargetRenderer.render` up to `last_deform_s`)
DEFORM = ("deformer.apply", "lip_carry", "lip_smooth", "mouth_skin", "unfold", "cavity", "teeth",
          "eye_stretch", "depth.skin", "depth.part", "move_part")


class PartTimes:
    """Thread CPU seconds per frame and part, gathered by wrapping a renderer's parts."""

    def __init__(self):
        self.frame = 0
        self.seconds: dict[str, dict[int, float]] = {}

    def wrap(self, obj, attr: str, name: str) -> None:
        """Time obj.attr (a generator's results are drawn inside the timing) as `name`."""
        if obj is None or not hasattr(obj, attr):
            return
        f = getattr(obj, attr)

        def timed(*args, **kwargs):
            c = time.thread_time()
            out = f(*args, **kwargs)
            if hasattr(out, "__next__"):
                out = list(out)
            per = self.seconds.setdefault(name, {})
            per[self.frame] = per.get(self.frame, 0.0) + time.thread_time() - c
            return out
        object.__setattr__(obj, attr, timed)        # (a frozen dataclass's too)

    def install(self, r) -> None:
        """Wrap every timed part of TargetRenderer `r`."""
        self.wrap(r.deformer, "apply", "deformer.apply")
        for name in ("lip_carry", "lip_smooth", "mouth_skin", "unfold"):
            self.wrap(getattr(r, name, None), "apply", name)
        self.wrap(r.cavity, "vertices", "cavity")
        self.wrap(r.teeth, "vertices", "teeth")
        self.wrap(getattr(r, "eye_stretch", None), "parts", "eye_stretch")
        self.wrap(r.depth, "skin", "depth.skin")
        self.wrap(r.depth, "part", "depth.part")
        self.wrap(r.renderer, "move_part", "move_part")
        self.wrap(r.shut_lids, "update", "shut_lids.update")
        self.wrap(r.head, "frame", "head.frame")
        self.wrap(r.renderer, "render", "draw + readback")

    def per_frame(self, names, frames) -> np.ndarray:
        """(len(frames),) microseconds: the parts `names` summed, each frame."""
        return np.array([sum(self.seconds.get(n, {}).get(i, 0.0) for n in names) for i in frames]) * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("params", type=Path, help="a parameter CSV (with pose columns: drawn posed)")
    ap.add_argument("--target", type=Path, default=DATA / "photos" / "astronaut.png")
    ap.add_argument("--every", type=int, default=4, help="draw every Nth frame of the stream")
    ap.add_argument("--frames", type=int, default=1200, help="frames drawn")
    ap.add_argument("--skip", type=int, default=100, help="frames drawn first and not counted")
    args = ap.parse_args()
    import streamface
    from streamface.io.params_csv import read_params_csv
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target
    track = read_params_csv(args.params)
    r = TargetRenderer((512, 512), load_target(args.target), samples=0)
    times = PartTimes()
    times.install(r)
    n = len(track.params)
    whole = []
    for i in range(args.frames):
        k = (i * args.every) % n
        times.frame = i
        c = time.thread_time()
        r.render(track.params[k], None if track.pose is None else track.pose[k])
        whole.append(time.thread_time() - c)
    frames = range(min(args.skip, args.frames - 1), args.frames)
    print(f"{streamface.__file__}: {len(frames)} frames of {args.params} onto {args.target.name}"
          f"{' (posed)' if track.pose is not None else ''}; thread CPU per frame, us")
    print(f"{'part':20s} {'p50':>8s} {'p90':>8s} {'p99':>8s}")
    rows = [(name, times.per_frame([name], frames)) for name in times.seconds]
    rows += [("the deform's parts", times.per_frame(DEFORM, frames)),
             ("the whole render", np.array(whole)[list(frames)] * 1e6)]
    for name, v in rows:
        print(f"{name:20s} " + " ".join(f"{np.percentile(v, q):8.1f}" for q in (50, 90, 99)))


if __name__ == "__main__":
    main()
