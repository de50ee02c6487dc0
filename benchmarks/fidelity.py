"""Expression fidelity over whole clips, with the stage where it is lost.

    python benchmarks/fidelity.py [--runs franck-self,cap12-astronaut] [--frames N]
                                  [--work DIR] [--reuse] [--json out.json] [--no-observer]
                                  [--rerender] [--no-shut-eyes] [--no-eye-stretch] [--no-eye-squeeze] [--no-lip-carry]
                                  [--no-mouth-skin] [--no-lip-smooth] [--no-lid-depth] [--no-jaw-outline] [--jaw-smooth]
                                  [--head-motion whole|outline] [--published]
                                  [--mouth teeth|lit-upper-teeth|drawn-teeth|photo-teeth|upper-teeth|squeezed] [--lower-teeth-taper F]
                                  [--head-depth real|real-mouth|real-generic|relief]
                                  [--neutral-frame head|image] [--brow-neutral held|followed] [--smooth-brows HZ,BETA]
                                  [--brow-window ABOVE,BELOW]
                                  [--rest-gate on|off] [--pose-ahead N] [--no-pair-eyes] [--line-local-end]
                                  [--jaw on|off] [--jaw-options JSON]

For each run (a shared clip retargeted onto a target photo) the project's own
pipeline (`Retargeter`, the `retarget` command's defaults) renders the target
video, and three stages are scored on the observer's measures (mouth open, mouth
width, corner lift, brows, eye openness; units of the eye distance), each as r and
slope of a follower's series against a leader's over the whole clip:

* (a) extract: our 26 extracted points against the reference's same 26 points
  (``../shared/data/reference``, MediaPipe);
* (b) solve: the solved parameters re-projected on the subject's personal model (its
  26 feature points after deformation) against the extracted points;
* (c') target model: the target's own model points deformed by the delivered
  parameters against the reference's points (what the target does before it is
  rendered; no observer needed);
* (b*), (c'*): (b)'s re-projection and (c')'s target model against the observer's own
  series of the source (`observer_series.py`: its frames aligned to their calibration
  pose, so a nod does not count, as in (c)); the reference's 2-D points keep the nod,
  which moves the brows' height (franck: the reference's brows against the observer's,
  r 0.75 / 0.62);
* (c) target: the rendered target against the source, by the independent observer
  ``../shared/tools/fidelity.py`` in its own venv (``observer-venv.sh``), called as a
  subprocess; without that venv (c) is skipped with a note.

(a) and (b) depend on the clip only, so runs of one clip share one pipeline pass;
the other targets of a clip are rendered from the same parameter stream
(`pipeline.playback.write_video`). Also per clip: the neutral's figures (the median of
angular_depressor_l, the share of rest frames that read as an expression).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from streamface import params as P  # noqa: E402
from streamface.io.sources import open_source  # noqa: E402
from streamface.io.video import VideoWriter  # noqa: E402
from streamface.model.deform import Deformer  # noqa: E402
from streamface.pipeline.loop import Lane, file_arrivals, run_loop  # noqa: E402
from streamface.pipeline.playback import write_video  # noqa: E402
from streamface.pipeline.retargeter import Retargeter, Smoothing  # noqa: E402
from streamface.points import POINT_NAMES  # noqa: E402
from streamface.vision.extract import Extractor  # noqa: E402
from streamface.solve.measures import MEASURES, agreement, expression_measures  # noqa: E402
from streamface.solve.normalize import DegenerateFrame, normalize_points  # noqa: E402
from streamface.render.target_renderer import TargetRenderer  # noqa: E402
from streamface import published as PUB  # noqa: E402
from streamface.cli_types import parse_pair  # noqa: E402
from streamface.target import MOUTH_MODES, load_target  # noqa: E402
from streamface.temporal.calibrate import HELD_PARTS, first_window_s  # noqa: E402

TOOLS = D.ROOT.parent / "shared" / "tools"
#: run name -> (clip, target photo under photos/)
RUNS = {
    "franck-self": ("franck", "franck_neutral.png"),
    "franck-astronaut": ("franck", "astronaut.png"),
    "franck-sbia1a": ("franck", "sbia1a_neutral.png"),
    "cap12-astronaut": ("cap12_edit", "astronaut.png"),
    "cap13-obama": ("cap13_edit2", "obama.jpg"),
    "grid-swiz3n-bbaf2n": ("swiz3n", "bbaf2n_neutral.png"),
}
#: The columns of the printed table (measure, show the slope too).
TABLE = [("mouth_open", True), ("mouth_width", True), ("corner_lift", True), ("brow_r", True),
         ("brow_l", True), ("eye_open_r", False), ("eye_open_l", False)]
#: The five measures whose mean r the issue's target is set on.
FIVE = ("mouth_open", "mouth_width", "corner_lift", "brow_r", "brow_l")
ANGULAR_DEPRESSOR_L = P.CHANNEL_INDEX["angular_depressor_l"]
NOT_EYES = [i for i, n in enumerate(P.CHANNELS) if not n.startswith("orbicularis_oculi")]


def normalised(points: np.ndarray) -> np.ndarray:
    """(K, 26, 2) pixels -> model units; frames that cannot be normalised are NaN."""
    out = np.full(points.shape, np.nan)
    for i, p in enumerate(points):
        try:
            out[i] = normalize_points(p)
        except DegenerateFrame:
            pass
    return out


def render_options(args) -> dict:
    """The photo targets' TargetRenderer options the command line chose."""
    if args.published:
        return PUB.renderer_options()
    return {"shut_eyes": not args.no_shut_eyes, "lip_carry": not args.no_lip_carry,
            "mouth_skin": not args.no_mouth_skin, "lip_smooth": not args.no_lip_smooth,
            "head_depth": args.head_depth, "eye_stretch": not args.no_eye_stretch,
            "eye_squeeze": not args.no_eye_squeeze,
            "head_motion": args.head_motion, "lid_depth": not args.no_lid_depth,
            "jaw_outline": not args.no_jaw_outline, "jaw_smooth": args.jaw_smooth,
            "jaw": args.jaw == "on" if args.jaw else None,
            "jaw_options": json.loads(args.jaw_options) if args.jaw_options else None}


