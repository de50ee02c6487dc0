"""Where the solve loses the expression, per measure: a fidelity run's points replayed.

    python benchmarks/solver_stages.py --work DIR [--clips franck,cap12_edit] [--methods lsq,lsq-anchored,thesis]
                                       [--replay-method lsq] [--rest-gate on|off] [--brow-neutral held|followed]
                                       [--scale pose-mouth|pose|eyes] [--far-brow-nod DEPTH] [--brow-pitch-s S]
                                       [--hold-frames N] [--rest-blocks N]

Reads what `benchmarks/fidelity.py --work DIR` left there: each clip's extracted
points (`CLIP.npz`) and the observer's own series of the source
(`CLIP.observer-series.npz`). The points are fed through the retargeter's solve path
(`Retargeter` with a stand-in for the extractor, no rendering: the same calibration,
adaptive neutral, head pose and normalisation as a real run), and three series are
scored against the observer's, r / slope on its measures:

* solver input: the normalised points the solver is given (pose undone, the
  neutral's drift corrected), i.e. what the extraction and calibration deliver;
* re-projection, per method: the personal model's feature points deformed by the
  solved parameters (without the rest gate), and of the Retargeter's own solve (with
  it with --rest-gate on: the fidelity benchmark's stage b*, which this reproduces);
* the reference's points, 3-D normalised with our own pose (the ceiling of this
  normalisation: what a perfect extractor would give).

Then each re-projection against the solver input itself (the solve's own loss: the
fidelity benchmark's stage b compares with the extracted points normalised in 2-D,
which keep the nod the solver's input has had taken out), what each re-projection
leaves of the input per measure (its sd, its share of the input's variance and its r
with the observer beyond the re-projection: noise, or a motion the channels cannot
make; `residual_row`), and the rest frames'
table (`fidelity.py`'s: the reference's rest frames, the share where a mouth or brow
channel is above 0.3) for the parameters the replay delivered (`--replay-method`,
after gain and smoothing, what the target is drawn with) and each method's own
solve, with the channels most often the strongest there.

Without the rendering a clip takes seconds to a minute (franck: 4800 frames).
"""
from __future__ import annotations

import argparse
import sys
from contextlib import contextmanager
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from fidelity_stages import NOT_EYES, reference_measures, rest_frames  # noqa: E402  (benchmarks/)
from streamface import params as P  # noqa: E402
from streamface.model.deform import Deformer  # noqa: E402
from streamface.pipeline.retargeter import Retargeter  # noqa: E402
from streamface.solve.frame import FrameSolver  # noqa: E402
from streamface.solve.head_size import SCALE, SCALES  # noqa: E402
from streamface.points import POINT_NAMES, FacePoints, eye_aspect_ratio  # noqa: E402
from streamface.solve.measures import MEASURES, agreement, expression_measures  # noqa: E402
from streamface.solve.normalize import DegenerateFrame, mouth_model, normalize_points  # noqa: E402
from streamface.solve.unrotate import unrotate  # noqa: E402
from streamface.temporal.calibrate import HELD_PARTS  # noqa: E402
from streamface.solve.solvers import MuscleSolver  # noqa: E402

FIVE = ("mouth_open", "mouth_width", "corner_lift", "brow_r", "brow_l")
FILE_CALIBRATION_S = 10.0


class StoredPoints:
    """Stands in for the extractor: a clip's stored points, frame by frame."""

    def __init__(self, points: np.ndarray):
        self.points, self.i, self.last_acquire_s = points, 0, 0.0

    def process(self, image, time_s):
        """The next frame's FacePoints (image and time are not used)."""
        p = self.points[self.i]
        self.i += 1
        if not np.isfinite(p).any():
            return FacePoints.missing()
        return FacePoints(p.copy(), np.ones(len(p)), True, eye_aspect_ratio(p))


@contextmanager
def recording(log: list):
    """While inside: every FrameSolver.solve appends (solver input (26, 2), head
    rotation (3, 3)) to `log`, None for a frame it could not normalise; the input is
    the normalised points the fitter is given (the neutral's shift applied, missing
    parts held at neutral)."""
    solve = FrameSolver.solve

    def logged(self, points, pose_points=None, correct=None, time_s=None):
        self._kept = None

        def corrected(q):                 # the adaptive neutral's shift in the head's frame
            self._kept = q if correct is None else correct(q)
            return self._kept

        r = solve(self, points, pose_points, corrected, time_s)
        pose = self.last_pose
        log.append(None if self._kept is None else
                   (self._kept.copy(), pose.seen.rotation.copy() if pose is not None else np.eye(3)))
        return r

    FrameSolver.solve = logged
    try:
        yield
    finally:
        FrameSolver.solve = solve


