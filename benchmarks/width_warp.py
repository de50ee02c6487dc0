"""How much of a widened photo's mouth the observer reads, with no mesh drawn.

    $(../shared/tools/observer-venv.sh)/bin/python benchmarks/width_warp.py \\
        [--photos astronaut.png,franck_neutral.png] [--reach 0.06,0.15,0.3,0.6]

Runs in the observer's venv (MediaPipe's face mesh as `../shared/tools/fidelity.py` runs
it, here in static mode on each image). Each photo's mouth is widened by a pure image
warp: every pixel within R eye distances of the segment between MediaPipe's mouth
corners (61, 291) moves across by the corners' motion (the right corner's at the right,
the left one's at the left, linearly between), weighted (1 - d/R)^2, for corner moves
from -0.08 to +0.12 eye distances each. Printed per photo and R: the width gain, the
observer's width change (61 to 291, eye distances) per unit of the warp's. What a
photo's drawn width can reach when the skin within R of the mouth moves with it
(docs/fidelity.md, "The skin around the mouth and the opening's corners").
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

PHOTOS = D.DATA / "photos"
MOVES = np.linspace(-0.08, 0.12, 9)       # each corner's outward move, eye distances


def landmarks(mesh, image: np.ndarray) -> np.ndarray | None:
    """MediaPipe's (478, 2) landmarks of a BGR image, pixels; None without a face."""
    h, w = image.shape[:2]
    found = mesh.process(cv2.cvtColor(image, cv2.COLOR_BGR2RGB))
    if not found.multi_face_landmarks:
        return None
    return np.array([[p.x * w, p.y * h] for p in found.multi_face_landmarks[0].landmark])


def widened(image: np.ndarray, r: np.ndarray, l: np.ndarray, eye: float, move: float, reach: float) -> np.ndarray:
    """`image` with its mouth (corners r, l, pixels) widened by `move` eye distances a corner."""
    h, w = image.shape[:2]
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    src = xx.copy()
    for _ in range(4):                          # invert x' = x + shift(x) by fixed-point steps
        s = np.clip((src - r[0]) / (l[0] - r[0]), 0.0, 1.0)
        d = np.hypot(src - (r[0] + s * (l[0] - r[0])), yy - (r[1] + s * (l[1] - r[1]))) / eye
        src = xx - move * eye * (2.0 * s - 1.0) * np.clip(1.0 - d / reach, 0.0, 1.0) ** 2
    return cv2.remap(image, src.astype(np.float32), yy, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)


def width_gain(mesh, image: np.ndarray, reach: float) -> float:
    """The observer's width change per unit of the warp's, over `MOVES`."""
    rest = landmarks(mesh, image)
    if rest is None:
        return float("nan")
    eye = float(np.linalg.norm(rest[263] - rest[33]))
    made, seen = [], []
    for move in MOVES:
        p = landmarks(mesh, widened(image, rest[61], rest[291], eye, float(move), reach))
        if p is not None:
            made.append(2.0 * move)
            seen.append(np.linalg.norm(p[291] - p[61]) / np.linalg.norm(p[263] - p[33]))
    return float(np.polyfit(made, seen, 1)[0]) if len(made) >= 3 else float("nan")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--photos", default="astronaut.png,franck_neutral.png", help="photos under ../shared/data/photos")
    ap.add_argument("--reach", default="0.06,0.15,0.3,0.6", help="comma-separated R, eye distances")
    a = ap.parse_args(argv)
    import mediapipe as mp  # the observer's venv only

    mesh = mp.solutions.face_mesh.FaceMesh(static_image_mode=True, max_num_faces=1, refine_landmarks=True)
    for name in a.photos.split(","):
        image = cv2.imread(str(PHOTOS / name))
        if image is None:
            print(f"width_warp: cannot read {PHOTOS / name}", file=sys.stderr)
            return 2
        gains = [f"R {r}: {width_gain(mesh, image, float(r)):.2f}" for r in a.reach.split(",")]
        print(f"{name}: width gain " + ", ".join(gains))
    return 0


if __name__ == "__main__":
    sys.exit(main())