def photo_target(path: Path, args):
    """The photo target at `path` as the command line asks for it (--mouth, --published)."""
    if args.published:
        return PUB.load_published_target(path)
    return load_target(path, mouth=args.mouth, lower_teeth_taper=args.lower_teeth_taper)


def retargeter_options(args) -> dict:
    """Retargeter keyword arguments beyond the neutral's (--published: the published method's;
    --neutral-frame: where the adaptive neutral is re-estimated; --line-local-end: the
    extractor's `mouth_line.LINE_LOCAL_END` on; --brow-window: its brow tracker's rows)."""
    if args.published:
        return PUB.retargeter_kwargs()
    extractor = {}
    if args.line_local_end:
        extractor["line_local_end"] = True
    if args.brow_window:
        extractor["brow_window"] = args.brow_window
    extra = {"extractor": Extractor(**extractor)} if extractor else {}
    if args.smooth_brows:
        extra["smoothing"] = Smoothing(brows=args.smooth_brows)
    return {"neutral_frame": args.neutral_frame,
            "neutral_held": () if args.brow_neutral == "followed" else HELD_PARTS,
            "rest_gate": args.rest_gate == "on", "pose_ahead": args.pose_ahead,
            "pair_eyes": not args.no_pair_eyes, **extra}


def clip_pass(clip: str, target, out_video: Path, frames: int | None, calibration_s: float,
              adaptive: bool = True, retargeter: dict | None = None, **options):
    """One pipeline pass over a clip, rendering its first target (a `Target`) into
    `out_video` (`options`: TargetRenderer's, as `render_options` gives them;
    `retargeter`: Retargeter's beyond the neutral's, as `retargeter_options` gives them).

    Returns a dict of (K, ...) arrays: points (pixels), params (delivered), poses (K, 6)
    (the head pose the target was drawn with; absent when drawn without one), solved (the
    solver's own output, NaN where none), reprojected (26 feature points of the
    personal model deformed by `solved`, model units), and the wall time."""
    renderer = TargetRenderer(None, target, samples=4, **options)
    pts, delivered, solved, reproj, poses = [], [], [], [], []
    t0 = time.perf_counter()
    with open_source(str(D.clip_path(clip))) as src:
        rt = Retargeter(renderer, calibration_frames=max(1, round(calibration_s * src.fps)),
                        **{"adaptive_neutral": adaptive, **(retargeter or {})})
        deformers: dict[int, Deformer] = {}
        with VideoWriter(out_video, *renderer.size, src.fps) as video:
            def emit(results, arrival):
                for r in results:
                    video.write(r.image)
                    pts.append(r.points.points)
                    delivered.append(r.params)
                    poses.append(r.pose)
                    raw = np.full(P.N_CHANNELS, np.nan) if r.solved is None else r.solved
                    solved.append(raw)
                    reproj.append(reprojection(rt, deformers, raw))

            run_loop(file_arrivals(src), [Lane(rt, emit)], max_frames=frames, flush=True)
    return {"points": np.array(pts), "params": np.array(delivered), "solved": np.array(solved),
            **({"poses": np.array(poses)} if rt.pose else {}),
            "reprojected": np.array(reproj), "fps": src.fps, "wall_s": time.perf_counter() - t0,
            "errors": rt.errors}


