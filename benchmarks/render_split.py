"""Where a fidelity run's rendered target loses what its model does: stage (c'*) -> (c).

    .venv/bin/python benchmarks/fidelity.py --work DIR --json F.json        # first, as usual
    $(../shared/tools/observer-venv.sh)/bin/python benchmarks/render_split.py DIR F.json \\
        [--runs a,b] [--json split.json]

Runs in the observer's venv (MediaPipe's landmarks of `../shared/tools/fidelity.py`,
cached there; nothing is re-rendered). Per run and expression measure, the observer's
reading of the OUTPUT (frontalised as it scores it) against the target model's own
points deformed by the delivered parameters (DIR/RUN.model-series.npz, written by
`fidelity.py`; the (c'*) series):

* render r / gain: r of the output on the model, and its least-squares gain (output per
  unit of the model; both in eye distances);
* + pose r: the same with the observer's head angles of the output as three more
  regressors (what the output's pose adds to it, linearly);
* leak out / src: per 10 degrees of the observer's pitch (and yaw, roll in --json), the
  output measure with the model's measure held (the pose read as expression), and the
  same of the SOURCE against its own observed pose with the model's measure held (how
  much a real head's turn moves the observer's reading, or how the subject's expression
  goes with the head's motion); a faithful render leaks as the source does.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[0] / "tests"))
sys.path.insert(0, str(HERE))
import shared_data as D  # noqa: E402
from fidelity_runs import work_runs  # noqa: E402
from observer_angles import observer_angles  # noqa: E402

#: The measures split (the observer's names; the model series holds the same names), the
#: eyes' openness too (issue 12: where the drawn eye loses its model's).
SPLIT = ("mouth_open", "mouth_width", "corner_lift", "brow_r", "brow_l", "eye_open_r", "eye_open_l")
ANGLES = ("yaw", "pitch", "roll")


def regress(y: np.ndarray, X: np.ndarray) -> tuple[np.ndarray, float]:
    """Least squares of y (n,) on X (n, k) with an intercept: (coef (k,), r of the fit)."""
    X1 = np.c_[X, np.ones(len(X))]
    coef, *_ = np.linalg.lstsq(X1, y, rcond=None)
    fit = X1 @ coef
    return coef[:-1], float(np.corrcoef(fit, y)[0, 1]) if fit.std() > 0 and y.std() > 0 else float("nan")


def split_measure(src: np.ndarray, out: np.ndarray, model: np.ndarray, src_pose: np.ndarray,
                  out_pose: np.ndarray) -> dict:
    """One measure's split: src, out, model (n,), src_pose, out_pose (n, 3) degrees;
    frames with a NaN anywhere are left out."""
    ok = np.isfinite(src) & np.isfinite(out) & np.isfinite(model)
    ok &= np.isfinite(src_pose).all(1) & np.isfinite(out_pose).all(1)
    s, o, m, ps, po = src[ok], out[ok], model[ok], src_pose[ok], out_pose[ok]
    gain, r = regress(o, m[:, None])
    posed, r_posed = regress(o, np.c_[m, po])
    held, _ = regress(s, np.c_[m, ps])
    return {"frames": int(ok.sum()), "render_r": r, "render_gain": float(gain[0]), "with_pose_r": r_posed,
            "out_leak_per_10deg": dict(zip(ANGLES, (10 * posed[1:]).tolist())),
            "src_leak_per_10deg": dict(zip(ANGLES, (10 * held[1:]).tolist()))}


def series_of(video: Path) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """The observer's (n, 7) measures of a video, frontalised as it scores them, its (n,
    3) head angles (our signs) and the measures' names."""
    from observer_series import frontal_series  # the observer's, in its venv (MediaPipe)

    measures, keys, rows, k = frontal_series(str(Path(video).resolve()))   # (the cache knows the real path)
    return measures, observer_angles(rows, k), keys


def split_run(work: Path, name: str, source: tuple) -> dict:
    """Every SPLIT measure of one run (its video and model series in `work`)."""
    out_m, out_pose, keys = series_of(work / f"{name}.mp4")
    z = np.load(work / f"{name}.model-series.npz")
    model_keys = [str(k) for k in z["keys"]]
    src_m, src_pose, _ = source
    n = min(len(src_m), len(out_m), len(z["measures"]))
    return {m: split_measure(src_m[:n, keys.index(m)], out_m[:n, keys.index(m)],
                             z["measures"][:n, model_keys.index(m)], src_pose[:n], out_pose[:n]) for m in SPLIT}


def main(argv=None) -> int:
    a, runs, names = work_runs(__doc__, argv, needs=("{}.mp4", "{}.model-series.npz"))
    sources, result = {}, {}
    print("run, measure: render r / gain (output on the target model), + pose r; "
          "pitch leak per 10 deg: output / source")
    for name in names:
        clip = runs[name]["clip"]
        if clip not in sources:
            sources[clip] = series_of(D.clip_path(clip))
        result[name] = split_run(a.work, name, sources[clip])
        cells = [f"{m} {s['render_r']:.2f} / {s['render_gain']:.2f}, {s['with_pose_r']:.2f}, "
                 f"{s['out_leak_per_10deg']['pitch']:+.3f} / {s['src_leak_per_10deg']['pitch']:+.3f}"
                 for m, s in result[name].items()]
        print(f"{name}: " + " | ".join(cells))
    if a.json:
        a.json.write_text(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
