"""Expression fidelity over whole clips, with the stage where it is lost.

    python benchmarks/fidelity.py [--runs franck-self,cap12-astronaut] [--frames N]
                                  [--work DIR] [--reuse] [--json out.json] [--no-observer]
                                  [--rerender] [--no-shut-eyes] [--shut-fade-from C] [--no-eye-stretch] [--no-eye-squeeze] [--no-lip-carry]
                                  [--no-mouth-skin] [--no-lip-smooth] [--no-lid-depth] [--no-jaw-outline] [--jaw-smooth]
                                  [--head-motion whole|outline] [--published]
                                  [--mouth teeth|lit-upper-teeth|drawn-teeth|photo-teeth|upper-teeth|squeezed] [--lower-teeth-taper F] [--upper-teeth-hold F]
                                  [--tongue-at opening|bowl]
                                  [--head-depth real|real-mouth|real-generic|relief]
                                  [--neutral-frame head|image] [--brow-neutral held|followed] [--smooth-brows HZ,BETA]
                                  [--brow-window ABOVE,BELOW]
                                  [--rest-gate on|off] [--pose-ahead N] [--no-pair-eyes] [--line-local-end]
                                  [--no-lip-gap] [--no-mouth-rows]
                                  [--jaw on|off] [--jaw-options JSON] [--scale pose-mouth|pose|eyes]
                                  [--far-brow-nod DEPTH] [--no-corner-guard]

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

Its modules, one job each: `fidelity_options` (the method options and --published's
values), `fidelity_pass` (the pipeline pass), `fidelity_stages` ((a), (b), (c')),
`fidelity_observer` ((b*), (c'*), (c)), `fidelity_table` (the printed tables).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from fidelity_observer import observe, observed_source, observer_python  # noqa: E402  (benchmarks/)
from fidelity_options import add_options, apply_published, photo_target, render_options, retargeter_options  # noqa: E402
from fidelity_pass import clip_pass  # noqa: E402
from fidelity_stages import reference_measures, stage_scores, target_model_measures  # noqa: E402
from fidelity_table import print_table  # noqa: E402
from streamface.errors import StreamfaceError  # noqa: E402
from streamface.pipeline.playback import write_video  # noqa: E402
from streamface.render.target_renderer import TargetRenderer  # noqa: E402
from streamface.solve.measures import MEASURES, agreement, expression_measures  # noqa: E402
from streamface.temporal.calibrate import first_window_s  # noqa: E402

#: run name -> (clip, target photo under photos/)
RUNS = {
    "franck-self": ("franck", "franck_neutral.png"),
    "franck-astronaut": ("franck", "astronaut.png"),
    "franck-sbia1a": ("franck", "sbia1a_neutral.png"),
    "cap12-astronaut": ("cap12_edit", "astronaut.png"),
    "cap13-obama": ("cap13_edit2", "obama.jpg"),
    "grid-swiz3n-bbaf2n": ("swiz3n", "bbaf2n_neutral.png"),
}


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


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", default=",".join(RUNS), help=f"comma-separated, of: {', '.join(RUNS)}")
    ap.add_argument("--frames", type=int, default=None, help="only the first N frames of each clip")
    ap.add_argument("--calibration", type=float, default=None,
                    help="seconds of the neutral's first window (default: retarget's for a file, 10)")
    add_options(ap)
    ap.add_argument("--work", default=str(Path(os.environ.get("TMPDIR", "/tmp")) / "streamface-fidelity"),
                    help="folder for the rendered videos and per-clip arrays")
    ap.add_argument("--reuse", action="store_true", help="reuse videos and arrays already in --work")
    ap.add_argument("--rerender", action="store_true",
                    help="with --reuse: render every target again from the clip's saved parameter stream")
    ap.add_argument("--no-observer", action="store_true", help="skip (c), the rendered target")
    ap.add_argument("--json", default=None, help="write every score here")
    args = ap.parse_args(argv)
    try:
        apply_published(args, ap, sys.argv[1:] if argv is None else list(argv))
    except StreamfaceError as e:
        print(f"fidelity: {e}", file=sys.stderr)
        return 2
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
