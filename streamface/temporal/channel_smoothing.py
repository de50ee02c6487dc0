"""The channels' One Euro defaults per group (min cutoff Hz, beta Hz per unit/s): the
numbers only, NumPy-free, so the command line's help can name them
(`pipeline.retargeter.Smoothing` takes them as its defaults)."""
from __future__ import annotations

#: The brow channels' One Euro (min cutoff Hz, beta Hz per unit/s). Their points are filtered
#: by the extractor already; the earlier (1.0, 1.5) put the delivered brows a further 1.5 frames
#: behind the source (franck's target model against the observer: r 0.62 / 0.43 in time, 0.70 /
#: 0.52 three frames on). Replayed, delivered brows r (1.0, 1.5) -> (1.0, 10.0): franck 0.69 / 0.51
#: -> 0.72 / 0.54, cap12 0.78 / 0.78 -> 0.78 / 0.79, cap13 0.89 / 0.88 -> 0.90 / 0.89; their
#: jitter at rest about the observer's reading of the source's (docs/fidelity.md, "The brows'
#: neutral held, their lag").
BROW_SMOOTHING = (1.0, 10.0)
#: The mouth channels' One Euro.
MOUTH_SMOOTHING = (1.5, 1.5)


def as_flag(pair: tuple[float, float]) -> str:
    """A (min cutoff, beta) pair as the command line writes it: "1,10"."""
    return ",".join(f"{v:g}" for v in pair)
