"""How much a head turn or nod counts as expression: 2-D (thesis §4.3) against 3-D
normalisation (the points taken back into the head's frame by its pose).

    python benchmarks/pose_leak.py [--target PHOTO] [--size 384] [--exact] [--expressions]

A NEUTRAL face (the shaded generic model, or a photo target) is rendered frontal and
then turned, nodded and tilted with the target renderer's own pose (`render.posed`);
each render's points are extracted, and solved against the frontal one as the
neutral with `--pose-normalise 2d` and `3d`. Printed per pose: the mean and the
largest |parameter| of the 22 channels (a perfect normalisation gives 0: the face
never changes its expression). `--exact` takes the points where the renderer draws
the model's feature points instead of extracting them: the normalisation alone,
without the extractor's errors.

`--expressions` measures the other way round, how much an expression counts as head
pose: a still, frontal face is rendered through each of `EXPRESSIONS` (a mouth
opening, a smile, a one-sided smile, raised brows, a frown), its points extracted
(or `--exact`) and its head pose solved against the neutral render's: printed per
expression, the yaw, pitch and roll (degrees) read at its full strength (0 would be
no leak).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from streamface import params as P
from streamface.model.face import load_generic
from streamface.solve.frame import FrameSolver
from streamface.render.target_renderer import TargetRenderer
from streamface.vision.extract import Extractor

#: The renders are orthographic: the pose is solved for a camera this many frame widths of
#: focal length away (far, but not so far that the distance is lost in the solve).
FOCAL_WIDTHS = 5.0
#: Expressions of a still head (channel: value), for `--expressions`.
EXPRESSIONS = {
    "mouth open": {"orbicularis_oris_vertical": 1.0},
    "smile": {"zygomatic_major_r": 1.0, "zygomatic_major_l": 1.0},
    "smile, one side": {"zygomatic_major_l": 1.0},
    "brows raised": {"frontalis_inner_r": 1.0, "frontalis_inner_l": 1.0, "frontalis_major_r": 1.0,
                     "frontalis_major_l": 1.0},
    "frown": {"corrugator_r": 1.0, "corrugator_l": 1.0, "angular_depressor_r": 0.6, "angular_depressor_l": 0.6},
}
POSES = [(0, 0, 0), (10, 0, 0), (-10, 0, 0), (20, 0, 0), (-20, 0, 0), (0, 8, 0), (0, -8, 0),
         (0, 15, 0), (0, -15, 0), (0, 0, 15), (15, 10, 5)]


def points_of(rgb: np.ndarray, ex: Extractor | None = None) -> np.ndarray | None:
    fp = (ex or Extractor(smooth=False)).process(np.ascontiguousarray(rgb[:, :, ::-1]))
    return fp.points if fp.found else None


def turn(synth, ypr, steps: int = 8) -> list:
    """The points of a neutral face turning from frontal to ypr in `steps` frames, as
    on video: the extractor warps each frame upright by the previous one's similarity."""
    ex = Extractor(smooth=False)
    return [points_of(synth.render(P.zeros(), np.r_[np.multiply(ypr, k / steps), 0.0, 0.0, 1.0]), ex)
            for k in range(steps + 1)]


def exact_turn(synth, ypr, steps: int = 8) -> list:
    """As `turn`, the points where the renderer draws the feature points (pixels)."""
    from streamface.render.posed import head_matrix

    model, view = synth.deformer.model, synth.renderer.view
    a = np.asarray(view.affine) if view.affine is not None else \
        np.array([[view.scale, 0, view.ox], [0, -view.scale, view.oy]])
    out = []
    for k in range(steps + 1):
        m = head_matrix(np.r_[np.multiply(ypr, k / steps), 0.0, 0.0, 1.0])
        xy = (model.vertices[model.feature_points] @ m[:3, :3].T + m[:3, 3])[:, :2]
        out.append(xy @ a[:, :2].T + a[:, 2])
    return out


def solved_turn(solver: FrameSolver, frames: list) -> np.ndarray:
    """|params| (22,) at the end of a turn, every frame of it solved in order (the pose
    follows from frame to frame); NaN if the last frame has no face."""
    if solver.head is not None:
        solver.head.estimator.reset()
    r = None
    for pts in frames:
        r = solver.solve(pts) if pts is not None else None
    return np.abs(r.params) if r is not None and frames[-1] is not None else np.full(P.N_CHANNELS, np.nan)


