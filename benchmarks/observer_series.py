"""The observer's own measure series of a video, for the fidelity benchmark's stages.

    $(../shared/tools/observer-venv.sh)/bin/python benchmarks/observer_series.py VIDEO OUT.npz

Runs in the observer's venv (MediaPipe; never one of streamface's dependencies): the
landmarks of `../shared/tools/fidelity.py` (cached there), each frame aligned to its
calibration pose (the first second) as the observer does, and its measures taken.
Writes `measures` (K, 7) in the observer's units with `keys` naming the columns (NaN
where no face was seen).
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1].parent / "shared" / "tools"))
import fidelity as observer  # noqa: E402


def frontal_series(video: str) -> tuple[np.ndarray, list[str], list, int]:
    """The observer's (K, 7) measures of a video, frontalised as it scores them, their
    names, its per-frame landmark rows and its calibration length k (frames, one second)."""
    rows, fps = observer.track(video)
    k = max(1, int(round(fps)))
    frames, _ = observer.frontal_measures(rows, k)
    return observer.table(frames, len(rows)), list(observer.MEASURES), rows, k


def main(argv=None) -> int:
    """Write the series of argv[0] (a video) to argv[1] (.npz); returns the exit code."""
    video, out = (sys.argv[1:] if argv is None else argv)[:2]
    measures, keys, _, _ = frontal_series(video)
    np.savez(out, measures=measures, keys=np.array(keys))
    return 0


if __name__ == "__main__":
    sys.exit(main())