def reprojection(rt: Retargeter, deformers: dict, raw: np.ndarray) -> np.ndarray:
    """The personal model's 26 feature points (model units) deformed by `raw`."""
    if rt.solver is None or not np.isfinite(raw).all():
        return np.full((len(POINT_NAMES), 2), np.nan)
    model = rt.solver.neutral
    deformer = deformers.get(id(model))
    if deformer is None:
        deformer = deformers[id(model)] = Deformer(model)
    return deformer.apply(raw)[model.feature_points, :2]


def rest_frames(ref_m: np.ndarray) -> np.ndarray:
    """Frames at rest by the reference: lips together, and width, corners and brows
    within a small band around their clip medians (units of the eye distance)."""
    med = np.nanmedian(ref_m, axis=0)
    dev = np.abs(ref_m - med)
    return (ref_m[:, 0] < 0.02) & (dev[:, 1] < 0.02) & (dev[:, 2] < 0.01) & (dev[:, 3] < 0.01) & (dev[:, 4] < 0.01)


def reference_measures(clip: str, n: int) -> np.ndarray:
    """(n, 7) measures of the reference's 26 points over the clip's first n frames."""
    return expression_measures(normalised(D.reference_points(D.reference(clip), POINT_NAMES)[:n].astype(float)))


def target_model_measures(res: dict, target) -> np.ndarray:
    """(K, 7) measures of the target's own model points deformed by the delivered parameters."""
    deformer, model = Deformer(target.model), target.model
    return expression_measures(np.array([deformer.apply(p)[model.feature_points, :2] for p in res["params"]]))


def observed_source(py: Path, clip: str, n: int, work: Path) -> np.ndarray | None:
    """(n, 7) the observer's own measures of the source clip (its frames aligned to their
    calibration pose, as it scores them), in `MEASURES` order; None if it fails."""
    out = work / f"{clip}.observer-series.npz"
    done = subprocess.run([str(py), str(Path(__file__).with_name("observer_series.py")), str(D.clip_path(clip)),
                           str(out)], capture_output=True, text=True)
    if done.returncode != 0 or not out.is_file():
        return None
    z = np.load(out)
    keys = [str(k) for k in z["keys"]]
    return z["measures"][:n, [keys.index(m) for m in MEASURES]]


def stage_scores(clip: str, res: dict) -> dict:
    """(a) extracted vs reference, (b) re-projected vs extracted, and the neutral's figures."""
    n = len(res["points"])
    ref_m = reference_measures(clip, n)
    ours_m = expression_measures(normalised(res["points"]))
    reproj_m = expression_measures(res["reprojected"])
    rest = rest_frames(ref_m)
    largest = np.abs(res["params"][:, NOT_EYES]).max(axis=1)      # the strongest non-eye channel
    return {
        "frames": n,
        "extract": agreement(ref_m, ours_m),
        "solve": agreement(ours_m, reproj_m),
        "neutral": {"angular_depressor_l_median": float(np.median(res["params"][:, ANGULAR_DEPRESSOR_L])),
                    "rest_frames": int(rest.sum()),
                    "rest_read_as_expression": float((largest[rest] > 0.3).mean()) if rest.any() else float("nan"),
                    "largest_at_rest_median": float(np.median(largest[rest])) if rest.any() else float("nan")},
    }