def replay(clip: str, work: Path, method: str = "lsq", rest_gate: bool = False,
           neutral_held: tuple[str, ...] = HELD_PARTS, scale: str = SCALE,
           far_brow_nod: float | None = None, hold_frames: int | None = None,
           brow_pitch_s: float | None = None) -> dict:
    """The clip's stored points through the solve path (the Retargeter solving by
    `method`): (K, 26, 2) solver inputs (NaN where not solved), (K, 3, 3) head
    rotations, (K, 22) the parameters delivered (gain, smoothing, lids: what the target
    is drawn with), (K, 22) the Retargeter's own solve (`FrameResult.solved`: after the
    rest gate, before gain and smoothing) and the FrameSolver. neutral_held: the parts
    whose adaptive neutral stays the first estimate (`Retargeter(neutral_held=...)`);
    scale: `Retargeter(scale=...)` (`solve.head_size.SCALES`);
    far_brow_nod: `Retargeter(far_brow_nod=...)` (None: its default); brow_pitch_s: likewise;
    hold_frames: the frames an estimate must rest on for them to be held
    (`NeutralCalibration.hold_frames`; None: `HOLD_FRAMES`)."""
    z = np.load(work / f"{clip}.npz")
    pts, fps = z["points"], float(z["fps"])
    cap = cv2.VideoCapture(str(D.clip_path(clip)))
    ok, frame = cap.read()
    cap.release()
    image = np.zeros_like(frame)
    rt = Retargeter(None, method=method, calibration_frames=max(1, round(FILE_CALIBRATION_S * fps)),
                    rest_gate=rest_gate, neutral_held=neutral_held, scale=scale, far_brow_nod=far_brow_nod,
                    brow_pitch_s=brow_pitch_s)
    if hold_frames is not None:
        rt.calibration.hold_frames = int(hold_frames)
    rt.extractor = StoredPoints(pts)
    log, solved, delivered = [], [], np.full((len(pts), P.N_CHANNELS), np.nan)
    raw = delivered.copy()

    def keep(results):
        for r in results:
            delivered[r.index] = r.params
            if r.solved is not None:
                raw[r.index] = r.solved
        return [r.index for r in results if r.solved is not None]

    with recording(log):
        for i in range(len(pts)):
            solved += keep(rt.push(i, i / fps, image))
        solved += keep(rt.flush())
    q = np.full(pts.shape, np.nan)
    rot = np.tile(np.eye(3), (len(pts), 1, 1))
    if len(log) != len(solved):
        raise RuntimeError(f"{len(log)} solves logged for {len(solved)} solved frames")
    for i, entry in zip(solved, log):
        if entry is not None:
            q[i], rot[i] = entry
    return {"q": q, "rotation": rot, "params": delivered, "raw": raw, "solver": rt.solver}


def reproject(res: dict, params: np.ndarray) -> np.ndarray:
    """(K, 26, 2) the personal model's feature points deformed by `params` (K, 22)."""
    fs = res["solver"]
    deformer, out = Deformer(fs.neutral), np.full(res["q"].shape, np.nan)
    for i, p in enumerate(params):
        if np.isfinite(p).all():
            out[i] = deformer.apply(p)[fs.neutral.feature_points, :2]
    return out


def solve_all(res: dict, method: str) -> tuple[np.ndarray, np.ndarray]:
    """(K, 26, 2) re-projection of each solved frame's parameters by `method`, and
    those parameters (K, 22) (NaN where not solved)."""
    fs = res["solver"]
    solver = MuscleSolver(fs.neutral)
    verts = np.empty_like(fs.neutral.vertices)
    params = np.full((len(res["q"]), P.N_CHANNELS), np.nan)
    for i, q in enumerate(res["q"]):
        if np.isfinite(q).all():
            fs.fitter.fit(q, out=verts)
            params[i] = solver.solve(verts, method, mouth_model(fs.neutral_points, q)).params   # §4.2's choice, as FrameSolver
    return reproject(res, params), params


