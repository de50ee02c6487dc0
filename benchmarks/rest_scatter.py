"""How our points scatter where the reference's face is at rest (issue 11, stage a).

    python benchmarks/rest_scatter.py --work DIR [--clips franck,cap12_edit] [--segments]

Reads each clip's stored points (`CLIP.npz`, as `benchmarks/fidelity.py --work DIR`
leaves them) and the reference's points (``../shared/data/reference``); the rest
frames are fidelity.py's (`rest_frames`: the reference's lips together, its width,
corners and brows near their clip medians). At those frames it prints, in units of
the eye distance:

* per measure (mouth open, width, corner lift, brows): the sd of ours, of the
  reference's and of our error, our error's sd with both sets normalised by the
  REFERENCE's eye corners (what is left is the points' own error, not our eye
  corners'), and the error split into a slow part (a 5-frame median, then a moving
  mean over a second) and the fast rest, with the sd of its frame-to-frame step;
* the lips' thickness (outer minus inner lip, each lip): sd of ours and the
  reference's and their r;
* per point, the sd of its x and y error (reference's eye corners), slow / fast;
* with --segments, each run of rest frames (gaps under 6 frames joined): its mean
  width and corner-lift error and our head pose there (yaw, pitch; the stored poses).

A slow error is not a filter's to take out: it lasts across a second of stillness.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import shared_data as D  # noqa: E402

from brow_errors import normalised_by  # noqa: E402  (benchmarks/)
from fidelity_stages import rest_frames  # noqa: E402  (benchmarks/)
from streamface.points import POINT_INDEX, POINT_NAMES  # noqa: E402
from streamface.solve.measures import expression_measures  # noqa: E402

FIVE = ("mouth_open", "mouth_width", "corner_lift", "brow_r", "brow_l")
#: the lips' thickness: (outer, inner) point of each lip
LIPS = {"upper lip": ("lip_upper_outer", "lip_upper_inner"), "lower lip": ("lip_lower_outer", "lip_lower_inner")}
SLOW_MEDIAN, SLOW_MEAN = 5, 25          # frames: the slow part's median, then its moving mean (a second at 25 fps)


def _sliding(x: np.ndarray, k: int) -> np.ndarray:
    """(K, k) windows of x (K,) centred on each frame, the ends repeated."""
    h = k // 2
    return np.lib.stride_tricks.sliding_window_view(np.pad(x, (h, k - 1 - h), mode="edge"), k)


def slow_part(x: np.ndarray) -> np.ndarray:
    """The slow part of a series x (K,): its 5-frame median, then a moving mean over a
    second (25 frames); NaN frames are first filled with the series' median."""
    x = np.where(np.isfinite(x), x, np.nanmedian(x))
    return _sliding(np.median(_sliding(x, SLOW_MEDIAN), axis=1), SLOW_MEAN).mean(axis=1)


def split_sd(err: np.ndarray, rest: np.ndarray) -> tuple[float, float, float, float]:
    """(sd, slow sd, fast sd, frame-to-frame step sd) of err (K,) over the rest frames."""
    slow = slow_part(err)
    filled = np.where(np.isfinite(err), err, slow)
    both = rest[1:] & rest[:-1]
    return (float(np.nanstd(err[rest])), float(np.std(slow[rest])), float(np.std((filled - slow)[rest])),
            float(np.nanstd(np.diff(err)[both])) if both.any() else float("nan"))


def segments(rest: np.ndarray, join: int = 5) -> list[np.ndarray]:
    """The runs of rest frames (indices), runs under `join` + 1 frames apart joined."""
    idx = np.flatnonzero(rest)
    return np.split(idx, np.flatnonzero(np.diff(idx) > join) + 1) if idx.size else []


