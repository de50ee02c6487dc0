"""Extraction accuracy against the reference landmarks of every shared clip.

    python benchmarks/accuracy_extract.py [--clips a,b] [--max-frames N] [--points] [--measures]
                                          [--line-local-end] [--swap] [--no-lip-gap] [--no-mouth-rows]
                                          [--no-open-corners] [--no-settle] [--no-line-local-end] [--no-closed-valley]
    python benchmarks/accuracy_extract.py --measure-offsets     # parts.POINT_OFFSETS
    python benchmarks/accuracy_extract.py --cross-validate      # offsets from the other subjects

Prints per clip: frames, the fraction of reference-found frames where we found the
face, median and mean per-frame NME (mean point distance / reference outer-eye
distance) overall and the median per part, the median frame-to-frame motion of our
points (pixels) where the reference is still, the median time per frame (ms, with
decoding excluded; the clips' own sizes), the Haar acquisitions, and the blink
agreement of our blink tracker with the human labels of franck.mp4
(benchmarks/eyes.py scores the eyes over whole clips). With --measures, also each
clip's stage (a) of benchmarks/fidelity.py: r / slope of the observer's five measures
(mouth open, width, corner lift, brows) of our points against the reference's, the
extractor alone (fidelity.py's (a) rows, without its pipeline pass and render). With
--swap, also the mouth's three measures' r with each group of our mouth points (`SWAPS`)
replaced by the reference's: which points carry each measure's loss.
"""
from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from streamface.points import PARTS, POINT_NAMES, mirror_name  # noqa: E402
from streamface.temporal.blink import BlinkTracker, blink_events  # noqa: E402
from streamface.vision.extract import LID_COLUMNS, Extractor  # noqa: E402
from fidelity_options import add_extractor_options, extractor_keywords  # noqa: E402


def run_clip(name: str, max_frames: int | None, extractor_args: dict | None = None):
    ref = D.reference(name)
    cap = cv2.VideoCapture(str(D.clip_path(name)))
    ex = Extractor(**(extractor_args or {}))
    fps = float(ref["fps"])
    r_all = D.reference_points(ref, POINT_NAMES)
    pts, found, ear, times, pairs = [], [], [], [], []
    i = 0
    while max_frames is None or i < max_frames:
        ok, frame = cap.read()
        if not ok:
            break
        t0 = time.perf_counter()
        fp = ex.process(frame, i / fps)
        times.append(time.perf_counter() - t0)
        if fp.found and i < len(r_all) and np.isfinite(r_all[i]).all():
            # reference minus ours in the tracker's model frame, for --measure-offsets
            pairs.append((ex.similarity.to_model(r_all[i]), ex.similarity.to_model(fp.points)))
        pts.append(fp.points)
        found.append(fp.found)
        ear.append(fp.ear)
        i += 1
    pts, found, ear = np.array(pts), np.array(found), np.array(ear)
    n = len(pts)
    r26 = r_all[:n]
    rfound = ref["found"][:n]
    per_frame, per_point = D.nme(pts, r26, POINT_NAMES)
    ok = found & rfound
    row = {"clip": name, "frames": n, "found": (found & rfound).sum() / max(rfound.sum(), 1),
           "nme_median": np.nanmedian(per_frame[ok]) if ok.any() else np.nan,
           "nme_mean": np.nanmean(per_frame[ok]) if ok.any() else np.nan,
           "ms_median": 1000 * np.median(times), "acquisitions": ex.acquisitions, "errors": ex.errors,
           "last_error": ex.last_error}
    # jitter on still stretches: our frame-to-frame point motion where the reference
    # points move less than 0.3 px (median over those point-frames), in pixels
    ref_step = np.linalg.norm(np.diff(r26, axis=0), axis=2)
    our_step = np.linalg.norm(np.diff(pts, axis=0), axis=2)
    still = (ref_step < 0.3) & ok[1:, None] & ok[:-1, None] & np.isfinite(our_step)
    row["jitter_px"] = float(np.median(our_step[still])) if still.any() else np.nan
    for part, idx in PARTS.items():
        row[part] = np.nanmedian(np.nanmean(per_point[ok][:, list(idx)], axis=1)) if ok.any() else np.nan
    row["ear"] = ear
    # how our eye aspect ratio follows the reference's (both eyes' mean, found frames)
    ours_ear, ref_ear = np.nanmean(ear, axis=1), np.nanmean(ref["ear"][:n], axis=1)
    both = ok & np.isfinite(ours_ear) & np.isfinite(ref_ear)
    row["ear_corr"] = float(np.corrcoef(ours_ear[both], ref_ear[both])[0, 1]) if both.sum() > 2 else np.nan
    row["finder_offsets"] = finder_offsets(np.array(pairs).reshape(-1, 2, len(POINT_NAMES), 2))
    row["per_point"] = np.nanmedian(per_point[ok], axis=0) if ok.any() else None
    row["points"] = pts
    return row


