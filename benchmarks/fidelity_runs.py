"""The command line of the scripts that read a fidelity run's work directory.

`pose_split.py` and `render_split.py` take `benchmarks/fidelity.py`'s --work DIR and
its --json F.json (which clip each run is), optionally --runs a,b and --json OUT.
NumPy-free, so it runs in the observer's venv too.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def work_runs(doc: str, argv, needs: tuple[str, ...] = ("{}.mp4",)):
    """Parse argv (None: sys.argv) for a script whose docstring is `doc`.

    Returns (args, runs, names): the parsed arguments, F.json's runs (name -> its
    scores, with "clip") and the names asked for; or exits with status 2 and a one-line
    message when a run is not in F.json or one of `needs` (file names, "{}" the run's
    name) is not in DIR."""
    prog = Path(sys.argv[0]).stem
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("work", type=Path, help="benchmarks/fidelity.py's --work directory")
    ap.add_argument("runs_json", type=Path, help="its --json output (which clip each run is)")
    ap.add_argument("--runs", default=None, help="comma-separated subset of the json's runs")
    ap.add_argument("--json", type=Path, default=None, help="write the split here")
    a = ap.parse_args(argv)
    runs = json.loads(a.runs_json.read_text())
    names = a.runs.split(",") if a.runs else list(runs)
    missing = [n for n in names if n not in runs or not all((a.work / f.format(n)).is_file() for f in needs)]
    if missing:
        print(f"{prog}: no {' or '.join(f.format('RUN') for f in needs)} or json entry for "
              f"{', '.join(missing)} in {a.work}", file=sys.stderr)
        raise SystemExit(2)
    return a, runs, names
