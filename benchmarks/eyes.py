"""The eyes over whole clips: openness, closures and blinks against the references.

    python benchmarks/eyes.py [--clips franck,cap12_edit,cap13_edit2] [--lids window|blob] [--series DIR]
                              [--no-pair-eyes] [--register-lids] [--eye-below-brow] [--lash-trace]
                              [--closure-corners]

Per clip, over every frame: our eye aspect ratio against the reference's (Pearson r
per eye, found frames): the extractor's, and as the blink tracker reads the two eyes
together (`temporal.blink.EyePair`, what the lids are drawn from; `--no-pair-eyes`: each
eye on its own, then the two columns agree); the share of eye-frames closed (EAR under 0.6 of that eye's
clip median, the rule of the reference's `blink_pseudo`) in ours and in the
reference; the share of frames with our blink flag on (either eye); our blink
events (both eyes, `temporal.blink`) against the reference's closure flags
(`blink_pseudo` runs) over the whole clip, and on franck.mp4 against the human
labels of frames 2-289. An event matches one of the other side if they overlap
(within one frame). `--series DIR` also writes each clip's per-frame series
(`DIR/<clip>.eyes.npz`: our EAR, the reference's, our blink flags) for a closer look.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from streamface.temporal.blink import PAIR_NOISE, BlinkTracker, blink_events  # noqa: E402
from streamface.vision.extract import Extractor  # noqa: E402

CLIPS = ("franck", "cap12_edit", "cap13_edit2")
CLOSURE_CORNERS = False                # --closure-corners: Extractor(closure_corners=True)
HUMAN = (2, 289)                       # franck frames the human labels cover


def runs(flags: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) frame of each run of True."""
    f = np.r_[False, np.asarray(flags, bool), False]
    d = np.flatnonzero(np.diff(f.astype(int)))
    return [(int(a), int(b) - 1) for a, b in zip(d[::2], d[1::2])]


def match(ours: list[tuple[int, int]], theirs: list[tuple[int, int]], slack: int = 1) -> dict:
    """Precision, recall and F1 of event lists of (first, last) frames, by overlap."""
    hit = lambda a, b: a[0] <= b[1] + slack and b[0] <= a[1] + slack  # noqa: E731
    tp_ours = sum(any(hit(a, b) for b in theirs) for a in ours)
    tp_theirs = sum(any(hit(b, a) for a in ours) for b in theirs)
    p = tp_ours / len(ours) if ours else float("nan")
    r = tp_theirs / len(theirs) if theirs else float("nan")
    f1 = 2 * p * r / (p + r) if ours and theirs and p + r > 0 else float("nan")
    return {"n_ours": len(ours), "n_theirs": len(theirs), "precision": p, "recall": r, "f1": f1}


#: More `Extractor` keyword arguments (`--eye-below-brow`, `--lash-trace`).
EXTRACTOR: dict = {}


def track(name: str, lids: str, pair: bool = True, register: bool = False) -> dict:
    """Run the extractor and the blink tracker over a whole clip."""
    ref = D.reference(name)
    fps = float(ref["fps"])
    cap = cv2.VideoCapture(str(D.clip_path(name)))
    ex = Extractor(lids=lids, register_lids=register, closure_corners=CLOSURE_CORNERS, **EXTRACTOR)
    bt = BlinkTracker(pair_noise=PAIR_NOISE if pair else 0.0)
    ear, flag, paired = [], [], []
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        t = len(ear) / fps
        fp = ex.process(frame, t)
        ear.append(fp.ear)
        flag.append(bt.update(fp.ear, t)[1])
        paired.append(bt.ear)
    events = [(round(e.start_s * fps), round(e.end_s * fps) - 1)
              for e in blink_events(tuple(e.events for e in bt.eyes))]
    return {"ear": np.array(ear), "paired": np.array(paired), "flag": np.array(flag), "events": events, "ref": ref}


def closed_share(ear: np.ndarray) -> float:
    """Share of eye-frames under 0.6 of that eye's clip median."""
    ok = np.isfinite(ear)
    return float((ear < 0.6 * np.nanmedian(ear, axis=0)).sum() / max(ok.sum(), 1))