def blink_agreement(ear: np.ndarray, fps: float) -> str:
    """The product's blink tracker (temporal.blink) run on our (frames, 2) EAR, against
    franck's human labels over the frames they cover."""
    labels = D.DATA / "blinks" / "franck_blinks.csv"
    rows = [line.split(",") for line in labels.read_text().splitlines()[1:] if line.strip()]
    truth = [(int(a), int(b)) for _, a, b in rows]
    lo, hi = 2, 289
    bt = BlinkTracker()
    for i, e in enumerate(ear):
        bt.update(e, i / fps)
    ev = [(round(e.start_s * fps), round(e.end_s * fps) - 1) for e in blink_events(tuple(e.events for e in bt.eyes))]
    ev = [(a, b) for a, b in ev if lo <= a <= hi]
    hit = sum(any(a <= tb and b >= ta for a, b in ev) for ta, tb in truth)
    false = sum(not any(a <= tb and b >= ta for ta, tb in truth) for a, b in ev)
    return f"{hit}/{len(truth)} labelled blinks detected, {false} false detections (frames {lo}-{hi})"


def finder_offsets(pairs: np.ndarray) -> tuple[np.ndarray, float]:
    """From (frames, 2, 26, 2) reference and own points in the tracker's model frame
    (run with zero offsets): the median offset of every point (26, 2), the lower lids'
    y left out, and the lower lids' gain: the median of the reference's extra drop
    below our lower-lid point divided by our opening of that column."""
    if len(pairs) == 0:
        return np.zeros((len(POINT_NAMES), 2)), 0.0
    ref, our = pairs[:, 0], pairs[:, 1]
    off = np.nanmedian(ref - our, axis=0)
    ratios = []
    for upper, lower in LID_COLUMNS:
        h = our[:, upper, 1] - our[:, lower, 1]
        ok = h > 0.005
        ratios.append((our[ok, lower, 1] - ref[ok, lower, 1]) / h[ok])
        off[lower, 1] = 0.0
    ratios = np.concatenate(ratios)
    return off, float(np.nanmedian(ratios)) if ratios.size else 0.0


def subject(clip: str) -> str:
    """The person in a clip (the two cap clips show the same man)."""
    return "cap" if clip.startswith("cap") else clip


def pooled_offsets(per_clip: dict[str, tuple[np.ndarray, float]]) -> dict:
    """Extractor arguments from clips' finder offsets: the median over clips, each
    mirrored pair averaged, and the median lower-lid gain."""
    med = np.median(np.array([o for o, _ in per_clip.values()]), axis=0)
    mirror = [POINT_NAMES.index(mirror_name(n)) for n in POINT_NAMES]
    return {"offsets": 0.5 * (med + med[mirror] * [-1.0, 1.0]),
            "lid_gain": float(np.median([g for _, g in per_clip.values()]))}


def print_row(r: dict, points: bool) -> None:
    print(f"{r['clip']:<16}{r['frames']:>7}{100 * r['found']:>7.1f}%{100 * r['nme_median']:>8.2f}%"
          f"{100 * r['nme_mean']:>6.2f}%{100 * r['brows']:>6.2f}%{100 * r['eyes']:>6.2f}%"
          f"{100 * r['nose']:>6.2f}%{100 * r['mouth']:>6.2f}%{r['jitter_px']:>7.2f}{r['ms_median']:>6.2f}"
          f"{r['acquisitions']:>5}{r['ear_corr']:>7.2f}", flush=True)
    if r["errors"]:
        print(f"   {r['errors']} frames raised inside the extractor: {r.get('last_error', '')}")
    if points and r["per_point"] is not None:
        print("   " + " ".join(f"{n}={100 * e:.1f}" for n, e in zip(POINT_NAMES, r["per_point"])))


def _agreement(ref: np.ndarray, pts: np.ndarray) -> dict:
    """fidelity.py's measures of (K, 26, 2) pixels `pts` against the reference's `ref`:
    {measure: {"r", "slope", ...}}."""
    from fidelity_stages import normalised
    from streamface.solve.measures import agreement, expression_measures

    return agreement(expression_measures(normalised(ref)), expression_measures(normalised(pts)))


