"""What the observer can score of the eyes at best: a clip against a copy of itself, and
a run's target with its lids driven by the observer's own reading of the source.

    python benchmarks/eye_ceiling.py copy CLIP [--scales 1,0.55] [--canvas 512x512] [--work DIR]
    python benchmarks/eye_ceiling.py oracle DIR F.json [--runs a,b] [--gains 1,2] [--still]

`copy`: the clip (a name under ``../shared/data/clips``, e.g. swiz3n, or a path) shrunk by
each scale and centred on a grey canvas, written as our video writer writes the output, and
scored by the observer against the clip (``tools/README.md``'s ceiling: what the observer's
own noise and the encoding leave of each measure). `oracle`: in `benchmarks/fidelity.py`'s
--work DIR (and its --json F.json, which clip and photo each run is), each run's target
drawn again from its stored parameters and head poses with both lid channels replaced by
`closure_of` of the observer's own source series over its first second's median, its
deviation times each gain (`--still`: without the head's motion), and observed: what the
drawing can show when the channel is as right as the observer's reading of the source
(the observer's noise in that reading is then in both series, so it is an upper bound).
Prints, per video, each eye's r / slope and the closed shares.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from streamface import params as P  # noqa: E402
from streamface.io.video import VideoWriter  # noqa: E402
from streamface.pipeline.playback import write_video  # noqa: E402
from streamface.render.target_renderer import TargetRenderer  # noqa: E402
from streamface.target import load_target  # noqa: E402
from streamface.temporal.blink import closure_of  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fidelity_observer import observe, observer_python  # noqa: E402

EYES = (("orbicularis_oculi_r", "eye_open_r"), ("orbicularis_oculi_l", "eye_open_l"))


def canvas_copy(frame: np.ndarray, scale: float, size: tuple[int, int], grey: int = 40) -> np.ndarray:
    """(H, W, 3) uint8: `frame` (h, w, 3) resized by `scale` and centred on a grey canvas of
    `size` (W, H) pixels, cut where it overhangs."""
    w, h = size
    s = cv2.resize(frame, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
    out = np.full((h, w, 3), grey, np.uint8)
    y0, x0 = (h - s.shape[0]) // 2, (w - s.shape[1]) // 2
    ys, xs, sy, sx = max(y0, 0), max(x0, 0), max(-y0, 0), max(-x0, 0)
    hh, ww = min(h - ys, s.shape[0] - sy), min(w - xs, s.shape[1] - sx)
    out[ys:ys + hh, xs:xs + ww] = s[sy:sy + hh, sx:sx + ww]
    return out


def oracle_lids(params: np.ndarray, eyes: np.ndarray, calib: int, gain: float = 1.0) -> np.ndarray:
    """(K, 22) `params` with both lid channels from `eyes` (K, 2), the observer's EAR of
    the source per frame (right, left; NaN where unseen: the lid open): `closure_of` of
    1 - gain * (1 - EAR / its median over the first `calib` frames)."""
    out = np.array(params, dtype=float, copy=True)
    for k, (channel, _) in enumerate(EYES):
        s = eyes[:len(out), k]
        level = np.nanmedian(s[:calib])
        out[:len(s), P.CHANNEL_INDEX[channel]] = [closure_of(1.0 - gain * (1.0 - x / level)) if np.isfinite(x)
                                                  else 0.0 for x in s]
    return out


def eye_row(label: str, scores: dict) -> str:
    """One printed row of the observer's eye scores."""
    if "error" in scores:
        return f"| {label} | observer failed: {scores['error']} | | |"
    cells = [f"{scores[m]['r']:.2f} / {scores[m]['slope']:.2f}" for _, m in EYES]
    closed = scores.get("eye_closed_frac", {})
    return (f"| {label} | {cells[0]} | {cells[1]} | {100 * closed.get('source', np.nan):.1f}% / "
            f"{100 * closed.get('output', np.nan):.1f}% | {scores.get('mean_r', np.nan):.2f} |")


def run_copy(args, py: Path) -> None:
    """The `copy` ceiling: each scale's copy written and observed."""
    clip = Path(args.clip) if Path(args.clip).is_file() else D.clip_path(args.clip)
    w, h = (int(v) for v in args.canvas.lower().split("x"))
    for scale in (float(v) for v in args.scales.split(",")):
        video = Path(args.work) / f"{clip.stem}-copy-{scale:g}.mp4"
        cap = cv2.VideoCapture(str(clip))
        with VideoWriter(video, w, h, cap.get(cv2.CAP_PROP_FPS)) as sink:
            while True:
                ok, frame = cap.read()
                if not ok:
                    break
                sink.write(canvas_copy(cv2.cvtColor(frame, cv2.COLOR_BGR2RGB), scale, (w, h)))
        print(eye_row(f"{clip.stem} x{scale:g} on {w}x{h}", observe(py, clip, video, video.with_suffix(".json"))),
              flush=True)


def run_oracle(args, py: Path) -> None:
    """The `oracle` ceiling: each run's target drawn with the observer's source lids."""
    work = Path(args.work)
    runs = json.loads(Path(args.runs_json).read_text())
    for name in (args.runs.split(",") if args.runs else list(runs)):
        clip = runs[name]["clip"]
        res = dict(np.load(work / f"{clip}.npz"))
        z = np.load(work / f"{clip}.observer-series.npz")
        keys = [str(k) for k in z["keys"]]
        eyes = z["measures"][:, [keys.index(m) for _, m in EYES]]
        target = load_target(D.DATA / "photos" / runs[name]["target"])
        for gain in (float(v) for v in args.gains.split(",")):
            video = work / f"{name}.oracle-{gain:g}{'-still' if args.still else ''}.mp4"
            rows = oracle_lids(res["params"], eyes, max(1, round(float(res["fps"]))), gain)
            write_video(rows, video, TargetRenderer(None, target, samples=4), float(res["fps"]), name,
                        progress=False, poses=None if args.still else res.get("poses"))
            scores = observe(py, D.clip_path(clip), video, video.with_suffix(".json"))
            print(eye_row(f"{name} gain {gain:g}{' still' if args.still else ''}", scores), flush=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="mode", required=True)
    c = sub.add_parser("copy", help="the clip against a shrunk copy of itself")
    c.add_argument("clip")
    c.add_argument("--scales", default="1,0.55")
    c.add_argument("--canvas", default="512x512")
    c.add_argument("--work", default=".")
    o = sub.add_parser("oracle", help="a fidelity run's target with the observer's source lids")
    o.add_argument("work")
    o.add_argument("runs_json")
    o.add_argument("--runs", default=None)
    o.add_argument("--gains", default="1")
    o.add_argument("--still", action="store_true", help="without the head's motion")
    args = ap.parse_args(argv)
    py = observer_python()
    if py is None or not D.available():
        print("eye_ceiling: needs the shared data and the observer venv (../shared/tools/observer-venv.sh)",
              file=sys.stderr)
        return 2
    print("| video | eye r right (r / slope) | left | closed: source / output | mean r (all) |")
    print("|---|---|---|---|---|")
    (run_copy if args.mode == "copy" else run_oracle)(args, py)
    return 0


if __name__ == "__main__":
    sys.exit(main())