def leak_table(target=None, size: int = 384, poses=POSES, exact: bool = False) -> list[dict]:
    """Per pose (yaw, pitch, roll degrees): mean and max |params| with each normalisation."""
    synth = TargetRenderer((size, size), target, samples=4)
    points_of_turn = exact_turn if exact else turn
    neutral = points_of_turn(synth, (0, 0, 0))[-1]
    if neutral is None:
        raise RuntimeError("no face found in the frontal render")
    generic = load_generic()
    # the renders are orthographic: a camera far away
    solvers = {m: FrameSolver(neutral, generic, "lsq", m, (size, size), focal=FOCAL_WIDTHS * size) for m in ("2d", "3d")}
    rows = []
    for ypr in poses:
        frames = points_of_turn(synth, ypr)
        row = {"pose": ypr}
        for m, s in solvers.items():
            p = solved_turn(s, frames)
            row[m] = (float(p.mean()), float(p.max()))
        rows.append(row)
    return rows


def expression_points(synth, values: dict, exact: bool, steps: int = 8) -> list:
    """The points of a still, frontal face going from neutral to the expression `values`
    (channel: value) in `steps` frames (drawn or extracted, as `exact_turn` / `turn`)."""
    ex = Extractor(smooth=False)
    out = []
    for k in range(steps + 1):
        params = P.from_dict({n: v * k / steps for n, v in values.items()})
        if exact:
            out.append(_drawn_points(synth, synth.deformer.apply(params)))
        else:
            out.append(points_of(synth.render(params, np.r_[0.0, 0.0, 0.0, 0.0, 0.0, 1.0]), ex))
    return out


def _drawn_points(synth, vertices) -> np.ndarray:
    """Where the renderer draws the model's feature points (pixels), of deformed `vertices`."""
    model, view = synth.deformer.model, synth.renderer.view
    a = np.asarray(view.affine) if view.affine is not None else \
        np.array([[view.scale, 0, view.ox], [0, -view.scale, view.oy]])
    return np.asarray(vertices)[model.feature_points, :2] @ a[:, :2].T + a[:, 2]


def expression_pose_table(target=None, size: int = 384, exact: bool = False) -> list[dict]:
    """Per expression: the head pose (yaw, pitch, roll degrees) a still head is read with
    at its full strength, relative to the neutral render's."""
    from streamface.solve.pose import head_tracker
    from streamface.temporal.head_motion import pose6

    synth = TargetRenderer((size, size), target, samples=4)
    neutral = expression_points(synth, {}, exact, steps=0)[0]
    if neutral is None:
        raise RuntimeError("no face found in the frontal render")
    head = head_tracker(neutral, load_generic(), (size, size), focal=FOCAL_WIDTHS * size)
    rows = []
    for name, values in EXPRESSIONS.items():
        head.estimator.reset()
        pose = None
        for pts in expression_points(synth, values, exact):
            pose = head.estimate(pts) if pts is not None else None
        ypr = pose6(pose, head.neutral)[:3] if pose is not None else np.full(3, np.nan)
        rows.append({"expression": name, "ypr": ypr})
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--target", type=Path, help="a photo target (default: the shaded generic model)")
    ap.add_argument("--size", type=int, default=384)
    ap.add_argument("--exact", action="store_true", help="the drawn feature points, not extracted ones")
    ap.add_argument("--expressions", action="store_true", help="expression read as head pose, not the other way")
    a = ap.parse_args(argv)
    target = None
    if a.target:
        from streamface.target import load_target
        target = load_target(a.target)
    if a.expressions:
        print(f"{'expression':>16}  {'yaw':>6} {'pitch':>6} {'roll':>6}  (degrees read on a still head)")
        for r in expression_pose_table(target, a.size, a.exact):
            print(f"{r['expression']:>16}  " + " ".join(f"{v:6.2f}" for v in r["ypr"]))
        return 0
    rows = leak_table(target, a.size, exact=a.exact)
    print(f"{'yaw,pitch,roll':>16}  {'2d mean':>8} {'2d max':>7}  {'3d mean':>8} {'3d max':>7}")
    for r in rows:
        print(f"{str(r['pose']):>16}  {r['2d'][0]:8.3f} {r['2d'][1]:7.3f}  {r['3d'][0]:8.3f} {r['3d'][1]:7.3f}")
    turned = [r for r in rows if r["pose"] != (0, 0, 0)]
    for m in ("2d", "3d"):
        print(f"{m}: mean |param| over the turned poses {np.nanmean([r[m][0] for r in turned]):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
