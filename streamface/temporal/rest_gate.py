"""A face part's channels held at rest while its measures stay within the rest's own scatter.

At rest our points are not still: they scatter (and drift slowly) by more than the
solve can tell from a small expression, and the solve reads that scatter as channels
(franck's reference rest frames had a mouth or brow channel above 0.3 in 46% of them,
the radial pucker the most often, from his width's scatter at rest). A fixed dead zone
on the channels trades that against every clip's small motions alike (docs/fidelity.md,
session 10). Here the scale is the clip's own: at each re-estimate of the neutral,
`NeutralCalibration` keeps the centre and the spread (a robust sd) of the measures
(mouth open, width, corner lift, both brows; `temporal.calibrate.rest_measures`) over
the window's least expressive frames, the rest frames it takes the neutral from. A
frame's part (the mouth: open, width, corner lift; the brows: both heights) is as far
from rest as its farthest measure, in those sds (`distance`); its channels are taken
at a factor rising from 0 at `GATE_FROM` sds to 1 at `GATE_FULL` sds (`factors`). An
expression moves a part's measures out of the rest's scatter together with its
channels; noise that moves channels without leaving that scatter is drawn at rest.

The eyes' channels are not gated (their lids come from the EAR). Before the first
re-estimate (a file's first 2 x 10 s, a camera's first 2 s; GRID's 3 s clip never) and
for a trusted neutral (`--neutral IMAGE`, the published method's fixed neutral) there
is no rest scatter and nothing is gated.

Off by default (`Retargeter(rest_gate=True)`, `--rest-gate on` turns it on): rendered
over the six fidelity runs it kept every run's mean r (5) and took franck's rest frames
read as expression 50.0% -> 38.1% (cap12 26.8% -> 21.1%), but a part's motion within 2
sds of its rest scatter is drawn smaller, and the observer read the target's width and
corner-lift slopes 0.02-0.09 lower (franck-self's corner lift 0.62 -> 0.57, cap12's
corner lift r 0.55 -> 0.47; docs/fidelity.md, "The rest gate").
"""
from __future__ import annotations

import numpy as np

from streamface import params as P
from streamface.solve.solvers import BROW_CHANNELS

#: The factor's ramp, in the rest frames' sds of a part's farthest measure.
GATE_FROM = 0.5
GATE_FULL = 2.0
#: The smallest sd a measure's rest scatter is taken as (eye distances): the lips'
#: opening at rest is 0 in almost every frame (its sd 0.0003 on franck).
MIN_SD = 1e-3
#: The measures of each part (columns of `rest_measures`) and the channels they gate.
PART_MEASURES = {"mouth": (0, 1, 2), "brows": (3, 4)}
_EYES = np.array([n.startswith("orbicularis_oculi") for n in P.CHANNELS])
PART_CHANNELS = {"mouth": ~BROW_CHANNELS & ~_EYES, "brows": BROW_CHANNELS}


def rest_spread(measures: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The centre (5,) and robust sd (5,) of the rest frames' measures (M, 5).

    The centre is their median, the sd 1.4826 times their median absolute deviation
    from it (at least `MIN_SD`); eye distances."""
    centre = np.median(measures, axis=0)
    sd = 1.4826 * np.median(np.abs(measures - centre), axis=0)
    return centre, np.maximum(sd, MIN_SD)


def distance(measures: np.ndarray, centre: np.ndarray, sd: np.ndarray) -> dict[str, float]:
    """Per part, its farthest measure's distance from rest in rest sds (NaN measures
    do not count; a part without any is at distance inf: not gated)."""
    z = np.abs(np.asarray(measures, float) - centre) / sd
    out = {}
    for part, cols in PART_MEASURES.items():
        zz = z[list(cols)]
        zz = zz[np.isfinite(zz)]
        out[part] = float(zz.max()) if zz.size else np.inf
    return out


def factors(measures: np.ndarray, centre: np.ndarray, sd: np.ndarray) -> np.ndarray:
    """(22,) the factor each channel is taken at for a frame with these measures (5,):
    per part min(1, max(0, (distance - GATE_FROM) / (GATE_FULL - GATE_FROM))), 1 for
    the eyes."""
    f = np.ones(P.N_CHANNELS)
    for part, d in distance(measures, centre, sd).items():
        f[PART_CHANNELS[part]] = min(1.0, max(0.0, (d - GATE_FROM) / (GATE_FULL - GATE_FROM)))
    return f