def observer_python() -> Path | None:
    """The observer venv's python, or None when it is not built (never builds it)."""
    cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    venv = Path(os.environ.get("STREAMFACE_OBSERVER_VENV", cache / "streamface-observer" / "venv"))
    py = venv / "bin" / "python"
    return py if py.is_file() and (TOOLS / "fidelity.py").is_file() else None


def observe(py: Path, source: Path, output: Path, json_out: Path) -> dict:
    """The observer's scores of `output` against `source` (its --json), or {"error"}."""
    cmd = [str(py), str(TOOLS / "fidelity.py"), str(source), str(output), "--json", str(json_out)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0 or not json_out.is_file():
        return {"error": (done.stderr.strip().splitlines() or ["no output"])[-1]}
    return json.loads(json_out.read_text())


def run_clip(clip: str, runs: list[str], args, py: Path | None) -> dict:
    """All runs of one clip: one pipeline pass, the other targets rendered from its
    parameters, each output observed. Returns run name -> scores."""
    work = Path(args.work)
    first = work / f"{runs[0]}.mp4"
    cache = work / f"{clip}.npz"
    t0 = time.perf_counter()
    reused = args.reuse and cache.is_file() and (first.is_file() or args.rerender)
    if reused:
        res = dict(np.load(cache))
    else:
        calibration = first_window_s(args.calibration, False, args.fixed_neutral)
        res = clip_pass(clip, photo_target(D.DATA / "photos" / RUNS[runs[0]][1], args), first, args.frames,
                        calibration, not args.fixed_neutral, retargeter_options(args), **render_options(args))
        np.savez(cache, **{k: v for k, v in res.items()})
    stages = stage_scores(clip, res)
    stages["pipeline_s"] = float(res["wall_s"])
    # the brows' height depends on the head's nod, which the observer takes out and the
    # reference's 2-D points keep: the solve and the target model against the observer's
    # own source series too
    seen = observed_source(py, clip, stages["frames"], work) if py else None
    if seen is not None:
        stages["solve_vs_observer"] = agreement(seen, expression_measures(res["reprojected"]))
    out = {}
    for name in runs:
        video = work / f"{name}.mp4"
        t1 = time.perf_counter()
        target = photo_target(D.DATA / "photos" / RUNS[name][1], args)
        if (name != runs[0] or reused) and not (args.reuse and video.is_file() and not args.rerender):
            synth = TargetRenderer(None, target, samples=4, **render_options(args))
            write_video(res["params"], video, synth, float(res["fps"]), name, progress=False,
                        poses=res.get("poses"))              # the same head motion as the first target
        model_m = target_model_measures(res, target)
        np.savez(work / f"{name}.model-series.npz", measures=model_m, keys=np.array(MEASURES))  # render_split.py
        model_scores = agreement(reference_measures(clip, len(model_m)), model_m)
        t2 = time.perf_counter()
        observed = observe(py, D.clip_path(clip), video, work / f"{name}.observer.json") if py else \
            {"skipped": "observer venv not built (../shared/tools/observer-venv.sh)"}
        if seen is not None:
            stages = {**stages, "target_model_vs_observer": agreement(seen, model_m)}
        out[name] = {"clip": clip, "target": RUNS[name][1], **stages, "target_model": model_scores,
                     "target_scores": observed,
                     "render_s": t2 - t1, "observe_s": time.perf_counter() - t2}
    print(f"# {clip}: {stages['frames']} frames, pipeline {res['wall_s']:.0f} s, "
          f"all runs {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    return out


def cells(scores: dict) -> list[str]:
    """Table cells 'r / slope' (or 'r') per TABLE column, then the mean r of FIVE."""
    row = []
    for m, with_slope in TABLE:
        s = scores.get(m, {})
        r, k = s.get("r", float("nan")), s.get("slope", float("nan"))
        row.append(f"{r:.2f} / {k:.2f}" if with_slope else f"{r:.2f}")
    rs = [scores.get(m, {}).get("r", float("nan")) for m in FIVE]
    row.append(f"{np.nanmean(rs):.2f}" if np.isfinite(rs).any() else "nan")
    return row


def print_table(results: dict) -> None:
    head = ["run", "stage", *[m for m, _ in TABLE], "mean r (5)"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for name, res in results.items():
        target = res["target_scores"]
        for stage, scores in (("(a) extract", res["extract"]), ("(b) solve", res["solve"]),
                              ("(b*) solve vs observer", res.get("solve_vs_observer")),
                              ("(c') target model", res["target_model"]),
                              ("(c'*) target model vs observer", res.get("target_model_vs_observer")),
                              ("(c) target", target)):
            if scores is None:
                continue
            if "error" in scores or "skipped" in scores:
                print(f"| {name} | {stage} | {scores.get('error') or scores.get('skipped')} |")
                continue
            print("| " + " | ".join([name, stage, *cells(scores)]) + " |")
    print()
    print("| clip | angular_depressor_l median | rest frames (reference) | read as expression (a mouth or "
          "brow channel > 0.3) | strongest such channel at rest, median | pipeline s |")
    print("|---|---|---|---|---|---|")
    seen = set()
    for res in results.values():
        if res["clip"] in seen:
            continue
        seen.add(res["clip"])
        nz = res["neutral"]
        print(f"| {res['clip']} | {nz['angular_depressor_l_median']:.2f} | {nz['rest_frames']} | "
              f"{100 * nz['rest_read_as_expression']:.1f}% | {nz['largest_at_rest_median']:.2f} | "
              f"{res['pipeline_s']:.0f} |")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", default=",".join(RUNS), help=f"comma-separated, of: {', '.join(RUNS)}")
    ap.add_argument("--frames", type=int, default=None, help="only the first N frames of each clip")
    ap.add_argument("--calibration", type=float, default=None,
                    help="seconds of the neutral's first window (default: retarget's for a file, 10)")
    ap.add_argument("--fixed-neutral", action="store_true",
                    help="the earlier neutral: the median of the first --calibration (default 1) seconds, kept")
    ap.add_argument("--pose-ahead", type=int, default=None,
                    help="Retargeter's pose_ahead (pipeline.pose_ahead; default: its own, 1; 0: the way before)")
    ap.add_argument("--line-local-end", action="store_true",
                    help="each end of the lips' line by its darkness near it (mouth_line.LINE_LOCAL_END)")
    ap.add_argument("--no-pair-eyes", action="store_true",
                    help="the blink tracker reads each eye on its own (Retargeter(pair_eyes=False))")
    ap.add_argument("--rest-gate", choices=("on", "off"), default="off",
                    help="Retargeter's rest_gate (temporal.rest_gate; off, the default: none)")
    ap.add_argument("--brow-neutral", choices=("held", "followed"), default="held",
                    help="the brows' adaptive neutral held at the first estimate (default) or re-estimated "
                         "with the other parts' (followed: as before); Retargeter's neutral_held")
    ap.add_argument("--smooth-brows", type=parse_pair, default=None, metavar="HZ,BETA",
                    help="the brow channels' One Euro (default: Smoothing's, retargeter.BROW_SMOOTHING; 1,1.5: as before)")
    ap.add_argument("--brow-window", type=parse_pair, default=None, metavar="ABOVE,BELOW",
                    help="the brow tracker's profile rows about the mean brow point, model units "
                         "(default: brow_tracking's ABOVE, BELOW; 0.16,0.08 narrow, 0.22,0.12 wide); Extractor's brow_window")
    ap.add_argument("--neutral-frame", choices=("head", "image"), default="head",
                    help="where the adaptive neutral is re-estimated (Retargeter's neutral_frame; image: as before)")
    ap.add_argument("--mouth", choices=MOUTH_MODES, default="teeth",
                    help="a photo target's open mouth (retarget's --mouth)")
    ap.add_argument("--lower-teeth-taper", type=float, default=None,
                    help="load_target's lower_teeth_taper (model.teeth.LOWER_TEETH_TAPER; 0: the way before)")
    ap.add_argument("--work", default=str(Path(os.environ.get("TMPDIR", "/tmp")) / "streamface-fidelity"),
                    help="folder for the rendered videos and per-clip arrays")
    ap.add_argument("--jaw", choices=("on", "off"), default=None,
                    help="carry the skin under the mouth down with the lower lip (render.jaw_skin); default its JAW")
    ap.add_argument("--jaw-options", default=None, help="JawSkin keywords as JSON, e.g. '{\"share\": 0.4}'")
    ap.add_argument("--reuse", action="store_true", help="reuse videos and arrays already in --work")
    ap.add_argument("--rerender", action="store_true",
                    help="with --reuse: render every target again from the clip's saved parameter stream")
    ap.add_argument("--no-shut-eyes", action="store_true",
                    help="photo targets' lids stretched shut, without the shut-eye image (render.closed_lids)")
    ap.add_argument("--no-eye-stretch", action="store_true",
                    help="photo targets' eyeballs as the photo shows them, however wide the lids open (render.eye_stretch)")
    ap.add_argument("--no-eye-squeeze", action="store_true",
                    help="photo targets' eyeballs stretched only, not squeezed as the lids close (render.eye_stretch)")
    ap.add_argument("--no-lip-carry", action="store_true",
                    help="photo targets' outer lip rows as the muscles move them (render.lip_carry)")
    ap.add_argument("--no-mouth-skin", action="store_true",
                    help="photo targets' skin around the mouth as the muscles move it (render.mouth_skin)")
    ap.add_argument("--no-lip-smooth", action="store_true",
                    help="photo targets' lip rows rising and falling as the muscles move them (render.lip_smooth)")
    ap.add_argument("--head-depth", choices=("real", "real-mouth", "real-generic", "relief"), default="real",
                    help="photo targets drawn at a real head's depth (read across the photo's face, or the "
                         "generic's: the way before), or their model's tripled (render.head_depth)")
    ap.add_argument("--no-lid-depth", action="store_true",
                    help="photo targets' upper lids drawn as deep as the lower ones when posed (render.lid_depth)")
    ap.add_argument("--no-jaw-outline", action="store_true",
                    help="photo targets' sides below the eyes fall from a fixed distance off the midline, not from "
                         "their own outline (render.head_depth.side_from): the way before")
    ap.add_argument("--jaw-smooth", action="store_true",
                    help="photo targets' jaw fall smoothed over the mesh (render.head_depth.smooth_band): no crease "
                         "on a turned, nodded jaw, the turn read shorter (off by default)")
    ap.add_argument("--head-motion", choices=("whole", "outline"), default="whole",
                    help="a photo's hair and ears move with its head within soft limits, or the earlier "
                         "skirt and hard limits (render.posed.HEAD_MOTIONS)")
    ap.add_argument("--published", action="store_true",
                    help="the published method end to end (retarget's --published; sets --fixed-neutral)")
    ap.add_argument("--no-observer", action="store_true", help="skip (c), the rendered target")
    ap.add_argument("--json", default=None, help="write every score here")
    args = ap.parse_args(argv)
    args.fixed_neutral = args.fixed_neutral or args.published
    if not D.available():
        print(f"fidelity: no shared data at {D.DATA}", file=sys.stderr)
        return 2
    names = [r for r in args.runs.split(",") if r]
    unknown = [r for r in names if r not in RUNS]
    if unknown:
        print(f"fidelity: unknown run(s) {', '.join(unknown)}; known: {', '.join(RUNS)}", file=sys.stderr)
        return 2
    py = None if args.no_observer else observer_python()
    if py is None:
        print("fidelity: (c) skipped: " + ("--no-observer" if args.no_observer else
              "the observer venv is not built; run ../shared/tools/observer-venv.sh"), file=sys.stderr)
    Path(args.work).mkdir(parents=True, exist_ok=True)
    by_clip: dict[str, list[str]] = {}
    for name in names:
        by_clip.setdefault(RUNS[name][0], []).append(name)
    t0 = time.perf_counter()
    results = {}
    for clip, runs in by_clip.items():
        results.update(run_clip(clip, runs, args, py))
    print_table(results)
    print(f"\ntotal {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