def rest_row(clip: str, label: str, rest: np.ndarray, params: np.ndarray) -> str:
    """A row of the rest frames' table: how many, the share read as an expression (a
    mouth or brow channel above 0.3, as `fidelity.py` counts), the strongest such
    channel's median and the three channels most often the strongest there."""
    at_rest = params[rest & np.isfinite(params).all(axis=1)][:, NOT_EYES]
    if not len(at_rest):
        return f"| {clip} | {label} | 0 | | | |"
    largest = np.abs(at_rest).max(axis=1)
    names, counts = np.unique(np.array(P.CHANNELS)[NOT_EYES][np.abs(at_rest).argmax(axis=1)[largest > 0.3]],
                              return_counts=True)
    top = ", ".join(f"{n} {c / len(at_rest):.0%}" for c, n in sorted(zip(counts, names), reverse=True)[:3])
    return (f"| {clip} | {label} | {len(at_rest)} | {(largest > 0.3).mean():.1%} | {np.median(largest):.2f} "
            f"| {top} |")


def rest_block_rows(clip: str, rest: np.ndarray, params: np.ndarray, block: int) -> list[str]:
    """The rest frames' table per block of `block` frames (blocks with fewer than 5 rest
    frames left out): the share read as an expression and the three channels most often
    above 0.3 there, each with that share and its median at those rest frames."""
    names, rows = np.array(P.CHANNELS)[NOT_EYES], []
    ok = rest & np.isfinite(params).all(axis=1)
    for start in range(0, len(params), block):
        at_rest = params[start:start + block][ok[start:start + block]][:, NOT_EYES]
        if len(at_rest) < 5:
            continue
        above = (np.abs(at_rest) > 0.3).mean(axis=0)
        top = ", ".join(f"{names[j]} {above[j]:.0%} ({np.median(at_rest[:, j]):+.2f})"
                        for j in np.argsort(-above)[:3] if above[j] > 0)
        rows.append(f"| {clip} | {start}-{start + block - 1} | {len(at_rest)} | "
                    f"{(np.abs(at_rest).max(axis=1) > 0.3).mean():.0%} | {top} |")
    return rows


def reference_3d(clip: str, res: dict) -> np.ndarray:
    """The reference's points normalised and un-rotated by our pose (K, 26, 2)."""
    ref = D.reference_points(D.reference(clip), POINT_NAMES)[:len(res["q"])].astype(float)
    fs, out = res["solver"], np.full(res["q"].shape, np.nan)
    depth = getattr(fs, "_depth", None)
    for i, p in enumerate(ref):
        try:
            q = normalize_points(p)
        except DegenerateFrame:
            continue
        out[i] = unrotate(q, res["rotation"][i], depth) if depth is not None and fs.normalise == "3d" else q
    return out


def row(clip: str, label: str, seen: np.ndarray, q: np.ndarray) -> str:
    """A table row: r / slope of each of the five measures, then their mean r."""
    a = agreement(seen, expression_measures(q))
    cells = [f"{a[m]['r']:.2f} / {a[m]['slope']:.2f}" for m in FIVE]
    return f"| {clip} | {label} | " + " | ".join(cells) + f" | {np.nanmean([a[m]['r'] for m in FIVE]):.2f} |"


