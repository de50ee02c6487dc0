"""What our brow points move with that the reference's do not (issue 11, stage a).

    python benchmarks/brow_errors.py --work DIR [--clips franck,cap13_edit2]

Reads each clip's stored points and head poses (`CLIP.npz`, as `benchmarks/fidelity.py
--work DIR` leaves them) and the reference's points (``../shared/data/reference``).
Both sets are normalised by the REFERENCE's outer eye corners, so what is left is
the brow points' own error, not the eye corners'. Per brow point it prints:

* r / slope of our height (y) against the reference's;
* the sd of the x error (a point sliding along an arched brow changes its height);
* the share of the height error's variance (R^2 of a least-squares fit) explained by
  the head's pitch (our own pose, degrees), the reference's mouth width (a smile),
  the reference's eye openings (a squint, a blink), and the three together.

And the normalisation's own share: the sd of the brow height of our points normalised
by our eye corners minus the same by the reference's (the eye corners' error).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import shared_data as D  # noqa: E402

from streamface.points import POINT_INDEX, POINT_NAMES  # noqa: E402
from streamface.solve.measures import expression_measures  # noqa: E402
from streamface.solve.normalize import DegenerateFrame, normalize_with  # noqa: E402

BROW_POINTS = [f"brow_{s}_{k}" for s in "rl" for k in ("inner", "mid", "outer")]


def normalised_by(points: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """(K, 26, 2) pixels -> model units by each frame's `reference` (K, 26, 2) eye corners."""
    out = np.full(points.shape, np.nan)
    for i, (p, ref) in enumerate(zip(points, reference)):
        try:
            out[i] = normalize_with(p, ref)
        except DegenerateFrame:
            pass
    return out


def r_slope(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Pearson r and least-squares slope of y on x over the frames where both are finite."""
    ok = np.isfinite(x) & np.isfinite(y)
    dx, dy = x[ok] - x[ok].mean(), y[ok] - y[ok].mean()
    return float(np.corrcoef(x[ok], y[ok])[0, 1]), float((dx * dy).sum() / (dx * dx).sum())


def explained(err: np.ndarray, covariates: np.ndarray) -> float:
    """R^2 of err (K,) fitted by least squares on covariates (K, C) and a constant."""
    ok = np.isfinite(err) & np.isfinite(covariates).all(axis=1)
    a = np.c_[covariates[ok], np.ones(ok.sum())]
    coef = np.linalg.lstsq(a, err[ok], rcond=None)[0]
    return float(1.0 - np.var(err[ok] - a @ coef) / np.var(err[ok]))


def clip_rows(clip: str, work: Path) -> list[str]:
    """The table rows of one clip (its npz in `work`)."""
    z = np.load(work / f"{clip}.npz")
    pts = z["points"]
    ref = D.reference_points(D.reference(clip), POINT_NAMES)[:len(pts)].astype(float)
    pts = pts[:len(ref)]
    ours, theirs = normalised_by(pts, ref), normalised_by(ref, ref)
    m = expression_measures(theirs)
    pitch = z["poses"][:len(ref), 1] if "poses" in z.files else np.zeros(len(ref))   # no poses: no pitch share
    covs = {"pitch": pitch[:, None], "mouth width": m[:, [1]], "eyes": m[:, 5:7]}
    covs["all three"] = np.concatenate(list(covs.values()), axis=1)
    rows = []
    for name in BROW_POINTS:
        i = POINT_INDEX[name]
        r, slope = r_slope(theirs[:, i, 1], ours[:, i, 1])
        err = ours[:, i, 1] - theirs[:, i, 1]
        shares = " | ".join(f"{explained(err, c):.2f}" for c in covs.values())
        rows.append(f"| {clip} | {name} | {r:.2f} / {slope:.2f} | {np.nanstd(err):.4f} | "
                    f"{np.nanstd(ours[:, i, 0] - theirs[:, i, 0]):.4f} | {shares} |")
    own = normalised_by(pts, pts)
    for side in "rl":
        idx = [POINT_INDEX[n] for n in BROW_POINTS if n.startswith(f"brow_{side}")]
        gap = own[:, idx, 1].mean(axis=1) - ours[:, idx, 1].mean(axis=1)
        rows.append(f"| {clip} | brow_{side}: our eye corners' share (sd) | | {np.nanstd(gap):.4f} | | | | | |")
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--work", required=True, help="a benchmarks/fidelity.py --work folder")
    ap.add_argument("--clips", default="franck,cap12_edit,cap13_edit2,swiz3n")
    args = ap.parse_args(argv)
    work = Path(args.work)
    print("| clip | point | height r / slope | height err sd | x err sd | R^2: pitch | mouth width | eyes "
          "| all three |")
    print("|" + "---|" * 9)
    for clip in args.clips.split(","):
        if not (work / f"{clip}.npz").is_file() or D.reference(clip) is None:
            print(f"brow_errors: {clip}: no points in {work} or no reference", file=sys.stderr)
            continue
        print("\n".join(clip_rows(clip, work)), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