def clip_report(clip: str, work: Path, with_segments: bool) -> list[str]:
    """The printed lines of one clip (its npz in `work`)."""
    z = np.load(work / f"{clip}.npz")
    pts = z["points"]
    ref = D.reference_points(D.reference(clip), POINT_NAMES)[:len(pts)].astype(float)
    pts = pts[:len(ref)]
    theirs = normalised_by(ref, ref)
    ours, ours_by_ref = normalised_by(pts, pts), normalised_by(pts, ref)
    m_ref, m_ours, m_by_ref = (expression_measures(q) for q in (theirs, ours, ours_by_ref))
    rest = rest_frames(m_ref)
    out = [f"{clip}: {len(pts)} frames, {int(rest.sum())} at rest by the reference"]
    if rest.sum() < 3:
        return out
    out.append("| measure | sd ours | sd reference | error sd | error sd, reference's eye corners | slow | fast | "
               "step sd |")
    out.append("|---|---|---|---|---|---|---|---|")
    for j, name in enumerate(FIVE):
        err = m_ours[:, j] - m_ref[:, j]
        sd, slow, fast, step = split_sd(err, rest)
        out.append(f"| {name} | {np.nanstd(m_ours[rest, j]):.4f} | {np.nanstd(m_ref[rest, j]):.4f} | {sd:.4f} | "
                   f"{np.nanstd((m_by_ref - m_ref)[rest, j]):.4f} | {slow:.4f} | {fast:.4f} | {step:.4f} |")
    for name, (outer, inner) in LIPS.items():
        o, i = POINT_INDEX[outer], POINT_INDEX[inner]
        t_ours = np.abs(ours_by_ref[rest, o, 1] - ours_by_ref[rest, i, 1])
        t_ref = np.abs(theirs[rest, o, 1] - theirs[rest, i, 1])
        ok = np.isfinite(t_ours) & np.isfinite(t_ref)
        out.append(f"  {name} thickness: sd ours {t_ours[ok].std():.4f}, reference {t_ref[ok].std():.4f}, "
                   f"r {np.corrcoef(t_ours[ok], t_ref[ok])[0, 1]:.2f}")
    out.append("  per point, error sd (x; y) [slow / fast], the reference's eye corners:")
    for k, name in enumerate(POINT_NAMES):
        cells = []
        for axis in (0, 1):
            sd, slow, fast, _ = split_sd(ours_by_ref[:, k, axis] - theirs[:, k, axis], rest)
            cells.append(f"{sd:.4f} [{slow:.4f} / {fast:.4f}]")
        out.append(f"    {name:<18} {cells[0]}; {cells[1]}")
    if with_segments:
        out.extend(segment_lines(rest, m_ours - m_ref, z["poses"][:len(ref)] if "poses" in z.files else None))
    return out


def segment_lines(rest: np.ndarray, err: np.ndarray, poses: np.ndarray | None) -> list[str]:
    """One line per run of rest frames: its frames, width and corner-lift error means."""
    lines = ["  runs of rest frames: frames, width error, corner lift error (means), yaw, pitch (degrees)"]
    for s in segments(rest):
        pose = f"{np.nanmean(poses[s, 0]):+.1f} {np.nanmean(poses[s, 1]):+.1f}" if poses is not None else "-"
        lines.append(f"    {s[0]:>5}-{s[-1]:<5} ({len(s):>3}) {np.nanmean(err[s, 1]):+.3f} {np.nanmean(err[s, 2]):+.3f} "
                     f"{pose}")
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--work", required=True, help="a benchmarks/fidelity.py --work folder")
    ap.add_argument("--clips", default="franck,cap12_edit,cap13_edit2")
    ap.add_argument("--segments", action="store_true", help="also each run of rest frames")
    args = ap.parse_args(argv)
    if not D.available():
        print(f"shared data not found at {D.DATA}")
        return 1
    work = Path(args.work)
    for clip in args.clips.split(","):
        if not (work / f"{clip}.npz").is_file():
            print(f"rest_scatter: {clip}: no points in {work}", file=sys.stderr)
            continue
        print("\n".join(clip_report(clip, work, args.segments)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
