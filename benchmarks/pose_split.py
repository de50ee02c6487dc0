"""Where a fidelity run's head-pose miss arises: our estimate, or the render.

    .venv/bin/python benchmarks/fidelity.py --work DIR --json F.json        # first, as usual
    $(../shared/tools/observer-venv.sh)/bin/python benchmarks/pose_split.py DIR F.json \
        [--runs a,b] [--json split.json]

Runs in the observer's venv (MediaPipe's landmarks of `../shared/tools/fidelity.py`,
cached there; nothing is re-rendered). Per run and angle, r / slope of:

* est: our commanded pose (the clip's `poses` in DIR/CLIP.npz, before the render's
  limits) against the observer's reading of the SOURCE: the pose solve and its filter;
* render: the observer's reading of the OUTPUT against the commanded pose: what the
  render and the observer's reading of it add;
* total: output against source (the fidelity table's pose row).

And the render's error (observed minus commanded) split by least squares: the share
of its variance (R^2, adjusted for the regressors' count) explained by the other two commanded angles (the render's
crosstalk) and by the 22 delivered parameters (an expression of the target read as
head pose), with the r the total would have without each. Then the other two angles
with their sizes (|yaw|: a turn read as a nod whichever way it turns, obama.jpg's
0.14 degrees of pitch per degree of |yaw|), and the expression's share beyond them:
a smile that comes with the turns (cap13's zygomatic_major_l, r 0.72 with |yaw|)
counts in the expression's R^2 alone but not beyond the turns.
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

OBSERVER = HERE.parents[1] / "shared" / "tools"

ANGLES = ("yaw", "pitch", "roll")


def r_slope(leader: np.ndarray, follower: np.ndarray) -> tuple[float, float]:
    """Pearson r and the slope of follower on leader (1-D, finite)."""
    a, b = leader - leader.mean(), follower - follower.mean()
    return float(np.corrcoef(leader, follower)[0, 1]), float(a @ b / max(a @ a, 1e-12))


def explained(y: np.ndarray, X: np.ndarray) -> tuple[float, np.ndarray]:
    """R^2 of y (n,) on X (n, k) with an intercept, adjusted for k (so that 22
    parameters over a 75-frame clip do not explain noise), and the fitted part
    X @ coef (n,)."""
    X1 = np.c_[X, np.ones(len(X))]
    coef, *_ = np.linalg.lstsq(X1, y, rcond=None)
    r2 = 1.0 - (y - X1 @ coef).var() / max(y.var(), 1e-12)
    n, k = X.shape
    return float(1.0 - (1.0 - r2) * (n - 1) / max(n - k - 1, 1)), X @ coef[:-1]


def split_run(source_deg: np.ndarray, output_deg: np.ndarray, commanded: np.ndarray,
              params: np.ndarray) -> dict:
    """Per angle: est, render, total (r, slope) and the render error's shares.

    source_deg, output_deg, commanded (n, 3) degrees; params (n, 22). Frames with any
    NaN are left out."""
    n = min(len(source_deg), len(output_deg), len(commanded), len(params))
    S, O, C, Q = source_deg[:n], output_deg[:n], commanded[:n], params[:n]
    ok = np.isfinite(S).all(1) & np.isfinite(O).all(1) & np.isfinite(C).all(1) & np.isfinite(Q).all(1)
    S, O, C, Q = S[ok], O[ok], C[ok], Q[ok]
    out = {"frames": int(ok.sum())}
    for j, name in enumerate(ANGLES):
        err = O[:, j] - C[:, j]
        others = [k for k in range(3) if k != j]
        r2_x, fit_x = explained(err, C[:, others])
        r2_e, fit_e = explained(err, Q)
        # the other angles either way round too (a turn read as a nod whichever way it
        # turns), and the expression's share beyond what those explain
        turns = np.c_[C[:, others], np.abs(C[:, others])]
        r2_t, fit_t = explained(err, turns)
        r2_b, fit_b = explained(err, np.c_[turns, Q])
        out[name] = {"est": r_slope(S[:, j], C[:, j]), "render": r_slope(C[:, j], O[:, j]),
                     "total": r_slope(S[:, j], O[:, j]), "render_err_sd": float(err.std()),
                     "crosstalk_r2": r2_x, "expression_r2": r2_e,
                     "total_r_without_crosstalk": r_slope(S[:, j], O[:, j] - fit_x)[0],
                     "total_r_without_expression": r_slope(S[:, j], O[:, j] - fit_e)[0],
                     "turns_r2": r2_t, "expression_beyond_turns_r2": r2_b - r2_t,
                     "total_r_without_turns": r_slope(S[:, j], O[:, j] - fit_t)[0],
                     "total_r_without_both": r_slope(S[:, j], O[:, j] - fit_b)[0]}
    return out


def angles_of(video: Path) -> np.ndarray:
    """The observer's (n, 3) yaw, pitch, roll of a video, away from its first second."""
    sys.path.insert(0, str(OBSERVER))
    import fidelity as observer  # the observer's, in its venv (MediaPipe)

    rows, fps = observer.track(str(video))
    return observer_angles(rows, max(1, int(round(fps))))


def main(argv=None) -> int:
    a, runs, names = work_runs(__doc__, argv)
    sources, result = {}, {}
    for name in names:
        clip = runs[name]["clip"]
        if clip not in sources:
            sources[clip] = angles_of(D.clip_path(clip))
        z = np.load(a.work / f"{clip}.npz")
        result[name] = split_run(sources[clip], angles_of(a.work / f"{name}.mp4"), z["poses"][:, :3],
                                 z["params"])
        print(f"{name} ({result[name]['frames']} frames): r / slope; render error's R^2 from crosstalk, "
              f"expression -> total r without it")
        for ang in ANGLES:
            s = result[name][ang]
            cells = " ".join(f"{k} {s[k][0]:.2f} / {s[k][1]:.2f}" for k in ("est", "render", "total"))
            print(f"  {ang:5s} {cells} | err sd {s['render_err_sd']:.2f} deg, "
                  f"crosstalk {s['crosstalk_r2']:.2f} -> {s['total_r_without_crosstalk']:.2f}, "
                  f"expression {s['expression_r2']:.2f} "
                  f"-> {s['total_r_without_expression']:.2f}; turns either way {s['turns_r2']:.2f} -> "
                  f"{s['total_r_without_turns']:.2f}, expression beyond them {s['expression_beyond_turns_r2']:.2f}, "
                  f"both -> {s['total_r_without_both']:.2f}")
    if a.json:
        a.json.write_text(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
