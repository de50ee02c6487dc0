"""The muscle parameter vector: 22 channels, their order, ranges and CSV schema.

Linear muscles (18 channels) lie in [0, 1]: 0 relaxed, 1 the strongest
plausible contraction. The sphincter channels lie in [-1, 1]:

* ``orbicularis_oculi_r/l``: +1 eye fully closed, 0 neutral, negative wider;
* ``orbicularis_oris_vertical``: +1 mouth fully open (vertical-line model);
* ``orbicularis_oris_radial``: +1 pucker (the mouth shrinks toward its centre),
  negative stretch (radial model).

The suffix ``_r``/``_l`` is the SUBJECT's side.
"""
from __future__ import annotations

import numpy as np

LINEAR_MUSCLES: tuple[str, ...] = (
    "zygomatic_major", "angular_depressor", "frontalis_inner", "frontalis_major",
    "frontalis_outer", "levator_labii", "levator_labii_inner", "corrugator",
    "frontalis_secondary",
)

CHANNELS: tuple[str, ...] = tuple(
    f"{m}_{side}" for m in LINEAR_MUSCLES for side in ("r", "l")
) + (
    "orbicularis_oculi_r", "orbicularis_oculi_l",
    "orbicularis_oris_vertical", "orbicularis_oris_radial",
)
N_CHANNELS = len(CHANNELS)
CHANNEL_INDEX: dict[str, int] = {name: i for i, name in enumerate(CHANNELS)}
N_LINEAR = 2 * len(LINEAR_MUSCLES)

#: Lower and upper bound of every channel, shape (22,).
LOWER = np.array([0.0] * N_LINEAR + [-1.0] * 4)
UPPER = np.ones(N_CHANNELS)


def zeros() -> np.ndarray:
    """The neutral parameter vector, shape (22,), float64."""
    return np.zeros(N_CHANNELS)


def from_dict(values: dict[str, float]) -> np.ndarray:
    """A parameter vector from channel values.

    Parameters
    ----------
    values : dict
        {channel name: value}; channels not named are 0 (neutral).

    Returns
    -------
    ndarray, shape (22,)

    Raises
    ------
    ValueError
        An unknown channel name.
    """
    p = zeros()
    for name, v in values.items():
        if name not in CHANNEL_INDEX:
            raise ValueError(f"unknown muscle channel {name!r}")
        p[CHANNEL_INDEX[name]] = v
    return p


def clamp(p: np.ndarray) -> np.ndarray:
    """Clip to the channel ranges; non-finite values become 0 (neutral).

    Parameters
    ----------
    p : array_like, shape (..., 22)
        One parameter vector or a stack of them.

    Returns
    -------
    ndarray, shape (..., 22), float64
        A new array.

    Raises
    ------
    ValueError
        The last axis is not 22 long.
    """
    q = np.array(p, dtype=float)
    if q.shape[-1:] != (N_CHANNELS,):
        raise ValueError(f"a parameter vector has {N_CHANNELS} channels, got shape {q.shape}")
    q[~np.isfinite(q)] = 0.0
    return np.clip(q, LOWER, UPPER)


def mirror(p: np.ndarray) -> np.ndarray:
    """The expression of the mirrored face: every left/right pair swapped.

    Parameters
    ----------
    p : ndarray, shape (..., 22)

    Returns
    -------
    ndarray, shape (..., 22)
    """
    q = np.array(p, dtype=float)
    for i, name in enumerate(CHANNELS):
        if name.endswith("_r"):
            j = CHANNEL_INDEX[name[:-2] + "_l"]
            q[..., i], q[..., j] = p[..., j], p[..., i]
    return q
