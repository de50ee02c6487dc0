"""Where the observer puts the mouth's and chin's landmarks as the source's mouth opens.

    $(../shared/tools/observer-venv.sh)/bin/python benchmarks/mouth_landmarks.py SOURCE.mp4 OUT.mp4 [OUT2.mp4 ...]

Runs in the observer's venv (MediaPipe's landmarks of `../shared/tools/fidelity.py`,
cached there). Each video's frames are frontalised to its first second's median pose,
as the observer scores them, and put in the eyes' frame (x right, y down, units of
the eye distance). Per video, printed: each landmark's y (and the corners' x, the
width and the corner lift) per unit of the SOURCE's inner opening (landmark 14 less
13), a least-squares slope over the frames both videos show a face. A render that
reads as the source moves each landmark as far: the corners (61, 291), the outer lips
(0, 17), the inner lips (13, 14), under the lip (18, 200) and the chin (152).
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "shared" / "tools"))
import fidelity as F  # noqa: E402  (the observer's own module, in its venv)

#: The landmarks whose y is followed (MediaPipe's face-mesh indices).
LANDMARKS = (61, 291, 0, 17, 13, 14, 18, 200, 152)
COLUMNS = [*(str(i) for i in LANDMARKS), "lift", "x61", "x291", "width"]


def eye_frame_series(path: str) -> np.ndarray:
    """(frames, len(COLUMNS)) of one video, eye distances; NaN where no face is found."""
    rows, fps = F.track(path)
    calib = [r for r in rows[:max(1, int(round(fps)))] if r is not None]
    if not calib:
        raise SystemExit(f"{path}: no face in the first second")
    ref = np.median(np.array(calib), 0)
    out = np.full((len(rows), len(COLUMNS)), np.nan)
    for k, r in enumerate(rows):
        if r is None:
            continue
        s, R, t = F.umeyama(r[F.RIGID], ref[F.RIGID])
        p = ((s * (R @ r.T)).T + t)[:, :2]
        a, b = p[33], p[263]
        ed = np.linalg.norm(b - a)
        ex = (b - a) / ed
        ey = np.array([-ex[1], ex[0]])
        x, y = (p - (a + b) / 2) @ ex / ed, (p - (a + b) / 2) @ ey / ed
        m = F.measures(p)
        out[k] = [*y[list(LANDMARKS)], m["corner_lift"], x[61], x[291], m["mouth_width"]]
    return out


def slopes(opening: np.ndarray, series: np.ndarray) -> np.ndarray:
    """Least-squares slope (len(COLUMNS),) of each column of `series` (K, C) on `opening` (K,)."""
    u = opening - opening.mean()
    return (u @ (series - series.mean(0))) / max(float(u @ u), 1e-12)


def main(argv: list[str]) -> int:
    """Print the slopes table of the source and each output (see the module's docstring)."""
    if len(argv) < 2:
        print("usage: mouth_landmarks.py SOURCE.mp4 OUT.mp4 [OUT2.mp4 ...]", file=sys.stderr)
        return 2
    videos = [eye_frame_series(p) for p in argv]
    n = min(len(v) for v in videos)
    source = videos[0][:n]
    opening = source[:, LANDMARKS.index(14)] - source[:, LANDMARKS.index(13)]
    print(f"per unit of the source's opening (14 - 13): {' '.join(f'{c:>6s}' for c in COLUMNS)}")
    for name, v in zip(["source", *argv[1:]], videos):
        ok = np.isfinite(v[:n]).all(1) & np.isfinite(source).all(1)
        print(f"{name[-40:]:>40s} {' '.join(f'{s:+6.2f}' for s in slopes(opening[ok], v[:n][ok]))}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