def residual_row(clip: str, seen: np.ndarray, q: np.ndarray, reprojected: np.ndarray) -> str:
    """A row of the residuals' table (issue 11 item 3: what the 22 channels cannot
    express): per measure, what the re-projection leaves of the solver input (input
    less re-projection, eye distances): its sd, its share of the input's variance, and
    its r with the observer's own series once both have the re-projection's linear
    part taken out (near 0 or below: the input's noise, which the channels rightly
    leave out; clearly above 0: a motion the source made that the channels miss)."""
    mi, mr = expression_measures(q), expression_measures(reprojected)
    ok = np.isfinite(mi).all(axis=1) & np.isfinite(mr).all(axis=1) & np.isfinite(seen).all(axis=1)
    cells = []
    for j in range(len(FIVE)):
        x, y, s = mi[ok, j], mr[ok, j], seen[ok, j]
        basis = np.c_[y, np.ones_like(y)]

        def beyond(v):                      # v less its least-squares fit on the re-projection
            return v - basis @ np.linalg.lstsq(basis, v, rcond=None)[0]
        res = x - y
        cells.append(f"{res.std():.4f} / {res.var() / x.var():.0%} / {np.corrcoef(beyond(res), beyond(s))[0, 1]:.2f}")
    return f"| {clip} | " + " | ".join(cells) + " |"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--work", required=True, help="a benchmarks/fidelity.py --work folder")
    ap.add_argument("--clips", default="franck,cap12_edit,cap13_edit2,swiz3n")
    ap.add_argument("--scale", choices=SCALES, default=SCALE,
                    help="the unit the solver measures the mouth in (solve.head_size.SCALES; eyes: the earlier way)")
    ap.add_argument("--methods", default="lsq,lsq-anchored,thesis")
    ap.add_argument("--replay-method", default="lsq", help="the Retargeter's own solver (its delivered parameters)")
    ap.add_argument("--rest-gate", choices=("on", "off"), default="off",
                    help="the Retargeter's rest gate (temporal.rest_gate; off, the default: none)")
    ap.add_argument("--brow-neutral", choices=("held", "followed"), default="held",
                    help="the brows' adaptive neutral held at the first estimate (default) or re-estimated (followed)")
    ap.add_argument("--far-brow-nod", type=float, default=None, metavar="DEPTH",
                    help="Retargeter's far_brow_nod (solve.frame.FAR_BROW_NOD_DEPTH; default: its own; 0: none)")
    ap.add_argument("--brow-pitch-s", type=float, default=None, metavar="SECONDS",
                    help="Retargeter's brow_pitch_s (solve.brow_pitch.BROW_PITCH_S; default: its own; 0: none)")
    ap.add_argument("--hold-frames", type=int, default=None,
                    help="the frames an estimate must rest on for the held parts to be held (default: HOLD_FRAMES)")
    ap.add_argument("--rest-blocks", type=int, default=0,
                    help="also the delivered parameters' rest frames' table per block of this many frames (0: not)")
    args = ap.parse_args(argv)
    work = Path(args.work)
    held = () if args.brow_neutral == "followed" else HELD_PARTS
    rest_rows, own_rows, residual_rows, block_rows = [], [], [], []
    print("| clip | series | " + " | ".join(FIVE) + " | mean r (5) |")
    print("|" + "---|" * (len(FIVE) + 3))
    for clip in args.clips.split(","):
        series = work / f"{clip}.observer-series.npz"
        if not (work / f"{clip}.npz").is_file() or not series.is_file():
            print(f"solver_stages: {clip}: no points or observer series in {work}", file=sys.stderr)
            continue
        z = np.load(series)
        keys = [str(k) for k in z["keys"]]
        res = replay(clip, work, args.replay_method, args.rest_gate == "on", held, args.scale, args.far_brow_nod,
                     args.hold_frames, args.brow_pitch_s)
        seen = z["measures"][:len(res["q"]), [keys.index(m) for m in MEASURES]]
        rest = rest_frames(reference_measures(clip, len(res["q"])))
        print(row(clip, "reference, 3-D by our pose", seen, reference_3d(clip, res)))
        print(row(clip, "solver input", seen, res["q"]))
        rest_rows.append(rest_row(clip, f"delivered, {args.replay_method}", rest, res["params"]))
        if args.rest_blocks > 0:
            block_rows += rest_block_rows(clip, rest, res["params"], args.rest_blocks)
        rest_rows.append(rest_row(clip, f"the Retargeter's solve, {args.replay_method}", rest, res["raw"]))
        print(row(clip, f"re-projection, the Retargeter's solve (rest gate {args.rest_gate})", seen,
                  reproject(res, res["raw"])))
        for method in args.methods.split(","):
            reprojected, params = solve_all(res, method)
            print(row(clip, f"re-projection, {method}", seen, reprojected), flush=True)
            own_rows.append(row(clip, f"re-projection, {method}", expression_measures(res["q"]), reprojected))
            residual_rows.append(residual_row(f"{clip}, {method}", seen, res["q"], reprojected))
            rest_rows.append(rest_row(clip, f"solved, {method}", rest, params))
    print("\nThe solve's own loss: each re-projection against the solver input (not the observer)\n")
    print("| clip | series | " + " | ".join(FIVE) + " | mean r (5) |")
    print("|" + "---|" * (len(FIVE) + 3))
    print("\n".join(own_rows))
    print("\nWhat each re-projection leaves of the solver input: sd (eye distances) / share of the input's "
          "variance / r with the observer beyond the re-projection\n")
    print("| clip, method | " + " | ".join(FIVE) + " |")
    print("|" + "---|" * (len(FIVE) + 1))
    print("\n".join(residual_rows))
    print("\n| clip | parameters | rest frames (reference) | read as expression (a mouth or brow channel > 0.3) "
          "| strongest such channel at rest, median | most often the strongest (share of rest frames) |")
    print("|---|---|---|---|---|---|")
    print("\n".join(rest_rows))
    if block_rows:
        print("\n| clip | frames | rest frames | read as expression | channels most often > 0.3 (share, median there) |")
        print("|---|---|---|---|---|")
        print("\n".join(block_rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
