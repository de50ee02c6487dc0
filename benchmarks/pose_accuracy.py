"""Our head pose against the independent observer's, on a whole clip.

    python benchmarks/pose_accuracy.py franck [--observer LANDMARKS.pkl]

Extracts the clip's points, solves and filters the pose as `retarget` does (neutral =
the median of the first second), and prints the pose's spread. With `--observer`, a
landmark cache of `../shared/tools/fidelity.py` for the SOURCE clip (a pickle of
(rows, fps): per frame MediaPipe's 478 3-D landmarks or None; under
~/.cache/streamface-observer/landmarks/ after the observer has seen the clip), the
observer's yaw, pitch and roll away from the first second are computed as it does
(Umeyama on its rigid points) and compared: r and slope per angle. The observer's
image axes are y down and z away, so its yaw and roll have the opposite sign of ours.
"""
from __future__ import annotations

import argparse
import pickle
import sys
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from observer_angles import observer_angles  # noqa: E402
from streamface.model.face import load_generic  # noqa: E402
from streamface.solve.frame import FrameSolver  # noqa: E402
from streamface.temporal.head_motion import HeadMotion  # noqa: E402
from streamface.vision.extract import Extractor  # noqa: E402

def measured_points(path) -> tuple[np.ndarray, float, tuple[int, int] | None]:
    """A video's (n_frames, 26, 2) unfiltered extracted points (pixels; NaN without a
    face), as `retarget` draws the pose from; its fps and (width, height)."""
    cap = cv2.VideoCapture(str(path))
    fps = cap.get(cv2.CAP_PROP_FPS) or 25.0
    ex, pts, size = Extractor(), [], None
    while True:
        ok, f = cap.read()
        if not ok:
            break
        size = (f.shape[1], f.shape[0])
        fp = ex.process(f, len(pts) / fps)
        pts.append(fp.measured if fp.found else np.full((26, 2), np.nan))
    return np.array(pts), fps, size


def our_pose(clip: str) -> tuple[np.ndarray, float]:
    """(n_frames, 3) filtered yaw, pitch, roll (degrees; NaN before a face), and the fps."""
    pts, fps, size = measured_points(D.clip_path(clip))
    k = max(1, round(fps))
    solver = FrameSolver(np.nanmedian(pts[:k], axis=0), load_generic(), "lsq", "3d", size)
    motion, out = HeadMotion(solver.head.neutral), np.full((len(pts), 3), np.nan)
    for i, p in enumerate(pts):
        if np.isfinite(p).all(axis=1).any():
            out[i] = motion.update(solver.head.estimate_motion(p), i / fps)[:3]
    return out, fps


def observer_pose(path: Path, k: int) -> np.ndarray:
    """The observer's (n_frames, 3) yaw, pitch, roll in our signs, from its landmark cache."""
    rows, _ = pickle.load(open(path, "rb"))
    return observer_angles(rows, k)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("clip", help="a shared clip's name (franck, cap12_edit, a GRID id)")
    ap.add_argument("--observer", type=Path, help="the observer's landmark cache of the clip")
    a = ap.parse_args(argv)
    if not D.available():
        print(f"shared data not found at {D.DATA}")
        return 1
    ours, fps = our_pose(a.clip)
    print(f"{a.clip}: {len(ours)} frames; our spread (sd, degrees) yaw {np.nanstd(ours[:, 0]):.2f}, "
          f"pitch {np.nanstd(ours[:, 1]):.2f}, roll {np.nanstd(ours[:, 2]):.2f}")
    if a.observer:
        obs = observer_pose(a.observer, max(1, round(fps)))
        n = min(len(obs), len(ours))
        ok = np.isfinite(obs[:n]).all(1) & np.isfinite(ours[:n]).all(1)
        print(f"{'angle':6s} {'r':>6s} {'slope':>6s} {'obs sd':>7s} {'our sd':>7s}")
        for j, name in enumerate(("yaw", "pitch", "roll")):
            s, o = obs[:n][ok, j], ours[:n][ok, j]
            slope = np.dot(s - s.mean(), o - o.mean()) / np.dot(s - s.mean(), s - s.mean())
            print(f"{name:6s} {np.corrcoef(s, o)[0, 1]:6.2f} {slope:6.2f} {s.std():7.2f} {o.std():7.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