def score(name: str, lids: str, series: Path | None = None, pair: bool = True, register: bool = False) -> dict:
    tr = track(name, lids, pair, register)
    ear, ref = tr["ear"], tr["ref"]
    n = len(ear)
    r_ear = ref["ear"][:n]
    if series is not None:
        series.mkdir(parents=True, exist_ok=True)
        np.savez(series / f"{name}.eyes.npz", ear=ear, paired=tr["paired"], ref_ear=r_ear, flag=tr["flag"])
    row = {"clip": name, "frames": n}
    for k, side in enumerate("rl"):
        for key, ours in (("r", ear), ("paired_r", tr["paired"])):
            ok = np.isfinite(ours[:, k]) & np.isfinite(r_ear[:, k])
            row[f"{key}_{side}"] = float(np.corrcoef(ours[ok, k], r_ear[ok, k])[0, 1])
    row["closed"], row["closed_ref"] = closed_share(ear), closed_share(r_ear)
    row["flag"] = float(tr["flag"].any(axis=1).mean())
    row["flag_ref"] = float(ref["blink_pseudo"][:n].mean())
    row["vs_ref"] = match(tr["events"], runs(ref["blink_pseudo"][:n]))
    if name == "franck":
        labels = np.loadtxt(D.DATA / "blinks" / "franck_blinks.csv", delimiter=",", skiprows=1, dtype=int)
        within = [e for e in tr["events"] if HUMAN[0] <= e[0] <= HUMAN[1]]
        row["vs_human"] = match(within, [(int(a), int(b)) for _, a, b in np.atleast_2d(labels)])
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clips", default=",".join(CLIPS))
    ap.add_argument("--lids", default="window", choices=("window", "blob"))
    ap.add_argument("--series", default=None, help="write each clip's per-frame series to this folder")
    ap.add_argument("--no-pair-eyes", action="store_true", help="the blink tracker reads each eye on its own")
    ap.add_argument("--closure-corners", action="store_true",
                    help="the outer eye corners held while both eyes read closed (Extractor(closure_corners=True))")
    ap.add_argument("--register-lids", action="store_true",
                    help="an open eye's lid edges from its registered window (`eyes.REGISTER_LIDS`)")
    ap.add_argument("--eye-below-brow", nargs="?", const=True, default=False, type=float, metavar="RATIO",
                    help="Extractor(eye_below_brow=True, or the gate's RATIO)")
    ap.add_argument("--lash-trace", action="store_true", help="Extractor(lash_trace=True)")
    args = ap.parse_args(argv)
    EXTRACTOR.update({k: getattr(args, k) for k in ("eye_below_brow", "lash_trace") if getattr(args, k) is not False})
    if not D.available():
        print(f"shared data not found under {D.DATA}", file=sys.stderr)
        return 1
    print("| clip | frames | EAR r (right, left) | paired EAR r (right, left) | closed: ours / reference | blink flag on: ours / "
          "reference's closure flag | events vs reference's closure flags P / R / F1 (n ours, n theirs) "
          "| vs human labels P / R / F1 |")
    print("|---|---|---|---|---|---|---|---|")
    global CLOSURE_CORNERS
    CLOSURE_CORNERS = args.closure_corners
    for name in args.clips.split(","):
        r = score(name, args.lids, Path(args.series) if args.series else None, not args.no_pair_eyes, args.register_lids)
        v = r["vs_ref"]
        h = r.get("vs_human")
        human = f"{h['precision']:.2f} / {h['recall']:.2f} / {h['f1']:.2f}" if h else ""
        print(f"| {name} | {r['frames']} | {r['r_r']:.2f}, {r['r_l']:.2f} | {r['paired_r_r']:.2f}, "
              f"{r['paired_r_l']:.2f} | {100 * r['closed']:.1f}% / "
              f"{100 * r['closed_ref']:.1f}% | {100 * r['flag']:.1f}% / {100 * r['flag_ref']:.1f}% | "
              f"{v['precision']:.2f} / {v['recall']:.2f} / {v['f1']:.2f} ({v['n_ours']}, {v['n_theirs']}) | "
              f"{human} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
