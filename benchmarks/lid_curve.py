"""The target's lids as the observer sees them: its eye openness against the lid channel.

    python benchmarks/lid_curve.py [--targets generic,astronaut.png,obama.jpg] [--work DIR]
                                   [--levels -0.5,0,0.2,...] [--hold 8] [--reuse] [--no-shut-eyes]
                                   [--no-eye-stretch] [--eye-corners valley|blob]
                                   [--shut-mask whole|touching]

Per target (a photo under ``../shared/data/photos`` or ``generic``, the shaded generic
model) a still head is rendered with both eyelid channels held at each level for
`--hold` frames, after one second at 0 (the observer's calibration); the observer
(``../shared/tools/fidelity.py``'s landmarks through ``observer_series.py``, in its own
venv) reads each eye's aspect ratio, and the table gives, per level, the median of the
last half of its held frames over the EAR at 0 (per eye, right / left). A lid that closes
fully reads as a real blink does: franck's closed source frames read 0.11-0.21 of the
open EAR, and the observer counts an eye closed under 0.6 of its open EAR (its 90th
percentile over a clip).
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from streamface import params as P  # noqa: E402
from streamface.pipeline.playback import write_video  # noqa: E402
from streamface.render.target_renderer import TargetRenderer  # noqa: E402
from streamface.target import EYE_CORNER_WAYS, load_target  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fidelity_observer import observer_python  # noqa: E402

TARGETS = ("generic", "astronaut.png", "obama.jpg", "franck_neutral.png", "sbia1a_neutral.png")
LEVELS = (-0.5, 0.0, 0.2, 0.4, 0.6, 0.7, 0.8, 0.9, 1.0)
FPS = 25.0
EYES = [P.CHANNEL_INDEX["orbicularis_oculi_r"], P.CHANNEL_INDEX["orbicularis_oculi_l"]]


def sweep_rows(levels, hold: int) -> tuple[np.ndarray, list[slice]]:
    """(K, 22) parameter rows: one second at 0, then each level held `hold` frames;
    and the slice of each level's last half."""
    calib = int(FPS)
    rows = [np.zeros(P.N_CHANNELS) for _ in range(calib)]
    spans = []
    for c in levels:
        start = len(rows)
        for _ in range(hold):
            p = np.zeros(P.N_CHANNELS)
            p[EYES] = c
            rows.append(p)
        spans.append(slice(start + hold // 2, start + hold))
    return np.array(rows), spans


def observe_series(py: Path, video: Path, out: Path) -> np.ndarray:
    """(K, 2) the observer's EAR of each eye per frame (NaN where no face)."""
    script = Path(__file__).with_name("observer_series.py")
    done = subprocess.run([str(py), str(script), str(video), str(out)], capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"lid_curve: the observer failed on {video}: {done.stderr.strip()[-300:]}")
    z = np.load(out)
    keys = [str(k) for k in z["keys"]]
    return z["measures"][:, [keys.index("eye_open_r"), keys.index("eye_open_l")]]


def curve(name: str, levels, hold: int, work: Path, py: Path, reuse: bool, shut_eyes: bool = True,
          eye_stretch: bool = True, eye_corners: str | None = None, shut_mask: str = "whole") -> np.ndarray:
    """(len(levels), 2) the observer's EAR per level over its EAR at 0, right and left."""
    video = work / f"lids-{Path(name).stem}.mp4"
    rows, spans = sweep_rows(levels, hold)
    if not (reuse and video.is_file()):
        target = None if name == "generic" else load_target(D.DATA / "photos" / name, eye_corners=eye_corners)
        renderer = TargetRenderer(None, target, samples=4, shut_eyes=shut_eyes, eye_stretch=eye_stretch,
                                 shut_mask=shut_mask)
        write_video(rows, video, renderer, FPS, name, progress=False)
    ear = observe_series(py, video, work / f"lids-{Path(name).stem}.npz")
    at = np.array([np.nanmedian(ear[s], axis=0) for s in spans])
    base = np.nanmedian(ear[:int(FPS)], axis=0)
    return at / base


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--targets", default=",".join(TARGETS))
    ap.add_argument("--levels", default=",".join(f"{c:g}" for c in LEVELS))
    ap.add_argument("--hold", type=int, default=8, help="frames each level is held")
    ap.add_argument("--work", default=str(Path(os.environ.get("TMPDIR", "/tmp")) / "streamface-lids"))
    ap.add_argument("--no-shut-eyes", action="store_true", help="without the shut-eye image (render.closed_lids)")
    ap.add_argument("--no-eye-stretch", action="store_true",
                    help="the eyeballs as the photo shows them, however wide the lids open (render.eye_stretch)")
    ap.add_argument("--reuse", action="store_true", help="re-observe videos already in --work")
    ap.add_argument("--eye-corners", choices=EYE_CORNER_WAYS, default=None,
                    help="load_target's eye_corners (streamface.target.EYE_CORNERS, blob; valley: vision.photo_eyes)")
    ap.add_argument("--shut-mask", choices=("whole", "touching"), default="whole",
                    help="which photo eye pixels the shut-eye image fills (render.closed_lids.MASKS; whole: the default)")
    args = ap.parse_args(argv)
    if not D.available():
        print(f"lid_curve: no shared data at {D.DATA}", file=sys.stderr)
        return 2
    py = observer_python()
    if py is None:
        print("lid_curve: the observer venv is not built; run ../shared/tools/observer-venv.sh", file=sys.stderr)
        return 2
    levels = [float(x) for x in args.levels.split(",")]
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    print("| target | eye | " + " | ".join(f"{c:g}" for c in levels) + " |")
    print("|---|---|" + "---|" * len(levels))
    for name in args.targets.split(","):
        ratio = curve(name, levels, args.hold, work, py, args.reuse, not args.no_shut_eyes,
                      not args.no_eye_stretch, args.eye_corners, args.shut_mask)
        for k, side in enumerate(("right", "left")):
            print(f"| {name} | {side} | " + " | ".join(f"{v:.2f}" for v in ratio[:, k]) + " |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
