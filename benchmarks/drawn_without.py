"""A fidelity run's stored stream with channels or pose angles left out, to redraw: what each costs the observer.

    .venv/bin/python benchmarks/drawn_without.py WORK OUT --clip CLIP [--channels a,b] [--angles yaw,pitch]
    .venv/bin/python benchmarks/fidelity.py --work OUT --reuse --rerender --runs RUN --json F.json

Copies WORK/CLIP.npz (and the observer's source series beside it) into OUT with the
named channels of `params` (`streamface.params.CHANNELS`) and the named angles of
`poses` set to 0, so that `fidelity.py --reuse --rerender` draws the same stream
without them and the observer scores it: e.g. cap13-obama's pitch r without the
drawn opening (`--channels orbicularis_oris_vertical`) or without the turns
(`--angles yaw`). A diagnosis, not a method: the scores it gives are of a face that
does less than the source.
"""
from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[0]))
from streamface import params as P  # noqa: E402

ANGLES = ("yaw", "pitch", "roll")


def without(arrays: dict, channels=(), angles=()) -> dict:
    """A copy of a fidelity run's clip arrays (`params` (n, 22), `poses` (n, 6)) with the
    named channels and angles set to 0 (KeyError on an unknown channel, ValueError on
    an angle not in `ANGLES`)."""
    out = {k: np.array(v, copy=True) for k, v in arrays.items()}
    for name in channels:
        out["params"][:, P.CHANNEL_INDEX[name]] = 0.0
    for name in angles:
        out["poses"][:, ANGLES.index(name)] = 0.0
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("work", type=Path, help="benchmarks/fidelity.py's --work directory")
    ap.add_argument("out", type=Path, help="the directory to redraw in (made if missing)")
    ap.add_argument("--clip", required=True, help="the clip's name, e.g. cap13_edit2")
    ap.add_argument("--channels", default="", help="comma-separated channels to leave out")
    ap.add_argument("--angles", default="", help=f"comma-separated angles to leave out, of {', '.join(ANGLES)}")
    a = ap.parse_args(argv)
    channels = [c for c in a.channels.split(",") if c]
    angles = [c for c in a.angles.split(",") if c]
    bad = [c for c in channels if c not in P.CHANNEL_INDEX] + [c for c in angles if c not in ANGLES]
    if bad:
        print(f"drawn_without: unknown {', '.join(bad)}", file=sys.stderr)
        return 2
    a.out.mkdir(parents=True, exist_ok=True)
    z = without(dict(np.load(a.work / f"{a.clip}.npz")), channels, angles)
    np.savez(a.out / f"{a.clip}.npz", **z)
    series = a.work / f"{a.clip}.observer-series.npz"
    if series.is_file():
        shutil.copy(series, a.out / series.name)
    print(f"wrote {a.out / (a.clip + '.npz')}: without {', '.join(channels + angles) or 'nothing'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
