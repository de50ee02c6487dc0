"""How much the brows leak the head's nod, by how far the head is turned (issue 11).

    python benchmarks/brow_nod_turn.py --work DIR [--clips franck,cap12_edit,cap13_edit2]

Replays each clip's stored points through the solve path (`solver_stages.replay`, as
`benchmarks/fidelity.py --work DIR` left them) and, per brow, takes the solver input's
brow measure (and the reference's points 3-D normalised by our pose) less its
least-squares fit on the observer's series of the source: what is left is the error.
That error's slope on our pitch (eye distances per 10 degrees) is printed for the
frames in each third of our yaw, with r against the observer there. A leak that grows
with the turn on one side, and not in the reference's row, is the extraction's, not
the un-rotation's.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

import solver_stages as S  # noqa: E402  (benchmarks/)
from streamface.solve.measures import MEASURES, expression_measures  # noqa: E402


def tercile_cells(y: np.ndarray, seen: np.ndarray, yaw: np.ndarray, pitch: np.ndarray) -> list[str]:
    """(K,) a brow series, the observer's (K,), our yaw and pitch (K,) degrees -> one
    cell per third of the yaw: its median yaw, the error's slope on pitch, r."""
    ok = np.isfinite(y) & np.isfinite(seen) & np.isfinite(pitch) & np.isfinite(yaw)
    y, seen, yaw, pitch = y[ok], seen[ok], yaw[ok], pitch[ok]
    err = y - np.polyval(np.polyfit(seen, y, 1), seen)
    edges = [-np.inf, *np.percentile(yaw, [100 / 3, 200 / 3]), np.inf]
    cells = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        k = (yaw >= lo) & (yaw < hi)
        cells.append(f"{np.median(yaw[k]):.1f}: {10 * np.polyfit(pitch[k], err[k], 1)[0]:+.4f} "
                     f"(r {np.corrcoef(y[k], seen[k])[0, 1]:.2f})")
    return cells


def clip_rows(clip: str, work: Path) -> list[str]:
    """The table rows of one clip (its stored points and observer series in `work`)."""
    try:
        z, stored = np.load(work / f"{clip}.observer-series.npz"), np.load(work / f"{clip}.npz")
    except FileNotFoundError:
        print(f"brow_nod_turn: {clip}: no points or observer series in {work}", file=sys.stderr)
        return []
    res = S.replay(clip, work)
    k = len(res["q"])
    seen = z["measures"][:k, [[str(n) for n in z["keys"]].index(m) for m in MEASURES]]
    yaw, pitch = stored["poses"][:k, 0], stored["poses"][:k, 1]
    rows = []
    for label, q in (("ours", res["q"]), ("reference, 3-D by our pose", S.reference_3d(clip, res))):
        m = expression_measures(q)
        for brow in ("brow_r", "brow_l"):
            j = MEASURES.index(brow)
            rows.append(f"| {clip} | {brow} | {label} | " + " | ".join(tercile_cells(m[:, j], seen[:, j], yaw, pitch))
                        + " |")
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--work", type=Path, required=True, help="a benchmarks/fidelity.py --work folder")
    ap.add_argument("--clips", default="franck,cap12_edit,cap13_edit2", help="comma-separated clip names")
    args = ap.parse_args(argv)
    print("| clip | brow | series | yaw third 1: slope per 10 deg (r) | third 2 | third 3 |\n|" + "---|" * 6)
    for clip in args.clips.split(","):
        print("\n".join(clip_rows(clip, args.work)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
