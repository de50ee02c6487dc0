"""`benchmarks/fidelity.py`'s calls of the independent observer (``../shared/tools/fidelity.py``,
MediaPipe, in its own venv: ``observer-venv.sh``), each a subprocess; never builds the venv."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from streamface.solve.measures import MEASURES  # noqa: E402

TOOLS = D.ROOT.parent / "shared" / "tools"


def observer_python() -> Path | None:
    """The observer venv's python, or None when it is not built (never builds it)."""
    cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    venv = Path(os.environ.get("STREAMFACE_OBSERVER_VENV", cache / "streamface-observer" / "venv"))
    py = venv / "bin" / "python"
    return py if py.is_file() and (TOOLS / "fidelity.py").is_file() else None


def observe(py: Path, source: Path, output: Path, json_out: Path) -> dict:
    """The observer's scores of `output` against `source` (its --json), or {"error"}."""
    cmd = [str(py), str(TOOLS / "fidelity.py"), str(source), str(output), "--json", str(json_out)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0 or not json_out.is_file():
        return {"error": (done.stderr.strip().splitlines() or ["no output"])[-1]}
    return json.loads(json_out.read_text())


def observed_source(py: Path, clip: str, n: int, work: Path) -> np.ndarray | None:
    """(n, 7) the observer's own measures of the source clip (its frames aligned to their
    calibration pose, as it scores them; `observer_series.py`), in `MEASURES` order;
    None if it fails."""
    out = work / f"{clip}.observer-series.npz"
    done = subprocess.run([str(py), str(Path(__file__).with_name("observer_series.py")), str(D.clip_path(clip)),
                           str(out)], capture_output=True, text=True)
    if done.returncode != 0 or not out.is_file():
        return None
    z = np.load(out)
    keys = [str(k) for k in z["keys"]]
    return z["measures"][:n, [keys.index(m) for m in MEASURES]]