def stage_a(name: str, pts: np.ndarray) -> str:
    """fidelity.py's stage (a) of one clip's points (K, 26, 2) pixels: r / slope per measure."""
    from fidelity_table import FIVE

    ag = _agreement(D.reference_points(D.reference(name), POINT_NAMES)[:len(pts)].astype(float), pts)
    cells = " ".join(f"{m} {ag[m]['r']:.2f} / {ag[m]['slope']:.2f}" for m in FIVE)
    return f"   stage (a): {cells}; mean r (5) {np.mean([ag[m]['r'] for m in FIVE]):.2f}"


#: --swap's groups of mouth points, each replaced by the reference's in turn
SWAPS = {"corners": ("mouth_r_corner", "mouth_l_corner"), "outer lips": ("lip_upper_outer", "lip_lower_outer"),
         "inner lips": ("lip_upper_inner", "lip_lower_inner"), "upper outer": ("lip_upper_outer",),
         "lower outer": ("lip_lower_outer",)}


def swapped(name: str, pts: np.ndarray) -> str:
    """Stage (a)'s mouth open, width and corner lift r of one clip's points (K, 26, 2)
    pixels as they are and with each `SWAPS` group set to the reference's."""
    ref = D.reference_points(D.reference(name), POINT_NAMES)[:len(pts)].astype(float)
    cells = []
    for group, names in (("ours", ()), *SWAPS.items()):
        q = pts.copy()
        idx = [POINT_NAMES.index(n) for n in names]
        q[:, idx] = ref[:, idx]
        ag = _agreement(ref, q)
        cells.append(f"{group} " + " ".join(f"{ag[m]['r']:.2f}" for m in ("mouth_open", "mouth_width", "corner_lift")))
    return "   open / width / corner lift r, reference's: " + " | ".join(cells)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clips", help="comma-separated clip names (default: all)")
    ap.add_argument("--max-frames", type=int)
    ap.add_argument("--points", action="store_true", help="also print the median error of every point")
    ap.add_argument("--measures", action="store_true", help="also print each clip's stage (a) of fidelity.py")
    ap.add_argument("--measure-offsets", action="store_true",
                    help="measure the finders' offsets from the reference (for parts.POINT_OFFSETS)")
    ap.add_argument("--cross-validate", action="store_true",
                    help="score each clip with offsets measured on the other subjects' clips only")
    add_extractor_options(ap)
    ap.add_argument("--swap", action="store_true",
                    help="also the mouth's measures with each group of our mouth points set to the reference's")
    args = ap.parse_args(argv)
    # a frame or point the reference has no landmark for scores NaN, as meant; not a warning each time
    warnings.filterwarnings("ignore", "Mean of empty slice", RuntimeWarning)
    if not D.available():
        print(f"shared data not found at {D.DATA}")
        return 1
    names = args.clips.split(",") if args.clips else D.clip_names()
    zero = {"offsets": np.zeros((len(POINT_NAMES), 2)), "lid_gain": 0.0}
    if args.measure_offsets or args.cross_validate:
        raw = {name: run_clip(name, args.max_frames, zero)["finder_offsets"] for name in names}
        if args.measure_offsets:
            pooled = pooled_offsets(raw)
            print("POINT_OFFSETS = np.array([")
            for n, (dx, dy) in zip(POINT_NAMES, pooled["offsets"]):
                print(f"    ({dx:+.4f}, {dy:+.4f}),  # {n}")
            print("])")
            print(f"LOWER_LID_GAIN = {pooled['lid_gain']:.3f}")
            return 0
        print("offsets measured on the other subjects' clips only")
    hdr = (f"{'clip':<16}{'frames':>7}{'found':>8}{'NME med':>9}{'mean':>7}{'brows':>7}{'eyes':>7}{'nose':>7}"
           f"{'mouth':>7}{'jitter':>7}{'ms':>6}{'acq':>5}{'EAR r':>7}")
    print(hdr)
    print("-" * len(hdr))
    rows = []
    for name in names:
        extractor_args = extractor_keywords(args)
        if args.cross_validate:
            others = {k: v for k, v in raw.items() if subject(k) != subject(name)}
            extractor_args = {**(extractor_args or {}), **pooled_offsets(others)}
        r = run_clip(name, args.max_frames, extractor_args)
        rows.append(r)
        print_row(r, args.points)
        if args.measures:
            print(stage_a(name, r["points"]))
        if args.swap:
            print(swapped(name, r["points"]))
    if "franck" in names:
        r = next(r for r in rows if r["clip"] == "franck")
        print("blinks (franck):", blink_agreement(r["ear"], float(D.reference("franck")["fps"])))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
